<scene version="3.0.0">
<shape type="sphere"><transform name="to_world"><rotate angle="30"/></transform></shape>
</scene>
