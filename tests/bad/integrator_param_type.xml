<scene version="3.0.0">
<integrator type="path"><float name="max_depth" value="3.5"/></integrator>
</scene>
