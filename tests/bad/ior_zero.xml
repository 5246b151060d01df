<scene version="3.0.0">
<shape type="sphere">
  <bsdf type="dielectric"><float name="int_ior" value="0"/></bsdf>
</shape>
</scene>
