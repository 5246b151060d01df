<scene version="3.0.0">
<sensor type="perspective"><string name="fov_axis" value="z"/></sensor>
</scene>
