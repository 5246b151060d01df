<scene version="3.0.0">
<shape type="sphere"><transform name="to_world"><matrix value="1 0 0 0 1 0 0 0 0 0 0 0 0 0 0 1"/></transform></shape>
</scene>
