<scene version="3.0.0">
<integrator type="clamped_ir"><string name="gather" value="lightcuts"/><string name="visibility" value="shadowmap"/></integrator>
</scene>
