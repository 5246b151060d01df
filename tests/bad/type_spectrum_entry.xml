<scene version="3.0.0">
<shape type="sphere"><bsdf type="diffuse"><spectrum name="reflectance" value="400:0.5, 0.2:"/></bsdf></shape>
</scene>
