<scene version="3.0.0">
    <shape type="cube">
        <bsdf type="null"/>
        <medium type="heterogeneous" name="interior">
            <volume type="gridvolume" name="sigma_t">
                <string name="filename" value="no_such_grid.vol"/>
            </volume>
        </medium>
    </shape>
</scene>
