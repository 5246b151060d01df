<scene version="3.0.0">
<sensor type="perspective"><film type="hdrfilm"><integer name="width" value="99999999999999999999"/></film></sensor>
</scene>
