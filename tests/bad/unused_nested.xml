<scene version="3.0.0">
<shape type="sphere"><sampler type="independent"/></shape>
</scene>
