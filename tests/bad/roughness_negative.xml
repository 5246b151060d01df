<scene version="3.0.0">
<shape type="sphere">
  <bsdf type="roughconductor"><float name="alpha" value="-0.1"/></bsdf>
</shape>
</scene>
