<scene version="3.0.0">
<integrator type="ir"><string name="gather" value="some"/></integrator>
</scene>
