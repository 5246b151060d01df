<scene version="3.0.0">
<shape type="obj"><string name="filename" value="data/obj_out_of_range.obj"/></shape>
</scene>
