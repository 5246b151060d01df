<scene version="3.0.0">
<sensor type="perspective"><film type="hdrfilm"><string name="pixel_format" value="xyz"/></film></sensor>
</scene>
