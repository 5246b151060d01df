<scene version="3.0.0">
<bsdf type="diffuse" id="a"/>
<bsdf type="diffuse" id="a"/>
</scene>
