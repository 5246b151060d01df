<scene version="3.0.0">
<shape type="sdfgrid"><string name="filename" value="data/sdf_not_vol.vol"/></shape>
</scene>
