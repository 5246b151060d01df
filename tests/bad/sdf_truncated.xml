<scene version="3.0.0">
<shape type="sdfgrid"><string name="filename" value="data/sdf_truncated.vol"/></shape>
</scene>
