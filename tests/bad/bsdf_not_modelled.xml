<scene version="3.0.0">
<shape type="sphere">
  <bsdf type="ward"><rgb name="base_color" value="0.5"/></bsdf>
</shape>
</scene>
