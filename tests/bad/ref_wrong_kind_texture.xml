<scene version="3.0.0">
<emitter type="point" id="p"/>
<shape type="sphere"><bsdf type="diffuse"><ref name="reflectance" id="p"/></bsdf></shape>
</scene>
