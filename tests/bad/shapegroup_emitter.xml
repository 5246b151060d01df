<scene version="3.0.0">
    <shape type="shapegroup" id="lamps">
        <shape type="sphere">
            <emitter type="area"/>
        </shape>
    </shape>
    <shape type="instance">
        <ref id="lamps"/>
    </shape>
</scene>
