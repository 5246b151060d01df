<scene version="3.0.0">
<camera type="x"/>
</scene>
