<scene version="3.0.0">
<shape type="sphere">
  <bsdf type="bumpmap">
    <texture type="bitmap"><string name="filename" value="no_such_height.png"/></texture>
    <bsdf type="diffuse"/>
  </bsdf>
</shape>
</scene>
