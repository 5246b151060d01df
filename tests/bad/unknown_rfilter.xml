<scene version="3.0.0">
<sensor type="perspective"><film type="hdrfilm"><rfilter type="lanczos"/></film></sensor>
</scene>
