<scene version="3.0.0">
<sensor type="perspective"><transform name="to_world"><lookat origin="1,1,1" target="1,1,1"/></transform></sensor>
</scene>
