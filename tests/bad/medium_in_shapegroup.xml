<scene version="3.0.0">
    <shape type="shapegroup" id="g">
        <shape type="sphere">
            <bsdf type="null"/>
            <medium type="homogeneous" name="interior"/>
        </shape>
    </shape>
    <shape type="instance"><ref id="g"/></shape>
</scene>
