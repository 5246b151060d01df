<scene version="3.0.0">
    <shape type="sphere">
        <bsdf type="dielectric"/>
        <medium type="homogeneous" name="interior">
            <rgb name="albedo" value="0.9"/>
        </medium>
    </shape>
</scene>
