<scene version="3.0.0">
<shape type="obj"><string name="filename" value="data/obj_negative_index.obj"/></shape>
</scene>
