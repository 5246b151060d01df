<scene version="3.0.0">
<sensor type="perspective"><sampler type="independent"><integer name="sample_count" value="0"/></sampler></sensor>
</scene>
