<scene version="3.0.0">
<sensor type="perspective"/>
<sensor type="perspective"/>
</scene>
