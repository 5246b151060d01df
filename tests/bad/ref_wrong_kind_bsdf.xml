<scene version="3.0.0">
<texture type="bitmap" id="t"><string name="filename" value="data/x.png"/></texture>
<shape type="sphere"><ref id="t"/></shape>
</scene>
