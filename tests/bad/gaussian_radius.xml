<scene version="3.0.0">
<sensor type="perspective"><film type="hdrfilm"><rfilter type="gaussian"><float name="stddev" value="-1"/></rfilter></film></sensor>
</scene>
