<scene version="3.0.0">
<shape type="sphere">
  <bsdf type="principledthin"><rgb name="base_color" value="0.5"/></bsdf>
</shape>
</scene>
