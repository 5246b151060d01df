<scene version="3.0.0">
<integrator type="path"><integer name="max_dept" value="3"/></integrator>
</scene>
