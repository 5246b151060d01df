<?xml version="1.0" encoding="utf-8"?>
<!-- Peer benchmark: the room with a diffuse box and a glass sphere (index 1.5046 in air).
     -D integrator=path|bdpt, -D spp=N, -D maxDepth=N. -->
<scene version="0.6.0">
	<default name="integrator" value="path"/>
	<include filename="room.xml"/>
	<shape type="cube"> <!-- tall box -->
		<transform name="toWorld"><scale x="0.3" y="0.6" z="0.3"/><rotate y="1" angle="15"/><translate x="-0.33" y="0.6" z="-0.3"/></transform>
		<ref id="white"/>
	</shape>
	<shape type="sphere"> <!-- glass sphere on the floor, front right -->
		<point name="center" x="0.35" y="0.35" z="0.25"/>
		<float name="radius" value="0.35"/>
		<bsdf type="dielectric"/>
	</shape>
</scene>
