<scene version="3.0.0">
<shape type="ply"><string name="filename" value="data/ply_bad_format.ply"/></shape>
</scene>
