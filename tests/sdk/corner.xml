<?xml version="1.0" encoding="utf-8"?>
<!-- The floor of a corner between two walls (x = 0 and z = 0, far larger than the view),
     seen from above over x, z in [0.56, 1.44]. Of a cosine-weighted hemisphere around the
     floor's normal, the walls block every direction with x < 0 or z < 0: three of its four
     quarters, so ambient occlusion is 1/4 at every visible point (up to the walls' finite
     height, 1e4 times the distance to them: a 6e-5 share of directions).
     -D integrator=ao_cpp|ao_c -->
<scene version="3.0.0">
	<default name="integrator" value="ao_cpp"/>
	<integrator type="$integrator"/>
	<sensor type="perspective">
		<float name="fov" value="10"/>
		<transform name="to_world"><lookat origin="1, 5, 1" target="1, 0, 1" up="0, 0, -1"/></transform>
		<sampler type="independent"><integer name="sample_count" value="64"/></sampler>
		<film type="hdrfilm">
			<integer name="width" value="32"/><integer name="height" value="32"/>
			<rfilter type="box"/>
		</film>
	</sensor>
	<shape type="rectangle"> <!-- floor, normal +y -->
		<transform name="to_world"><scale value="10000"/><rotate x="1" angle="-90"/></transform>
	</shape>
	<shape type="rectangle"> <!-- wall z = 0, normal +z -->
		<transform name="to_world"><scale value="10000"/></transform>
	</shape>
	<shape type="rectangle"> <!-- wall x = 0, normal +x -->
		<transform name="to_world"><scale value="10000"/><rotate y="1" angle="90"/></transform>
	</shape>
</scene>
