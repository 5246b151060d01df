<scene version="3.0.0">
    <medium type="homogeneous" id="fog">
        <phase type="blendphase">
            <phase type="isotropic"/>
            <phase type="hg"/>
        </phase>
    </medium>
    <sensor type="perspective">
        <ref id="fog"/>
    </sensor>
</scene>
