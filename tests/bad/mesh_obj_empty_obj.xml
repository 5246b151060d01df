<scene version="3.0.0">
<shape type="obj"><string name="filename" value="data/obj_empty.obj"/></shape>
</scene>
