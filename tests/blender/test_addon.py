"""The gilab add-on inside Blender (headless): the engine renders what `gilab render` renders
of the exported XML, to the bit; the Render properties come from the plugins' schemas; a
cancelled render leaves nothing behind; the command line renders; lights, world and camera
convert to Cycles' units and framing, measured against Cycles itself."""
import math
import os
import subprocess

import bpy
import numpy as np
import pytest

import scene_kit as kit
from gilab_blender import engine, materials, properties

GILAB = os.environ.get("GILAB_BINARY", "gilab")
gilab = engine.gilab_or_none()


def read(path):
    return gilab.read_image(str(path))


def cli_render(xml, out, spp, seed, integrator=None):
    cmd = [GILAB, "render", str(xml), "--spp", str(spp), "--seed", str(seed), "--no-png", "-q",
           "-o", str(out)]
    if integrator:
        cmd += ["--integrator", integrator]
    subprocess.run(cmd, check=True)
    return read(out)


def test_the_module_is_found_and_the_engine_registered():
    assert gilab is not None, engine.missing_reason
    assert "GILAB" in {e.bl_idname for e in bpy.types.RenderEngine.__subclasses__()}


def test_render_properties_are_the_plugins_schemas():
    s = bpy.context.scene.gilab
    plugins = gilab.plugins()
    items = {i.identifier for i in s.bl_rna.properties["integrator"].enum_items}
    assert items == {p["name"] for p in plugins}
    for p in plugins:
        group = getattr(s, "params_" + p["name"])
        for q in p["parameters"]:
            rna = group.bl_rna.properties[q["name"]]
            assert rna.description == q["doc"]
            if q["type"] == "int" and q["max"] < 2**31 - 1:
                assert rna.hard_max == int(q["max"])
            if q["type"] == "float" and q["min"] > -3e38:
                assert rna.hard_min == pytest.approx(q["min"])
    # only what the user changed reaches the integrator
    s.integrator = "path"
    assert properties.integrator_dict(s) == {"type": "path"}
    s.params_path.max_depth = 5
    assert properties.integrator_dict(s) == {"type": "path", "max_depth": 5}


@pytest.mark.parametrize("integrator, params", [("path", {}), ("bdpt", {"max_depth": 6})])
def test_engine_render_equals_gilab_render_of_the_exported_xml(tmp_path, integrator, params):
    kit.cornell_box()
    sky = str(tmp_path / "sky.exr")  # an environment map, seen through the open front
    v, u = np.meshgrid(np.linspace(0, 1, 16), np.linspace(0, 1, 32), indexing="ij")
    gilab.write_exr(sky, np.stack([0.3 + 0.2 * u, 0.3 * v, 0.2 + 0 * u], axis=2).astype(np.float32))
    kit.world(image=sky, strength=0.8)
    kit.settings(integrator, spp=16, seed=5, **params)
    image = read(kit.render_to(tmp_path / "blender.exr"))
    xml = tmp_path / "box.xml"
    assert bpy.ops.export_scene.gilab_mitsuba(filepath=str(xml)) == {"FINISHED"}
    exe = cli_render(xml, tmp_path / "exe.exr", 16, 5)
    assert image.shape == (36, 48, 3) and image.mean() > 0.01
    if integrator == "path":
        assert np.array_equal(image, exe)
    else:  # light paths splat into pixels in the order threads finish: the last bits vary
        assert np.allclose(image, exe, rtol=1e-5, atol=1e-7)


def test_cancel_mid_render_then_render_again(tmp_path):
    kit.cornell_box()
    kit.settings("path", spp=4096, seed=1)
    calls = []

    def cancel_soon(render_engine):
        calls.append(1)
        return len(calls) > 1

    pressed, engine.stop_requested = engine.stop_requested, cancel_soon
    try:
        bpy.ops.render.render()
    finally:
        engine.stop_requested = pressed
    assert len(calls) >= 2 and gilab._live_instances() == {"sessions": 0, "instances": 0}
    kit.settings("path", spp=8, seed=1)
    image = read(kit.render_to(tmp_path / "again.exr"))
    xml = tmp_path / "again.xml"
    bpy.ops.export_scene.gilab_mitsuba(filepath=str(xml))
    assert np.array_equal(image, cli_render(xml, tmp_path / "exe.exr", 8, 1))


def test_command_line_render_of_a_blend_file(tmp_path):
    kit.cornell_box()
    kit.settings("path", spp=8, seed=2)
    blend = tmp_path / "box.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(blend))
    xml = tmp_path / "box.xml"
    bpy.ops.export_scene.gilab_mitsuba(filepath=str(xml))
    env = dict(os.environ)
    subprocess.run([bpy.app.binary_path, "-b", str(blend), "--addons", "gilab_blender",
                    "-o", str(tmp_path / "frame_#"), "-F", "OPEN_EXR", "-f", "1"],
                   check=True, env=env, stdout=subprocess.DEVNULL)
    frame = tmp_path / "frame_1.exr"
    assert frame.exists()
    assert np.array_equal(read(frame), cli_render(xml, tmp_path / "exe.exr", 8, 2))


def test_unconvertible_material_is_reported_once(tmp_path):
    kit.cornell_box()
    m, _ = kit.material("toon", "ShaderNodeBsdfToon")
    bpy.data.objects["floor"].data.materials[0] = m
    notes = []
    d = engine.build_scene(bpy.context.evaluated_depsgraph_get(), notes.append)
    said = [n for n in notes if "toon" in n]
    assert said == ["material 'toon': the Toon BSDF shader is not converted: rendered as grey diffuse"]
    assert d["mat:toon"] == {"type": "twosided", "bsdf": materials.GREY}


# Blender 3.4's Principled BSDF defaults, as gilab's principled parameters
DEFAULTS = {"base_color": [0.8, 0.8, 0.8], "metallic": 0.0, "roughness": 0.5, "anisotropic": 0.0,
            "spec_tint": 0.0, "sheen": 0.0, "sheen_tint": 0.5, "clearcoat": 0.0, "spec_trans": 0.0,
            "specular": 0.5}
PRESETS = {  # the material-conversion table of docs/blender.md, row by row
    "plastic": ({"Base Color": (0.8, 0.1, 0.1, 1), "Roughness": 0.4, "Specular": 0.3},
                {"base_color": [0.8, 0.1, 0.1], "roughness": 0.4, "specular": 0.3}),
    "metal": ({"Base Color": (0.9, 0.6, 0.2, 1), "Metallic": 1.0, "Roughness": 0.2,
               "Anisotropic": 0.5},
              {"base_color": [0.9, 0.6, 0.2], "metallic": 1.0, "roughness": 0.2, "anisotropic": 0.5}),
    "glass": ({"Transmission": 1.0, "IOR": 1.45, "Roughness": 0.0},
              {"spec_trans": 1.0, "eta": 1.45, "roughness": 0.0, "specular": None}),
    "sheen": ({"Sheen": 0.7, "Sheen Tint": 0.3, "Specular Tint": 0.4},
              {"sheen": 0.7, "sheen_tint": 0.3, "spec_tint": 0.4}),
    "clearcoat": ({"Clearcoat": 0.8, "Clearcoat Roughness": 0.1},
                  {"clearcoat": 0.8, "clearcoat_gloss": 0.9}),
}


def plain(v):
    return v["value"] if isinstance(v, dict) else v


@pytest.mark.parametrize("preset", sorted(PRESETS))
def test_principled_presets_convert_to_gilabs_principled(tmp_path, preset):
    inputs, changes = PRESETS[preset]
    expected = {k: v for k, v in dict(DEFAULTS, **changes).items() if v is not None}
    m, _ = kit.material(preset, "ShaderNodeBsdfPrincipled", **inputs)
    bsdf, radiance = materials.material_bsdf(m, materials.Conversion(lambda mat, msg: None))
    transmissive = preset == "glass"
    assert bsdf["type"] == ("principled" if transmissive else "twosided") and radiance is None
    inner = bsdf if transmissive else bsdf["bsdf"]
    got = {k: plain(v) for k, v in inner.items() if k != "type"}
    assert got.keys() == expected.keys()
    for k, v in expected.items():
        assert np.allclose(got[k], v, atol=1e-6), (k, got[k], v)
    # and gilab renders it (the parameters are all ones it takes)
    kit.cornell_box()
    bpy.data.objects["Cube"].data.materials[0] = m
    kit.settings("path", spp=2, seed=1, width=16, height=12)
    d = engine.build_scene(bpy.context.evaluated_depsgraph_get(), lambda n: None)
    assert gilab.render(gilab.load_dict(d))["image"].mean() > 0


# --- against Cycles: units of lights and the world, the environment's orientation, framing ---

def cycles(path, spp=256, bounces=0):
    sc = bpy.context.scene
    sc.render.engine = "CYCLES"
    sc.cycles.samples = spp
    sc.cycles.use_denoising = False
    sc.cycles.max_bounces = bounces
    sc.cycles.device = "CPU"
    sc.view_settings.view_transform = "Standard"
    return read(kit.render_to(path))


def lit_plane(setup):
    m, _ = kit.material("grey", **{"Color": (0.5, 0.5, 0.5, 1)})
    kit.plane("ground", 20, (0, 0, 0), (0, 0, 0), m)
    kit.camera((0, 0, 10), (0, 0, 0), lens=200)
    kit.world(color=(0, 0, 0), strength=0.0)
    setup()
    bpy.context.scene.render.resolution_x = bpy.context.scene.render.resolution_y = 32


LIGHTS = {
    "point": lambda: kit.light("POINT", (0, 0, 4), 1000.0, shadow_soft_size=0.0),
    "sun": lambda: setattr(kit.light("SUN", (0, 0, 4), 2.0, angle=0.0), "rotation_euler", (0.3, 0, 0)),
    "square area": lambda: kit.light("AREA", (0.3, 0, 4), 1000.0, size=1.0),
    "rectangle area": lambda: kit.light("AREA", (0, 0, 3), 800.0, shape="RECTANGLE", size=1.5,
                                        size_y=0.5),
    "disk area": lambda: kit.light("AREA", (0, 0.2, 4), 1000.0, shape="DISK", size=1.0),
    "world colour": lambda: kit.world(color=(0.6, 0.8, 1.0), strength=1.5),
    "emission shader": lambda: (bpy.ops.mesh.primitive_plane_add(size=0.5, location=(0, 0, 2),
                                                                 rotation=(math.pi, 0, 0)),
                                bpy.context.object.data.materials.append(
                                    kit.material("lamp", "ShaderNodeEmission",
                                                 **{"Strength": 30.0})[0])),
}


@pytest.mark.parametrize("name", sorted(LIGHTS))
def test_lights_and_world_give_cycles_radiance(tmp_path, name):
    """Direct light on a grey plane, seen from above: gilab's conversion of each light's power
    (point, sun, area, the world's colour, an emitting mesh) against Cycles' own render, within
    1 % over the middle of the image. A wrong unit (pi, 4 pi, a side's area) is 20 % or more."""
    lit_plane(LIGHTS[name])
    ref = cycles(tmp_path / "cycles.exr", bounces=1 if name == "world colour" else 0)
    kit.settings("path", spp=256, seed=1, width=32, height=32, max_depth=3)
    img = read(kit.render_to(tmp_path / "gilab.exr"))
    mid = (slice(8, 24), slice(8, 24))
    ratio = img[mid].mean() / ref[mid].mean()
    assert ref[mid].mean() > 0.01 and abs(ratio - 1) < 0.01, ratio


def test_environment_map_orientation_matches_cycles(tmp_path):
    """An equirectangular map with a colour per direction, seen by a wide camera: gilab's envmap
    frame puts every colour where Cycles puts it: the mean error of each of four views is below
    2 % of the image's mean (0.3-0.7 % measured; a frame turned by a quarter gave 25 %)."""
    h, w = 32, 64
    v, u = np.meshgrid(np.linspace(0, 1, h), np.linspace(0, 1, w), indexing="ij")
    env = np.stack([0.2 + u, 0.2 + v, 0.2 + 0.5 * (1 + np.sin(4 * np.pi * u))], axis=2)
    path = str(tmp_path / "env.exr")
    gilab.write_exr(path, env.astype(np.float32))
    for k, target in enumerate([(1, 0, 0), (0, 1, 0.3), (-1, -0.4, -0.2), (0.2, 0.1, 1)]):
        kit.fresh()
        kit.world(image=path)
        kit.camera((0, 0, 0), target, lens=12)
        bpy.context.scene.render.resolution_x, bpy.context.scene.render.resolution_y = 32, 24
        ref = cycles(tmp_path / ("c%d.exr" % k), spp=16)
        kit.settings("path", spp=16, seed=1, width=32, height=24)
        img = read(kit.render_to(tmp_path / ("g%d.exr" % k)))
        err = np.abs(img - ref).mean() / ref.mean()
        assert err < 0.02, (target, err)


@pytest.mark.parametrize("kind, width, height", [("PERSP", 40, 24), ("PERSP", 24, 40),
                                                 ("ORTHO", 40, 24), ("ORTHO", 24, 40)])
def test_camera_frames_what_cycles_frames(tmp_path, kind, width, height):
    """A smoothly textured plane under a sun, landscape and portrait, perspective and
    orthographic: the same picture as Cycles' within 2 % on average (0.1-0.8 % measured)."""
    tex = str(tmp_path / "smooth.exr")
    y, x = np.meshgrid(np.linspace(0, 1, 8), np.linspace(0, 1, 8), indexing="ij")
    gilab.write_exr(tex, np.stack([x, y, 1 - x * y], axis=2).astype(np.float32) * 0.8 + 0.1)
    m = kit.textured("smooth", tex)
    m.node_tree.nodes["Image Texture"].image.colorspace_settings.name = "Linear"
    kit.plane("ground", 4, (0, 0, 0), (0, 0, 0.3), m)
    cam = kit.camera((0.5, -3, 2.5), (0, 0, 0), lens=30, kind=kind)
    cam.data.ortho_scale = 3.0
    sun = kit.light("SUN", (0, 0, 5), 3.0, angle=0.0)
    sun.rotation_euler = (0.2, 0.1, 0)
    kit.world(color=(0, 0, 0), strength=0.0)
    sc = bpy.context.scene
    sc.render.resolution_x, sc.render.resolution_y = width, height
    ref = cycles(tmp_path / "cycles.exr", spp=64)
    kit.settings("path", spp=64, seed=1, width=width, height=height, max_depth=2)
    img = read(kit.render_to(tmp_path / "gilab.exr"))
    assert np.abs(img - ref).mean() / ref.mean() < 0.02


def test_depth_of_field_blurs_as_cycles_blurs(tmp_path):
    """A checkerboard seen through a wide-open lens focused before it: the blur, about 4 pixels
    wide, matches Cycles' (aperture radius = focal length / 2 f-stops) within 2 % on average,
    where the render without depth of field is 14 % away. At 1024 spp Cycles is 1.5 % from
    itself with another seed, and gilab 1.5 % from Cycles at the f-stop given, 2.2 % at 5 % less
    (the scan in docs/blender.md)."""
    checks = str(tmp_path / "checks.exr")  # 4 x 4 squares, black and white
    gilab.write_exr(checks, np.repeat(np.kron(np.indices((4, 4)).sum(0) % 2, np.ones((8, 8)))
                                      [:, :, None], 3, axis=2).astype(np.float32) * 0.8 + 0.1)
    m = kit.textured("checker", checks)
    tex = m.node_tree.nodes["Image Texture"]
    tex.interpolation = "Closest"
    tex.image.colorspace_settings.name = "Linear"
    kit.plane("ground", 4, (0, 0, 0), (0, 0, 0.3), m)
    cam = kit.camera((0.5, -3, 2.5), (0, 0, 0), lens=40)
    cam.data.dof.use_dof = True
    cam.data.dof.focus_distance = 1.5  # the plane is 4 away: a blur of about 4 pixels
    cam.data.dof.aperture_fstop = 0.2
    sun = kit.light("SUN", (0, 0, 5), 3.0, angle=0.0)
    sun.rotation_euler = (0.2, 0.1, 0)
    kit.world(color=(0, 0, 0), strength=0.0)
    sc = bpy.context.scene
    sc.render.resolution_x, sc.render.resolution_y = 40, 30
    ref = cycles(tmp_path / "cycles.exr", spp=1024)
    kit.settings("path", spp=1024, seed=1, width=40, height=30, max_depth=2)
    img = read(kit.render_to(tmp_path / "gilab.exr"))
    cam.data.dof.use_dof = False
    sharp = read(kit.render_to(tmp_path / "sharp.exr"))
    err, err_sharp = (np.abs(x - ref).mean() / ref.mean() for x in (img, sharp))
    assert err < 0.02 and err_sharp > 0.1, (err, err_sharp)


def test_linked_duplicates_become_instances_of_one_shapegroup(tmp_path):
    kit.cornell_box()
    ball = bpy.data.objects["Sphere"]
    for k, x in enumerate((0.2, 0.5)):
        dup = ball.copy()  # a linked duplicate (Alt-D): the same mesh data
        dup.location = (x, -0.4, 0.2 + 0.3 * k)
        bpy.context.scene.collection.objects.link(dup)
    kit.settings("path", spp=8, seed=4)
    d = engine.build_scene(bpy.context.evaluated_depsgraph_get(), lambda n: None)
    groups = [k for k, v in d.items() if isinstance(v, dict) and v.get("type") == "shapegroup"]
    instances = [v for v in d.values() if isinstance(v, dict) and v.get("type") == "instance"]
    assert len(groups) == 1 and len(instances) == 3
    assert all(i["group"] == {"type": "ref", "id": groups[0]} for i in instances)
    image = read(kit.render_to(tmp_path / "blender.exr"))
    xml = tmp_path / "dups.xml"
    bpy.ops.export_scene.gilab_mitsuba(filepath=str(xml))
    assert 'type="shapegroup"' in xml.read_text()
    assert np.array_equal(image, cli_render(xml, tmp_path / "exe.exr", 8, 4))


def test_compare_integrators_from_python(tmp_path):
    """The side-by-side comparison of the Render properties' button, called from Python: the
    frame is exported into the report, and gilab compare's report measures each configuration
    against a reference (relMSE below 1 for both at these budgets: each sees the box)."""
    from gilab_blender import compare
    kit.cornell_box()
    kit.settings("path", spp=4, seed=1, width=32, height=24)
    out = tmp_path / "report"
    res = compare.compare(bpy.context, ["path", "bdpt:max_depth=4"], str(out),
                          reference_integrator="bdpt", reference_time=2.0, time_budgets="0.3")
    rows = res["results"]
    assert sorted(r["integrator"] for r in rows) == ["bdpt:max_depth=4", "path"]
    assert all(r["status"] == "ok" and 0 < r["error"]["rel_mse"] < 1 for r in rows), rows
    assert all((out / r["error_image"]).exists() for r in rows)
    assert (out / "report.html").exists() and (out / "scene" / "scene.xml").exists()
    with pytest.raises(ValueError, match="no integrator configuration"):
        compare.compare(bpy.context, [" "], str(out))
    # the Render properties' button, headless: it waits for the comparison
    s = bpy.context.scene.gilab
    s.compare_configurations, s.compare_time_budgets = "clamped_ir", "0.2"
    s.compare_reference_time, s.compare_output = 1.0, str(tmp_path / "button")
    assert bpy.ops.gilab.compare_integrators() == {"FINISHED"}
    rows = compare.results(str(tmp_path / "button"))["results"]
    assert [r["integrator"] for r in rows] == ["clamped_ir"] and rows[0]["status"] == "ok"


# --- import ---------------------------------------------------------------------------------

def xml_tree(path):
    import xml.etree.ElementTree as ET
    return ET.parse(str(path)).getroot()


def same_xml(a, b, where="scene"):
    """The same elements, attributes and values; numbers equal to float precision (Blender keeps
    float32, and a light's colour and power are one product in the file); mesh file names
    equal but for their folder, which is named after the scene file."""
    assert a.tag == b.tag, where
    assert sorted(a.attrib) == sorted(b.attrib), (where, a.attrib, b.attrib)
    for k, va in a.attrib.items():
        vb = b.attrib[k]
        if k == "value" and a.attrib.get("name") == "filename":
            assert va.split("/", 1)[-1] == vb.split("/", 1)[-1], (where, va, vb)
            continue
        try:
            fa = [float(x) for x in va.replace(",", " ").split()]
            fb = [float(x) for x in vb.replace(",", " ").split()]
        except ValueError:
            assert va == vb, (where, k, va, vb)
            continue
        assert len(fa) == len(fb) and np.allclose(fa, fb, rtol=2e-6, atol=1e-6), (where, va, vb)
    assert len(a) == len(b), (where, [c.attrib for c in a], [c.attrib for c in b])
    for ca, cb in zip(a, b):
        same_xml(ca, cb, where + "/" + ca.tag + ":" + ca.attrib.get("name", ca.attrib.get("id", "")))


def corners(ply):
    """A PLY mesh written by the export, per triangle corner: positions, normals, uv."""
    d = gilab.xml_to_dict  # (the module reads PLY for us through a one-shape scene)
    scene = ply.with_suffix(".probe.xml")
    scene.write_text('<scene version="3.0.0"><shape type="ply" id="m"><string name="filename" '
                     'value="%s"/></shape></scene>' % ply)
    m = d(str(scene))["m"]
    f = np.asarray(m["faces"]).ravel()
    return [np.asarray(m[k])[f] for k in ("vertex_positions", "vertex_normals", "vertex_texcoords")
            if k in m]


def test_export_import_export_gives_the_same_scene(tmp_path):
    kit.cornell_box()
    ball = bpy.data.objects["Sphere"]
    dup = ball.copy()
    dup.location = (0.3, -0.5, 0.3)
    bpy.context.scene.collection.objects.link(dup)
    glass, _ = kit.material("glass", "ShaderNodeBsdfGlass", **{"IOR": 1.33, "Roughness": 0.2})
    bpy.data.objects["right"].data.materials[0] = glass
    kit.settings("bdpt", spp=8, seed=3, max_depth=7)
    first = tmp_path / "first.xml"
    bpy.ops.export_scene.gilab_mitsuba(filepath=str(first))
    kit.fresh()
    assert bpy.ops.import_scene.gilab_mitsuba(filepath=str(first)) == {"FINISHED"}
    sc = bpy.context.scene
    assert (sc.gilab.integrator, sc.gilab.spp, sc.gilab.params_bdpt.max_depth) == ("bdpt", 8, 7)
    second = tmp_path / "second.xml"
    bpy.ops.export_scene.gilab_mitsuba(filepath=str(second))
    same_xml(xml_tree(first), xml_tree(second))
    plys = sorted(p.name for p in (tmp_path / "first-meshes").iterdir() if p.suffix == ".ply")
    assert plys == sorted(p.name for p in (tmp_path / "second-meshes").iterdir()
                          if p.suffix == ".ply")
    for name in plys:  # the same triangles; normals as Blender keeps custom ones
        a, b = corners(tmp_path / "first-meshes" / name), corners(tmp_path / "second-meshes" / name)
        assert len(a) == len(b) and np.array_equal(a[0], b[0]), name
        if len(a) > 1:
            assert np.abs(a[1] - b[1]).max() < 2e-3, name
        if len(a) > 2:
            assert np.array_equal(a[2], b[2]), name


def test_import_of_a_scene_written_by_hand_renders_as_the_file(tmp_path):
    """The bundled Cornell box (rectangles, cubes, a one-sided area light, a box filter): the
    imported scene, rendered by the engine, is the file's render: the light's pixels and the
    rest of the image agree in the mean to 0.1 % (1e-6 measured: the transforms come back as
    float32). Made two-sided, the light put 10 % more on the rest. A one-sided emitter becomes
    a Mix Shader by Backfacing, which the export reads back as one."""
    box = os.path.join(kit.SOURCE, "scenes", "cornell-box.xml")
    from gilab_blender import importer
    said = importer.import_file(bpy.context, box, lambda m: None)
    assert not any("emission" in s for s in said), said
    assert bpy.context.scene.gilab.rfilter == "box"
    kit.settings("path", spp=256, seed=1, width=48, height=48)
    img = read(kit.render_to(tmp_path / "imported.exr"))
    ref = gilab.render(gilab.load(box, defines={"res": "48"}), spp=256, seed=1)["image"]
    light = ref.mean(axis=2) > 2
    for part in (light, ~light):
        assert abs(img[part].mean() / ref[part].mean() - 1) < 1e-3, (img[part].mean(),
                                                                     ref[part].mean())


def test_animation_keeps_incremental_ir_when_only_lights_move(tmp_path):
    """Frames 1-3 with the area light moving: the incremental IR instance of frame 1 is kept for
    frames 2 and 3 (told what moved); moving a mesh too starts a new one. Each kept frame's left
    and right halves are a new render's of that frame within 3 % in the mean (the kept VPLs are
    another sample of the same estimator; 0.1-0.9 % measured), where frame 1's image is 66 % or
    more away."""
    kit.cornell_box()
    for name in ("point", "spot", "sun"):  # incremental IR takes one area light
        bpy.data.objects.remove(bpy.data.objects[name])
    kit.world(color=(0, 0, 0), strength=0.0)
    lamp = bpy.data.objects["area"]
    sc = bpy.context.scene
    for f, x in ((1, -0.4), (3, 0.4)):
        lamp.location = (x, 0.0, 1.98)
        lamp.keyframe_insert("location", frame=f)
    cube = bpy.data.objects["Cube"]
    cube.keyframe_insert("location", frame=3)
    cube.location.z += 0.1
    cube.keyframe_insert("location", frame=4)
    kit.settings("iir", spp=8, seed=1, width=32, height=24)
    sc.frame_start, sc.frame_end = 1, 4
    sc.render.image_settings.file_format = "OPEN_EXR"
    sc.render.filepath = str(tmp_path / "f_")
    engine.frame_log.clear()
    bpy.ops.render.render(animation=True)
    assert engine.frame_log == [(1, False), (2, True), (3, True), (4, False)], engine.frame_log
    def halves(img):
        return np.array([img[:, :16].mean(), img[:, 16:].mean()])

    for f in (2, 3):
        sc.frame_set(f)
        d = engine.build_scene(bpy.context.evaluated_depsgraph_get(), lambda n: None)
        fresh = halves(gilab.render(gilab.load_dict(d), spp=8, seed=1)["image"])
        kept = halves(read(tmp_path / ("f_%04d.exr" % f)))
        stale = halves(read(tmp_path / "f_0001.exr"))  # what a light that did not move gives
        assert np.all(np.abs(kept / fresh - 1) < 0.03), (f, kept, fresh)
        assert np.all(np.abs(stale / fresh - 1) > 0.3), (f, stale, fresh)


def node_material(name, build):
    """A material whose node tree `build(nodes, links, output)` makes."""
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    nt = m.node_tree
    nt.nodes.clear()
    out = nt.nodes.new("ShaderNodeOutputMaterial")
    build(nt.nodes, nt.links, out)
    return m


def one(kind, **inputs):
    def build(nodes, links, out):
        n = nodes.new(kind)
        for k, v in inputs.items():
            n.inputs[k].default_value = v
        links.new(n.outputs[0], out.inputs["Surface"])
    return build


def mix_by_backfacing(nodes, links, out):
    mix, geo = nodes.new("ShaderNodeMixShader"), nodes.new("ShaderNodeNewGeometry")
    em, dif = nodes.new("ShaderNodeEmission"), nodes.new("ShaderNodeBsdfDiffuse")
    em.inputs["Strength"].default_value = 2.0
    add = nodes.new("ShaderNodeAddShader")
    links.new(em.outputs[0], add.inputs[0])
    links.new(dif.outputs[0], add.inputs[1])
    links.new(geo.outputs["Backfacing"], mix.inputs["Fac"])
    links.new(add.outputs[0], mix.inputs[1])
    links.new(dif.outputs[0], mix.inputs[2])
    links.new(mix.outputs[0], out.inputs["Surface"])


def mixed(nodes, links, out):
    mix = nodes.new("ShaderNodeMixShader")
    mix.inputs["Fac"].default_value = 0.25
    a, b = nodes.new("ShaderNodeBsdfDiffuse"), nodes.new("ShaderNodeBsdfGlossy")
    b.inputs["Roughness"].default_value = 0.0
    links.new(a.outputs[0], mix.inputs[1])
    links.new(b.outputs[0], mix.inputs[2])
    links.new(mix.outputs[0], out.inputs["Surface"])


def checker(nodes):
    tex = nodes.new("ShaderNodeTexImage")
    tex.image = bpy.data.images.load(kit.CHECKER, check_existing=True)
    return tex


def on_normal(nodes, links, out, shader, kind, socket, **inputs):
    """shader's Normal from a `kind` node (Normal Map, Bump) fed by the checker at `socket`."""
    node = nodes.new(kind)
    for k, v in inputs.items():
        node.inputs[k].default_value = v
    links.new(checker(nodes).outputs["Color"], node.inputs[socket])
    links.new(node.outputs["Normal"], shader.inputs["Normal"])
    links.new(shader.outputs[0], out.inputs["Surface"])


def textured_maps(nodes, links, out):
    dif = nodes.new("ShaderNodeBsdfDiffuse")
    tex = checker(nodes)
    tex.interpolation, tex.extension = "Closest", "EXTEND"
    links.new(tex.outputs["Color"], dif.inputs["Color"])
    on_normal(nodes, links, out, dif, "ShaderNodeNormalMap", "Color")


def bumped(nodes, links, out):
    g = nodes.new("ShaderNodeBsdfGlossy")
    g.inputs["Roughness"].default_value = 0.5
    on_normal(nodes, links, out, g, "ShaderNodeBump", "Height", Strength=0.3)


def rgbv(*c):
    return {"type": "rgb", "value": list(c)}


def bitmap(**kw):
    return dict({"type": "bitmap", "filename": os.path.normpath(kit.CHECKER),
                 "filter_type": "bilinear", "wrap_mode": "repeat"}, **kw)


MATERIAL_ROWS = {  # docs/blender.md's table, row by row: (node tree, BSDF, emission)
    "diffuse": (one("ShaderNodeBsdfDiffuse", **{"Color": (0.2, 0.4, 0.6, 1)}),
                {"type": "twosided", "bsdf": {"type": "diffuse", "reflectance": rgbv(0.2, 0.4, 0.6)}},
                None),
    "glossy": (one("ShaderNodeBsdfGlossy", **{"Roughness": 0.5, "Color": (0.9, 0.8, 0.7, 1)}),
               {"type": "twosided", "bsdf": {"type": "roughconductor", "distribution": "ggx",
                                             "alpha": 0.25,
                                             "specular_reflectance": rgbv(0.9, 0.8, 0.7)}}, None),
    "mirror": (one("ShaderNodeBsdfGlossy", **{"Roughness": 0.0}),
               {"type": "twosided", "bsdf": {"type": "conductor",
                                             "specular_reflectance": rgbv(0.8, 0.8, 0.8)}}, None),
    "glass": (one("ShaderNodeBsdfGlass", **{"IOR": 1.33}),
              {"type": "dielectric", "int_ior": 1.33, "ext_ior": 1.0}, None),
    "rough glass": (one("ShaderNodeBsdfGlass", **{"IOR": 1.5, "Roughness": 0.4,
                                                  "Color": (0.9, 1, 1, 1)}),
                    {"type": "roughdielectric", "distribution": "ggx", "alpha": 0.16,
                     "int_ior": 1.5, "ext_ior": 1.0, "specular_transmittance": rgbv(0.9, 1, 1)},
                    None),
    "transparent": (one("ShaderNodeBsdfTransparent"), {"type": "null"}, None),
    "emission": (one("ShaderNodeEmission", **{"Strength": 3.0, "Color": (1, 0.5, 0.25, 1)}),
                 {"type": "twosided", "bsdf": {"type": "diffuse", "reflectance": rgbv(0, 0, 0)}},
                 ([3.0, 1.5, 0.75], True)),
    "one-sided emission": (mix_by_backfacing,
                           {"type": "twosided", "bsdf": {"type": "diffuse",
                                                         "reflectance": rgbv(0.8, 0.8, 0.8)}},
                           ([2.0, 2.0, 2.0], False)),
    "mix": (mixed, {"type": "twosided", "bsdf": {
        "type": "blendbsdf", "weight": 0.25,
        "bsdf_0": {"type": "diffuse", "reflectance": rgbv(0.8, 0.8, 0.8)},
        "bsdf_1": {"type": "conductor", "specular_reflectance": rgbv(0.8, 0.8, 0.8)}}}, None),
    "image and normal map": (textured_maps, {"type": "twosided", "bsdf": {
        "type": "normalmap", "normalmap": bitmap(raw=True),
        "bsdf": {"type": "diffuse", "reflectance": bitmap(filter_type="nearest",
                                                          wrap_mode="clamp")}}}, None),
    "bump": (bumped, {"type": "twosided", "bsdf": {
        "type": "bumpmap", "scale": 0.3, "texture": bitmap(raw=True),
        "bsdf": {"type": "roughconductor", "distribution": "ggx", "alpha": 0.25,
                 "specular_reflectance": rgbv(0.8, 0.8, 0.8)}}}, None),
}


def close(a, b, where=""):
    """Dicts equal, floats to float32 precision (Blender's sockets hold float32)."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and a.keys() == b.keys(), (where, a, b)
        for k in a:
            close(a[k], b[k], where + "/" + k)
    elif isinstance(a, (list, tuple)):
        assert len(a) == len(b), (where, a, b)
        for x, y in zip(a, b):
            close(x, y, where)
    elif isinstance(a, float) or isinstance(b, float):
        assert abs(a - b) <= 1e-6 * max(1.0, abs(b)), (where, a, b)
    else:
        assert a == b, (where, a, b)


@pytest.mark.parametrize("row", sorted(MATERIAL_ROWS))
def test_material_table_rows(tmp_path, row):
    """Each node setup of the table converts to exactly the BSDF and emission listed, says
    nothing (the Bump node its one approximation), and renders."""
    build, bsdf, emission = MATERIAL_ROWS[row]
    m = node_material(row, build)
    said = []
    got, emitted = materials.material_bsdf(m, materials.Conversion(lambda mat, msg: said.append(msg)))
    close(got, bsdf)
    if emission is None:
        assert emitted is None
    else:
        close(emitted.radiance, emission[0])
        assert emitted.two_sided == emission[1]
    assert said == ([materials.BUMP_NOTE] if row == "bump" else [])
    kit.cornell_box()
    bpy.data.objects["Cube"].data.materials[0] = m
    kit.settings("path", spp=2, seed=1, width=16, height=12)
    d = engine.build_scene(bpy.context.evaluated_depsgraph_get(), lambda n: None)
    assert gilab.render(gilab.load_dict(d))["image"].mean() > 0


def test_modifiers_are_applied(tmp_path):
    """A Subdivision Surface modifier on the cube: what is rendered and exported is the
    evaluated mesh (12 triangles become 12 x 4^2), and the engine still equals gilab render."""
    kit.cornell_box()
    cube = bpy.data.objects["Cube"]
    cube.modifiers.new("subdivide", "SUBSURF").levels = 2
    cube.modifiers["subdivide"].render_levels = 2
    kit.settings("path", spp=4, seed=2, width=24, height=18)
    d = engine.build_scene(bpy.context.evaluated_depsgraph_get(), lambda n: None)
    assert len(d["mesh:Cube"]["faces"]) == 12 * 16
    image = read(kit.render_to(tmp_path / "blender.exr"))
    xml = tmp_path / "sub.xml"
    bpy.ops.export_scene.gilab_mitsuba(filepath=str(xml))
    assert np.array_equal(image, cli_render(xml, tmp_path / "exe.exr", 4, 2))


def test_bad_files_are_reported_with_their_location(tmp_path):
    """Import of a file gilab refuses, and export into a folder that does not exist: an error
    in Blender's report naming the place, nothing imported, nothing written."""
    bad = tmp_path / "bad.xml"
    bad.write_text('<scene version="3.0.0">\n  <shape type="sphere"><float name="radius" '
                   'value="big"/></shape>\n</scene>\n')
    before = len(bpy.data.objects)
    with pytest.raises(RuntimeError, match="bad.xml:2"):
        bpy.ops.import_scene.gilab_mitsuba(filepath=str(bad))
    assert len(bpy.data.objects) == before
    kit.cornell_box()
    with pytest.raises(RuntimeError, match="folder does not exist"):
        bpy.ops.export_scene.gilab_mitsuba(filepath=str(tmp_path / "missing" / "box.xml"))
    assert not (tmp_path / "missing").exists()
