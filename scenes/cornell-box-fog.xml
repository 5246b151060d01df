<?xml version="1.0" encoding="utf-8"?>
<!-- The default Cornell box (cornell-box.xml) filled with a light fog: a homogeneous medium
     inside a null-bounded cube just within the walls, so that rays and shadow rays enter and
     leave it freely and the light shines inside it. -D sigma_t=, albedo=, g= (Henyey-Greenstein)
     change the fog; integrators that render media: volpath, volpathmis, bdpt, direct, ptracer,
     ir, clamped_ir, vpl (the last three with visibility=ray and gather=all). -->
<scene version="3.0.0">
    <default name="integrator" value="volpath"/>
    <default name="sigma_t" value="0.3"/>
    <default name="albedo" value="0.8"/>
    <default name="g" value="0.3"/>
    <include filename="cornell-box.xml"/>

    <medium type="homogeneous" id="fog">
        <rgb name="sigma_t" value="$sigma_t"/>
        <rgb name="albedo" value="$albedo"/>
        <phase type="hg"><float name="g" value="$g"/></phase>
    </medium>
    <!-- the room's volume, x in [-1,1], y in [0,2], z in [-1,1], inset by 1e-3 from the walls -->
    <shape type="cube">
        <transform name="to_world"><scale value="0.999"/><translate y="1"/></transform>
        <bsdf type="null"/>
        <ref name="interior" id="fog"/>
    </shape>
</scene>
