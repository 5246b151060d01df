<scene version="3.0.0">
    <shape type="sphere">
        <bsdf type="null"/>
        <medium type="homogeneous" name="interior">
            <rgb name="sigma_t" value="1, -0.5, 1"/>
        </medium>
    </shape>
</scene>
