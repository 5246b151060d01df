<scene version="3.0.0">
<emitter type="point"><point name="position" x="inf" y="0" z="0"/></emitter>
</scene>
