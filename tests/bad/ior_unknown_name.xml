<scene version="3.0.0">
<shape type="sphere">
  <bsdf type="plastic"><string name="int_ior" value="unobtainium"/></bsdf>
</shape>
</scene>
