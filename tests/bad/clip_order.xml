<scene version="3.0.0">
<sensor type="perspective"><float name="near_clip" value="10"/><float name="far_clip" value="1"/></sensor>
</scene>
