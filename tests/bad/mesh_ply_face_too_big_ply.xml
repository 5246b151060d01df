<scene version="3.0.0">
<shape type="ply"><string name="filename" value="data/ply_face_too_big.ply"/></shape>
</scene>
