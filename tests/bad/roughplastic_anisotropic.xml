<scene version="3.0.0">
<shape type="sphere">
  <bsdf type="roughplastic"><float name="alpha_u" value="0.1"/><float name="alpha_v" value="0.3"/></bsdf>
</shape>
</scene>
