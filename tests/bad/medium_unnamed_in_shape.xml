<scene version="3.0.0">
    <shape type="sphere">
        <bsdf type="null"/>
        <medium type="homogeneous">
            <rgb name="albedo" value="0.9"/>
        </medium>
    </shape>
</scene>
