<scene version="3.0.0">
<shape type="sphere"><transform name="to_world"><matrix value="1 2 3"/></transform></shape>
</scene>
