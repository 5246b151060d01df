<scene version="3.0.0">
<shape type="sphere">
  <bsdf type="dielectric">
    <texture type="checkerboard" name="int_ior"/>
  </bsdf>
</shape>
</scene>
