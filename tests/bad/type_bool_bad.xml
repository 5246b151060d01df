<scene version="3.0.0">
<shape type="sphere"><boolean name="flip_normals" value="yes"/></shape>
</scene>
