<?xml version="1.0" encoding="utf-8"?>
<!-- An open plane seen from above: every hit's hemisphere is open, so ambient occlusion is 1
     in every pixel. -D integrator=ao_cpp|ao_c -->
<scene version="3.0.0">
	<default name="integrator" value="ao_cpp"/>
	<integrator type="$integrator"/>
	<sensor type="perspective">
		<float name="fov" value="30"/>
		<transform name="to_world"><lookat origin="0, 5, 0" target="0, 0, 0" up="0, 0, -1"/></transform>
		<sampler type="independent"><integer name="sample_count" value="16"/></sampler>
		<film type="hdrfilm">
			<integer name="width" value="32"/><integer name="height" value="32"/>
			<rfilter type="box"/>
		</film>
	</sensor>
	<shape type="rectangle">
		<transform name="to_world"><scale value="100"/><rotate x="1" angle="-90"/></transform>
	</shape>
</scene>
