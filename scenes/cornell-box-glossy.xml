<?xml version="1.0" encoding="utf-8"?>
<!-- The Cornell box with glossy materials and no delta lobe: what the VPL methods must carry
     by BSDF, senders and receivers alike. A rough aluminium back wall (GGX, alpha 0.3), a
     rough plastic floor (GGX, alpha 0.2), a rough gold tall box (Beckmann, alpha 0.25), a rough
     plastic short box. Same geometry and -D names as cornell-box.xml. -->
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
    <bsdf type="diffuse" id="red">
        <rgb name="reflectance" value="0.63, 0.065, 0.05"/>
    </bsdf>
    <bsdf type="diffuse" id="green">
        <rgb name="reflectance" value="0.14, 0.45, 0.091"/>
    </bsdf>

    <!-- floor y=0 facing +y: rough plastic -->
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="-90"/></transform>
        <bsdf type="roughplastic">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.2"/>
            <rgb name="diffuse_reflectance" value="0.725, 0.71, 0.68"/>
        </bsdf>
    </shape>
    <!-- ceiling y=2 facing -y -->
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="90"/><translate y="2"/></transform>
        <ref id="white"/>
    </shape>
    <!-- back wall z=-1 facing +z: rough aluminium -->
    <shape type="rectangle">
        <transform name="to_world"><translate y="1" z="-1"/></transform>
        <bsdf type="roughconductor">
            <string name="material" value="Al"/>
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.3"/>
        </bsdf>
    </shape>
    <!-- left wall x=-1 facing +x -->
    <shape type="rectangle">
        <transform name="to_world"><rotate y="1" angle="90"/><translate x="-1" y="1"/></transform>
        <ref id="red"/>
    </shape>
    <!-- right wall x=+1 facing -x -->
    <shape type="rectangle">
        <transform name="to_world"><rotate y="1" angle="-90"/><translate x="1" y="1"/></transform>
        <ref id="green"/>
    </shape>
    <!-- tall box 0.6 x 1.2 x 0.6: rough gold -->
    <shape type="cube">
        <transform name="to_world">
            <scale x="0.3" y="0.6" z="0.3"/><rotate y="1" angle="20"/><translate x="-0.35" y="0.6" z="-0.3"/>
        </transform>
        <bsdf type="roughconductor">
            <string name="material" value="Au"/>
            <string name="distribution" value="beckmann"/>
            <float name="alpha" value="0.25"/>
        </bsdf>
    </shape>
    <!-- short box 0.6 x 0.6 x 0.6: blue rough plastic -->
    <shape type="cube">
        <transform name="to_world">
            <scale value="0.3"/><rotate y="1" angle="-17"/><translate x="0.35" y="0.3" z="0.3"/>
        </transform>
        <bsdf type="roughplastic">
            <float name="alpha" value="0.3"/>
            <rgb name="diffuse_reflectance" value="0.2, 0.25, 0.6"/>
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
