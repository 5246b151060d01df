<scene version="3.0.0">
<integrator type="ir"><string name="visibility" value="telepathy"/></integrator>
</scene>
