<?xml version="1.0" encoding="utf-8"?>
<!-- The Cornell box with materials that are not diffuse: a glass sphere (bk7) that focuses
     the light into a caustic on the floor, a rough gold sphere (GGX, alpha 0.2) and a glossy
     rough plastic back wall, a smooth plastic left wall. Glass needs paths through delta lobes; the caustic is light
     traced through them and seen on a diffuse floor. Same -D names as cornell-box.xml.
-->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="256"/>
    <default name="max_depth" value="8"/>
    <default name="integrator" value="path"/>
    <default name="light_x" value="0"/>
    <default name="light_z" value="0"/>

    <integrator type="$integrator">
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
            <rfilter type="box"/>
        </film>
    </sensor>

    <bsdf type="diffuse" id="white">
        <rgb name="reflectance" value="0.725, 0.71, 0.68"/>
    </bsdf>
    <bsdf type="diffuse" id="green">
        <rgb name="reflectance" value="0.14, 0.45, 0.091"/>
    </bsdf>

    <!-- floor y=0 facing +y -->
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="-90"/></transform>
        <ref id="white"/>
    </shape>
    <!-- ceiling y=2 facing -y -->
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="90"/><translate y="2"/></transform>
        <ref id="white"/>
    </shape>
    <!-- back wall z=-1 facing +z: glossy plastic -->
    <shape type="rectangle">
        <transform name="to_world"><translate y="1" z="-1"/></transform>
        <bsdf type="roughplastic">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.15"/>
            <rgb name="diffuse_reflectance" value="0.4, 0.4, 0.45"/>
        </bsdf>
    </shape>
    <!-- left wall x=-1 facing +x: smooth red plastic (a delta coat over a diffuse base) -->
    <shape type="rectangle">
        <transform name="to_world"><rotate y="1" angle="90"/><translate x="-1" y="1"/></transform>
        <bsdf type="plastic">
            <rgb name="diffuse_reflectance" value="0.63, 0.065, 0.05"/>
        </bsdf>
    </shape>
    <!-- right wall x=+1 facing -x -->
    <shape type="rectangle">
        <transform name="to_world"><rotate y="1" angle="-90"/><translate x="1" y="1"/></transform>
        <ref id="green"/>
    </shape>
    <!-- glass sphere on the floor, right -->
    <shape type="sphere">
        <point name="center" x="0.4" y="0.35" z="0.2"/>
        <float name="radius" value="0.35"/>
        <bsdf type="dielectric">
            <string name="int_ior" value="bk7"/>
        </bsdf>
    </shape>
    <!-- rough gold sphere, left back -->
    <shape type="sphere">
        <point name="center" x="-0.4" y="0.4" z="-0.35"/>
        <float name="radius" value="0.4"/>
        <bsdf type="roughconductor">
            <string name="material" value="Au"/>
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.2"/>
        </bsdf>
    </shape>
    <!-- light: 0.5 x 0.5 square at y=1.98 facing down -->
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.25"/><rotate x="1" angle="90"/><translate x="$light_x" y="1.98" z="$light_z"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>
        <emitter type="area">
            <rgb name="radiance" value="17, 12, 4"/>
        </emitter>
    </shape>
</scene>
