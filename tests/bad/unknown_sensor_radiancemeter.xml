<scene version="3.0.0">
<sensor type="radiancemeter"/>
</scene>
