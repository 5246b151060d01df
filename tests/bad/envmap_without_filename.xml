<scene version="3.0.0">
<emitter type="envmap"/>
</scene>
