<scene version="3.0.0">
    <medium type="homogeneous" id="fog">
        <phase type="hg">
            <float name="g" value="1.5"/>
        </phase>
    </medium>
    <sensor type="perspective">
        <ref id="fog"/>
    </sensor>
</scene>
