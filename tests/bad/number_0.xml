<scene version="3.0.0">
<shape type="sphere"><float name="radius" value="nan"/></shape>
</scene>
