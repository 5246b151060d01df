<scene version="3.0.0">
<bsdf type="twosided" id="loop">
    <ref id="loop"/>
</bsdf>
<shape type="sphere"><ref id="loop"/></shape>
</scene>
