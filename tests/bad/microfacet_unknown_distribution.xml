<scene version="3.0.0">
<shape type="sphere">
  <bsdf type="roughdielectric"><string name="distribution" value="phong"/></bsdf>
</shape>
</scene>
