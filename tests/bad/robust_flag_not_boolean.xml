<scene version="3.0.0">
<boolean name="embree_use_robust_intersections" value="yes"/>
</scene>
