<scene version="3.0.0">
<emitter type="spot"><float name="cutoff_angle" value="0"/></emitter>
</scene>
