<scene version="3.0.0">
<shape type="sphere"><string name="radius" value="big"/></shape>
</scene>
