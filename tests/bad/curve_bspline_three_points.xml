<scene version="3.0.0">
<shape type="bsplinecurve"><string name="filename" value="data/curve_three_points.txt"/></shape>
</scene>
