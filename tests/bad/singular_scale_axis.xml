<scene version="3.0.0">
<shape type="rectangle"><transform name="to_world"><scale x="1" y="0" z="1"/></transform></shape>
</scene>
