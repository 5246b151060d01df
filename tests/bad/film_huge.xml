<scene version="3.0.0">
<sensor type="perspective"><film type="hdrfilm"><integer name="width" value="100000"/></film></sensor>
</scene>
