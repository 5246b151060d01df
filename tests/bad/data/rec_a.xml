<scene version="3.0.0">
<include filename="rec_b.xml"/>
</scene>
