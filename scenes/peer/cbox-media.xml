<?xml version="1.0" encoding="utf-8"?>
<!-- Peer benchmark: the room of room.xml (a copy, with media) and the tall box, all inside a
     participating medium that fills the world: the camera and the light are in it, so that no
     boundary is crossed and Mitsuba 0.6's volpath and bdpt (whose light paths start in the
     light's exterior medium) render the same scene as gilab.
     -D medium=fog: homogeneous, forward scattering.
     -D medium=smoke: heterogeneous, a .vol density grid over the floor (zero outside its box,
        which the file gives, as 0.6 reads it) that tools/make-smoke-vol.py writes
        (-D density=FILE). -D method=simpson for Mitsuba 0.6's bdpt, whose Woodcock tracking
        evaluates no densities; gilab delta-tracks either way.
     -D integrator=volpath|bdpt, -D spp=N, -D maxDepth=N. -->
<scene version="0.6.0">
	<default name="integrator" value="volpath"/>
	<default name="medium" value="fog"/>
	<default name="density" value="smoke.vol"/>
	<default name="method" value="woodcock"/>
	<medium type="homogeneous" id="fog">
		<rgb name="sigmaS" value="0.3"/>
		<rgb name="sigmaA" value="0.05"/>
		<phase type="hg"><float name="g" value="0.4"/></phase>
	</medium>
	<medium type="heterogeneous" id="smoke">
		<string name="method" value="$method"/>
		<volume name="density" type="gridvolume">
			<string name="filename" value="$density"/>
		</volume>
		<volume name="albedo" type="constvolume">
			<rgb name="value" value="0.9, 0.9, 0.9"/>
		</volume>
		<float name="scale" value="6"/>
		<phase type="isotropic"/>
	</medium>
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
		<ref id="$medium"/>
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
		<ref name="exterior" id="$medium"/>
	</shape>
	<shape type="cube"> <!-- tall box -->
		<transform name="toWorld"><scale x="0.3" y="0.6" z="0.3"/><rotate y="1" angle="15"/><translate x="-0.33" y="0.6" z="-0.3"/></transform>
		<ref id="white"/>
	</shape>
</scene>
