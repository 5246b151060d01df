<?xml version="1.0" encoding="utf-8"?>
<!-- Peer benchmark: the room with a rough aluminium box (GGX, alpha 0.2) and a diffuse one.
     -D integrator=path|bdpt, -D spp=N, -D maxDepth=N. -->
<scene version="0.6.0">
	<default name="integrator" value="path"/>
	<include filename="room.xml"/>
	<shape type="cube"> <!-- tall box, rough aluminium -->
		<transform name="toWorld"><scale x="0.3" y="0.6" z="0.3"/><rotate y="1" angle="15"/><translate x="-0.33" y="0.6" z="-0.3"/></transform>
		<bsdf type="roughconductor">
			<string name="material" value="Al"/>
			<string name="distribution" value="ggx"/>
			<float name="alpha" value="0.2"/>
		</bsdf>
	</shape>
	<shape type="cube"> <!-- short box -->
		<transform name="toWorld"><scale x="0.3" y="0.3" z="0.3"/><rotate y="1" angle="-18"/><translate x="0.33" y="0.3" z="0.3"/></transform>
		<ref id="white"/>
	</shape>
</scene>
