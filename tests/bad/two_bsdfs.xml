<scene version="3.0.0">
<shape type="sphere"><bsdf type="diffuse"/><bsdf type="diffuse"/></shape>
</scene>
