<?xml version="1.0" encoding="utf-8"?>
<!-- The default Cornell box (cornell-box.xml) with a glass of dark red liquid in front of the
     tall box: a closed cylinder of water (a smooth dielectric of IOR 1.33 against air, its top
     the liquid's surface) holding a homogeneous medium that absorbs green and blue and scatters
     a little; the tumbler's own thin walls are left out. Light reaches the floor under it
     through two refractions and the liquid's absorption: a coloured caustic. -D sigma_t=
     (per unit length, as "r, g, b"), albedo=, height= (of the liquid) change it; integrators
     that render media: volpath, volpathmis, bdpt, direct, ptracer (which leaves out what the
     camera sees through the glass), ir, clamped_ir, vpl. -->
<scene version="3.0.0">
    <default name="integrator" value="volpath"/>
    <default name="sigma_t" value="0.8, 6, 9"/>
    <default name="albedo" value="0.2"/>
    <default name="height" value="0.5"/>
    <include filename="cornell-box.xml"/>

    <bsdf type="dielectric" id="water">
        <float name="int_ior" value="1.33"/>
        <float name="ext_ior" value="1"/>
    </bsdf>
    <medium type="homogeneous" id="liquid">
        <rgb name="sigma_t" value="$sigma_t"/>
        <rgb name="albedo" value="$albedo"/>
        <phase type="isotropic"/>
    </medium>
    <!-- the liquid: radius 0.17 about x = -0.45, z = 0.45, from the floor (lifted 1e-3 off it) up
         to $height; normals outward, so that the liquid is every part's interior -->
    <shape type="cylinder">
        <point name="p0" x="-0.45" y="0.001" z="0.45"/>
        <point name="p1" x="-0.45" y="$height" z="0.45"/>
        <float name="radius" value="0.17"/>
        <ref id="water"/>
        <ref name="interior" id="liquid"/>
    </shape>
    <shape type="disk"><!-- the liquid's surface, facing up -->
        <transform name="to_world">
            <scale value="0.17"/><rotate x="1" angle="-90"/><translate x="-0.45" y="$height" z="0.45"/>
        </transform>
        <ref id="water"/>
        <ref name="interior" id="liquid"/>
    </shape>
    <shape type="disk"><!-- the bottom, facing down -->
        <transform name="to_world">
            <scale value="0.17"/><rotate x="1" angle="90"/><translate x="-0.45" y="0.001" z="0.45"/>
        </transform>
        <ref id="water"/>
        <ref name="interior" id="liquid"/>
    </shape>
</scene>
