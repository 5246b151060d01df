<scene version="3.0.0">
<shape type="ply"><string name="filename" value="data/ply_bad_type.ply"/></shape>
</scene>
