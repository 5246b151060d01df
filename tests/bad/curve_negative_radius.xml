<scene version="3.0.0">
<shape type="linearcurve"><string name="filename" value="data/curve_negative_radius.txt"/></shape>
</scene>
