<scene version="3.0.0">
<bsdf type="mask" id="a">
    <ref id="b"/>
</bsdf>
<bsdf type="twosided" id="b">
    <ref id="a"/>
</bsdf>
<shape type="sphere"><ref id="a"/></shape>
</scene>
