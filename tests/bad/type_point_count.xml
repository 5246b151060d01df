<scene version="3.0.0">
<emitter type="point"><point name="position" value="1 2"/></emitter>
</scene>
