<scene version="3.0.0">
<include filename="rec_a.xml"/>
</scene>
