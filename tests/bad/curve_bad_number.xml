<scene version="3.0.0">
<shape type="linearcurve"><string name="filename" value="data/curve_bad_number.txt"/></shape>
</scene>
