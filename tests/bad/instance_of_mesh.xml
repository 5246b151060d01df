<scene version="3.0.0">
    <shape type="cube" id="box"/>
    <shape type="instance">
        <ref id="box"/>
    </shape>
</scene>
