<scene version="3.0.0">
<integrator type="ir"><string name="direct" value="photons"/></integrator>
</scene>
