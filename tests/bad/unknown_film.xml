<scene version="3.0.0">
<sensor type="perspective"><film type="specfilm"/></sensor>
</scene>
