<scene version="3.0.0">
<texture type="checkerboard" id="tiles">
    <ref name="color0" id="tiles"/>
</texture>
<shape type="sphere"><bsdf type="diffuse"><ref name="reflectance" id="tiles"/></bsdf></shape>
</scene>
