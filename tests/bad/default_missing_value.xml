<scene version="3.0.0">
<default name="x"/>
</scene>
