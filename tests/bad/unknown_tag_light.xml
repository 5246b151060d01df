<scene version="3.0.0">
<light type="x"/>
</scene>
