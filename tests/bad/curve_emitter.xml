<scene version="3.0.0">
<shape type="linearcurve"><string name="filename" value="data/curve_three_points.txt"/>
<emitter type="area"/>
</shape>
</scene>
