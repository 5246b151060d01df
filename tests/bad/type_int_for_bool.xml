<scene version="3.0.0">
<shape type="sphere"><integer name="flip_normals" value="1"/></shape>
</scene>
