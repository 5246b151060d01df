<scene version="3.0.0">
<shape type="sphere"><colour name="c" value="1"/></shape>
</scene>
