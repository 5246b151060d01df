<scene version="3.0.0">
<include filename="data/rec_a.xml"/>
</scene>
