<scene version="3.0.0">
<shape type="serialized"><string name="filename" value="data/serialized_v4_two.serialized"/>
    <integer name="shape_index" value="5"/></shape>
</scene>
