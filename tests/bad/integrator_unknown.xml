<scene version="3.0.0">
<integrator type="photonmapper"/>
</scene>
