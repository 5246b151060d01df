<scene version="3.0.0">
<emitter type="point"><float name="sampling_weight" value="-1"/></emitter>
</scene>
