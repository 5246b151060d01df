<scene version="3.0.0">
<shape type="sphere"><float name="radius" value="1e400"/></shape>
</scene>
