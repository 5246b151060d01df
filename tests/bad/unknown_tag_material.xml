<scene version="3.0.0">
<material type="x"/>
</scene>
