<scene version="3.0.0">
<sensor type="perspective"><transform name="to_world"><lookat origin="0,0,0" target="0,1,0" up="0,1,0"/></transform></sensor>
</scene>
