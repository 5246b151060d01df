<scene version="3.0.0">
<shape type="ply"><string name="filename" value="data/ply_negative_index.ply"/></shape>
</scene>
