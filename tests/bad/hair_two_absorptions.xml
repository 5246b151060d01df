<scene version="3.0.0">
<shape type="sphere"><bsdf type="hair">
<rgb name="sigma_a" value="0.2, 0.3, 0.4"/>
<float name="eumelanin" value="0.5"/>
</bsdf></shape>
</scene>
