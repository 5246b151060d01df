<scene version="3.0.0">
<integrator type="path"/>
<integrator type="path"/>
</scene>
