<scene version="3.0.0">
<mesh type="x"/>
</scene>
