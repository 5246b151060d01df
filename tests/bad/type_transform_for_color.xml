<scene version="3.0.0">
<shape type="sphere"><bsdf type="diffuse"><transform name="reflectance"/></bsdf></shape>
</scene>
