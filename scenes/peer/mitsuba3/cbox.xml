<!-- The peer box (../shared/scenes/peer-cbox/cbox.xml) in Mitsuba 3's format, for
     bench/peer-mitsuba3.sh: the same room, boxes, light, camera and box-filtered 256x256 film.
     Mitsuba 3 reads 0.6 files, but refuses the 0.6 file's parameters that only its vpl
     integrator reads (clamping, shadowMapResolution) and the film's banner. Mitsuba 3 has no
     bdpt: path only. -->
<scene version="3.0.0">
	<default name="spp" value="64"/>
	<default name="max_depth" value="5"/>
	<default name="res" value="256"/>

	<integrator type="path">
		<integer name="max_depth" value="$max_depth"/>
	</integrator>

	<sensor type="perspective">
		<float name="fov" value="40"/>
		<string name="fov_axis" value="y"/>
		<transform name="to_world">
			<lookat origin="0, 1, 3.8" target="0, 1, 0" up="0, 1, 0"/>
		</transform>
		<sampler type="independent">
			<integer name="sample_count" value="$spp"/>
		</sampler>
		<film type="hdrfilm">
			<integer name="width" value="$res"/>
			<integer name="height" value="$res"/>
			<string name="pixel_format" value="rgb"/>
			<string name="component_format" value="float32"/>
			<rfilter type="box"/>
		</film>
	</sensor>

	<bsdf type="diffuse" id="white">
		<rgb name="reflectance" value="0.725, 0.71, 0.68"/>
	</bsdf>
	<bsdf type="diffuse" id="red">
		<rgb name="reflectance" value="0.63, 0.065, 0.05"/>
	</bsdf>
	<bsdf type="diffuse" id="green">
		<rgb name="reflectance" value="0.14, 0.45, 0.091"/>
	</bsdf>

	<!-- floor y=0, normal +y -->
	<shape type="rectangle">
		<transform name="to_world"><rotate x="1" angle="-90"/></transform>
		<ref id="white"/>
	</shape>
	<!-- ceiling y=2, normal -y -->
	<shape type="rectangle">
		<transform name="to_world"><rotate x="1" angle="90"/><translate y="2"/></transform>
		<ref id="white"/>
	</shape>
	<!-- back wall z=-1, normal +z -->
	<shape type="rectangle">
		<transform name="to_world"><translate y="1" z="-1"/></transform>
		<ref id="white"/>
	</shape>
	<!-- left wall x=-1 (red), normal +x -->
	<shape type="rectangle">
		<transform name="to_world"><rotate y="1" angle="90"/><translate x="-1" y="1"/></transform>
		<ref id="red"/>
	</shape>
	<!-- right wall x=+1 (green), normal -x -->
	<shape type="rectangle">
		<transform name="to_world"><rotate y="1" angle="-90"/><translate x="1" y="1"/></transform>
		<ref id="green"/>
	</shape>
	<!-- tall box: 0.6 x 1.2 x 0.6 -->
	<shape type="cube">
		<transform name="to_world"><scale x="0.3" y="0.6" z="0.3"/><rotate y="1" angle="15"/><translate x="-0.33" y="0.6" z="-0.3"/></transform>
		<ref id="white"/>
	</shape>
	<!-- short box: 0.6 x 0.6 x 0.6 -->
	<shape type="cube">
		<transform name="to_world"><scale x="0.3" y="0.3" z="0.3"/><rotate y="1" angle="-18"/><translate x="0.33" y="0.3" z="0.3"/></transform>
		<ref id="white"/>
	</shape>
	<!-- light: 0.5 x 0.4 quad at y=1.98, facing down -->
	<shape type="rectangle">
		<transform name="to_world"><scale x="0.25" y="0.2"/><rotate x="1" angle="90"/><translate y="1.98"/></transform>
		<bsdf type="diffuse"><rgb name="reflectance" value="0, 0, 0"/></bsdf>
		<emitter type="area">
			<rgb name="radiance" value="17, 12, 4"/>
		</emitter>
	</shape>
</scene>
