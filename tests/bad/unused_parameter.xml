<scene version="3.0.0">
<shape type="sphere"><float name="radiuss" value="1"/></shape>
</scene>
