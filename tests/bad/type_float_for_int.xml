<scene version="3.0.0">
<sensor type="perspective"><film type="hdrfilm"><integer name="width" value="1.5"/></film></sensor>
</scene>
