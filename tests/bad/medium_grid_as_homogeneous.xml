<scene version="3.0.0">
    <shape type="cube">
        <bsdf type="null"/>
        <medium type="homogeneous" name="interior">
            <volume type="gridvolume" name="sigma_t">
                <string name="filename" value="../data/density_5x4x4.vol"/>
            </volume>
        </medium>
    </shape>
</scene>
