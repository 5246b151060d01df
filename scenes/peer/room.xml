<?xml version="1.0" encoding="utf-8"?>
<!-- The room of the peer benchmark's material scenes, in Mitsuba 0.6's format so that Mitsuba
     0.6 and gilab render the same files: a 2 x 2 x 2 box open towards +z (the camera), red
     and green side walls, a small quad light under the ceiling, 256 x 256, box filter. -->
<scene version="0.6.0">
	<default name="spp" value="64"/>
	<default name="maxDepth" value="5"/>
	<default name="res" value="256"/>

	<integrator type="$integrator">
		<integer name="maxDepth" value="$maxDepth"/>
	</integrator>

	<sensor type="perspective">
		<float name="fov" value="40"/>
		<string name="fovAxis" value="y"/>
		<transform name="toWorld">
			<lookat origin="0, 1, 3.8" target="0, 1, 0" up="0, 1, 0"/>
		</transform>
		<sampler type="independent">
			<integer name="sampleCount" value="$spp"/>
		</sampler>
		<film type="hdrfilm">
			<integer name="width" value="$res"/>
			<integer name="height" value="$res"/>
			<string name="pixelFormat" value="rgb"/>
			<boolean name="banner" value="false"/>
			<rfilter type="box"/>
		</film>
	</sensor>

	<bsdf type="diffuse" id="white"><rgb name="reflectance" value="0.75, 0.73, 0.7"/></bsdf>
	<bsdf type="diffuse" id="red"><rgb name="reflectance" value="0.62, 0.07, 0.05"/></bsdf>
	<bsdf type="diffuse" id="green"><rgb name="reflectance" value="0.15, 0.45, 0.1"/></bsdf>

	<shape type="rectangle"> <!-- floor, y = 0 -->
		<transform name="toWorld"><rotate x="1" angle="-90"/></transform>
		<ref id="white"/>
	</shape>
	<shape type="rectangle"> <!-- ceiling, y = 2 -->
		<transform name="toWorld"><rotate x="1" angle="90"/><translate y="2"/></transform>
		<ref id="white"/>
	</shape>
	<shape type="rectangle"> <!-- back wall, z = -1 -->
		<transform name="toWorld"><translate y="1" z="-1"/></transform>
		<ref id="white"/>
	</shape>
	<shape type="rectangle"> <!-- left wall, x = -1 -->
		<transform name="toWorld"><rotate y="1" angle="90"/><translate x="-1" y="1"/></transform>
		<ref id="red"/>
	</shape>
	<shape type="rectangle"> <!-- right wall, x = 1 -->
		<transform name="toWorld"><rotate y="1" angle="-90"/><translate x="1" y="1"/></transform>
		<ref id="green"/>
	</shape>
	<shape type="rectangle"> <!-- light, 0.5 x 0.4 at y = 1.98 facing down -->
		<transform name="toWorld"><scale x="0.25" y="0.2"/><rotate x="1" angle="90"/><translate y="1.98"/></transform>
		<bsdf type="diffuse"><rgb name="reflectance" value="0, 0, 0"/></bsdf>
		<emitter type="area"><rgb name="radiance" value="17, 12, 4"/></emitter>
	</shape>
</scene>
