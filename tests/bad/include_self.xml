<scene version="3.0.0">
<include filename="include_self.xml"/>
</scene>
