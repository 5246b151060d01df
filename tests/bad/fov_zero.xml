<scene version="3.0.0">
<sensor type="perspective"><float name="fov" value="0"/></sensor>
</scene>
