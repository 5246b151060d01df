<scene version="3.0.0">
<integrator type="clamped_ir"><float name="clamping" value="2"/></integrator>
</scene>
