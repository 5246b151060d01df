<scene version="3.0.0">
<shape type="sphere"><bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="data/empty.png"/></texture></bsdf></shape>
</scene>
