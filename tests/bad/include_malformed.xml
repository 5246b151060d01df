<scene version="3.0.0">
<include filename="data/broken.xml"/>
</scene>
