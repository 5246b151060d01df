<?xml version="1.0" encoding="utf-8"?>
<!-- gilab's default scene: a Cornell box in a 2 x 2 x 2 room (x in [-1,1], y in [0,2],
     z in [-1,1], open toward the camera), one square area light below the ceiling, two boxes.
     Override with -D name=value: spp, res, max_depth, integrator, rfilter (box, tent,
     gaussian), light_x and light_z (the light's centre; gilab animate can sweep them, e.g.
     -D light_x=-0.5:0.5), component_format (the EXR's float16 or float32). -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="256"/>
    <default name="max_depth" value="8"/>
    <default name="integrator" value="path"/>
    <default name="rfilter" value="box"/>
    <default name="light_x" value="0"/>
    <default name="light_z" value="0"/>
    <default name="component_format" value="float16"/>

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
            <rfilter type="$rfilter"/>
            <string name="component_format" value="$component_format"/>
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
    <!-- back wall z=-1 facing +z -->
    <shape type="rectangle">
        <transform name="to_world"><translate y="1" z="-1"/></transform>
        <ref id="white"/>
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
    <!-- tall box 0.6 x 1.2 x 0.6 -->
    <shape type="cube">
        <transform name="to_world">
            <scale x="0.3" y="0.6" z="0.3"/><rotate y="1" angle="20"/><translate x="-0.35" y="0.6" z="-0.3"/>
        </transform>
        <ref id="white"/>
    </shape>
    <!-- short box 0.6 x 0.6 x 0.6 -->
    <shape type="cube">
        <transform name="to_world">
            <scale value="0.3"/><rotate y="1" angle="-17"/><translate x="0.35" y="0.3" z="0.3"/>
        </transform>
        <ref id="white"/>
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
