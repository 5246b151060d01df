<scene version="3.0.0">
<sensor type="perspective"><sampler type="magic"/></sensor>
</scene>
