<scene version="3.0.0">
<emitter type="constant"/>
<emitter type="envmap"><string name="filename" value="missing.exr"/></emitter>
</scene>
