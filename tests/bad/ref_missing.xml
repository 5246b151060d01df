<scene version="3.0.0">
<shape type="sphere"><ref id="nope"/></shape>
</scene>
