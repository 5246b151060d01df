<scene version="3.0.0">
<sensor type="perspective"><float name="fov" value="40"/><string name="fov_axis" value="z"/></sensor>
</scene>
