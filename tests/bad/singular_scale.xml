<scene version="3.0.0">
<shape type="sphere"><transform name="to_world"><scale value="0"/></transform></shape>
</scene>
