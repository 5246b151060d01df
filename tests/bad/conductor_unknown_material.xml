<scene version="3.0.0">
<shape type="sphere">
  <bsdf type="conductor"><string name="material" value="Mithril"/></bsdf>
</shape>
</scene>
