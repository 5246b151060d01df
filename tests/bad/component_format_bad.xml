<scene version="3.0.0">
<sensor type="perspective"><film type="hdrfilm"><string name="component_format" value="uint8"/></film></sensor>
</scene>
