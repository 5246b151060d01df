<scene version="3.0.0">
<shape type="sphere"><transform name="to_world"><rotate x="1"/></transform></shape>
</scene>
