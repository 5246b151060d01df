<scene version="3.0.0">
<texture2 type="x"/>
</scene>
