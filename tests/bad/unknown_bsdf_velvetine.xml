<scene version="3.0.0">
<shape type="sphere"><bsdf type="velvetine"/></shape>
</scene>
