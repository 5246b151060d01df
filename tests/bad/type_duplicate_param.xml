<scene version="3.0.0">
<shape type="sphere"><float name="radius" value="1"/><float name="radius" value="2"/></shape>
</scene>
