<scene version="3.0.0">
<sensor type="perspective"><film type="hdrfilm"><integer name="height" value="-4"/></film></sensor>
</scene>
