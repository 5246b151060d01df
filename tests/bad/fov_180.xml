<scene version="3.0.0">
<sensor type="perspective"><float name="fov" value="180"/></sensor>
</scene>
