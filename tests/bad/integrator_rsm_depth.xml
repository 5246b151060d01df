<scene version="3.0.0">
<integrator type="rsm"><integer name="max_depth" value="5"/></integrator>
</scene>
