<scene version="3.0.0">
<integrator type="rsm"><string name="gather" value="all"/></integrator>
</scene>
