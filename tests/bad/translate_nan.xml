<scene version="3.0.0">
<shape type="sphere"><transform name="to_world"><translate x="nan"/></transform></shape>
</scene>
