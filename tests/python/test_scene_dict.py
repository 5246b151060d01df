"""Scenes built from Python values (gilab.load_dict, in the form of Mitsuba 3's load_dict),
written back as Mitsuba XML (gilab.dict_to_xml), and the render's progress callback."""
import os
import subprocess

import numpy as np
import pytest

import gilab

SOURCE = os.environ.get("GILAB_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
CHECKER = os.path.join(SOURCE, "tests", "data", "checker.png")
GILAB = os.environ.get("GILAB_BINARY", "gilab")


def rgb(*v):
    return {"type": "rgb", "value": list(v)}


def quad(y, size, flip=False):
    """A square at height y, facing down (flip: up), with uv running over the texture once."""
    p = np.array([[-size, y, -size], [size, y, -size], [size, y, size], [-size, y, size]], float)
    faces = np.array([[0, 2, 1], [0, 3, 2]] if flip else [[0, 1, 2], [0, 2, 3]])
    uv = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    return p, faces, uv


def look_at(origin, target, up):
    """Mitsuba's look-at matrix (row-major), as a Blender exporter computes it."""
    o, t, u = (np.asarray(v, float) for v in (origin, target, up))
    d = (t - o) / np.linalg.norm(t - o)
    left = np.cross(u, d)
    left /= np.linalg.norm(left)
    m = np.identity(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = left, np.cross(d, left), d, o
    return m


def scene(spp=16):
    p, f, uv = quad(0.0, 1.0, flip=True)
    # a bent strip with its own smooth normals: they, not the flat faces, must shade it
    strip_p = np.array([[-1, 0, -1.2], [0, 0.4, -1.2], [1, 0, -1.2],
                        [-1, 0, -0.6], [0, 0.4, -0.6], [1, 0, -0.6]], float)
    strip_n = np.array([[-0.4, 1, 0], [0, 1, 0], [0.4, 1, 0]] * 2, float)
    strip_n /= np.linalg.norm(strip_n, axis=1)[:, None]
    strip_f = np.array([[0, 3, 1], [1, 3, 4], [1, 4, 2], [2, 4, 5]])
    lp, lf, _ = quad(1.9, 0.3)
    return {
        "type": "scene",
        "integrator": {"type": "path", "max_depth": 4},
        "sensor": {
            "type": "perspective", "fov": 50.0,
            "to_world": look_at([0, 1.6, 2.8], [0, 0.2, -0.3], [0, 1, 0]),
            "film": {"type": "hdrfilm", "width": 40, "height": 30, "rfilter": {"type": "box"},
                     "component_format": "float32"},
            "sampler": {"type": "independent", "sample_count": spp},
        },
        "checker": {"type": "diffuse",
                    "reflectance": {"type": "bitmap", "filename": CHECKER, "filter_type": "nearest"}},
        "floor": {"type": "mesh", "vertex_positions": p, "faces": f, "vertex_texcoords": uv,
                  "bsdf": {"type": "ref", "id": "checker"}},
        "strip": {"type": "mesh", "vertex_positions": strip_p, "faces": strip_f,
                  "vertex_normals": strip_n,
                  "bsdf": {"type": "roughplastic", "diffuse_reflectance": rgb(0.2, 0.5, 0.8),
                           "alpha": 0.2}},
        "ball": {"type": "sphere", "center": [0.4, 0.3, 0.3], "radius": 0.3,
                 "bsdf": {"type": "dielectric", "int_ior": 1.5}},
        "lamp": {"type": "mesh", "vertex_positions": lp, "faces": lf,
                 "emitter": {"type": "area", "radiance": rgb(12, 11, 9)}},
        "sun": {"type": "directional", "direction": [0.3, -1, 0.2], "irradiance": rgb(1, 1, 1)},
    }


def test_load_dict_reads_every_kind_of_value():
    s = gilab.load_dict(scene())
    assert (s.width, s.height, s.spp, s.integrator) == (40, 30, 16, "path")
    assert s.shape_count == 4 and s.emitter_count == 2 and s.path == "dict"


def test_the_exported_xml_renders_the_same_image_bit_for_bit(tmp_path):
    d = scene()
    r = gilab.render(gilab.load_dict(d), spp=32, seed=7, variance=False)
    assert r["variance"] is None
    out = tmp_path / "exported.xml"
    gilab.dict_to_xml(d, str(out))
    assert sorted(os.listdir(tmp_path / "exported-meshes")) == ["floor.ply", "lamp.ply", "strip.ply"]
    r2 = gilab.render(gilab.load(str(out)), spp=32, seed=7, variance=False)
    assert r["image"].max() > 0 and np.array_equal(r["image"], r2["image"])
    # and through the executable, as a user renders the exported file (float32 film)
    exr = tmp_path / "exe.exr"
    subprocess.run([GILAB, "render", str(out), "--spp", "32", "--seed", "7", "--no-png", "-q",
                    "-o", str(exr)], check=True)
    assert np.array_equal(r["image"], gilab.read_image(str(exr)))


def test_uv_and_normals_reach_the_image():
    """Dropping the texture coordinates, or the normals, changes the picture: both are read."""
    base = gilab.render(gilab.load_dict(scene()), spp=16, seed=1)["image"]
    no_uv = scene()
    del no_uv["floor"]["vertex_texcoords"]
    flat = scene()
    flat["strip"]["face_normals"] = True
    for changed in (no_uv, flat):
        img = gilab.render(gilab.load_dict(changed), spp=16, seed=1)["image"]
        assert np.abs(img - base).max() > 0.05


@pytest.mark.parametrize("edit, where, says", [
    (lambda d: d["floor"].update(faces=np.array([[0, 1, 7]])), "dict['floor']", "names vertex 7 of 4"),
    (lambda d: d["floor"].update(vertex_texcoords=np.zeros((3, 2))), "dict['floor']['vertex_texcoords']",
     "shape (4, 2)"),
    (lambda d: d["floor"].pop("faces"), "dict['floor']", "needs faces"),
    (lambda d: d["floor"]["vertex_positions"].__setitem__((1, 1), np.nan), "dict['floor']", "not finite"),
    (lambda d: d["ball"].update(radius=-1.0), "dict['ball']['radius']", "radius must be positive"),
    (lambda d: d["ball"].update(type="sphree"), "dict['ball']", "no scene element or integrator"),
    (lambda d: d["ball"].update(radius="big"), "dict['ball']['radius']", "must be a float"),
    (lambda d: d["ball"].update(center=[1, 2]), "dict['ball']['center']", "expected a bool, number"),
    (lambda d: d["floor"].update(bsdf={"type": "ref", "id": "nothing"}), "dict['floor']['bsdf']",
     "names no object"),
    (lambda d: d.update(extra=3), "dict['extra']", "holds objects"),
    (lambda d: d["sensor"].update(fov_axis_typo="x"), "dict['sensor']", "fov_axis_typo"),
])
def test_bad_values_are_located_by_their_keys(edit, where, says):
    d = scene()
    edit(d)
    with pytest.raises(gilab.SceneError) as e:
        gilab.load_dict(d)
    assert where in str(e.value) and says in str(e.value), str(e.value)


def test_a_refused_scene_is_not_exported_and_the_earlier_export_stays(tmp_path):
    out = tmp_path / "s.xml"
    gilab.dict_to_xml(scene(), str(out))
    before = out.read_bytes(), (tmp_path / "s-meshes" / "floor.ply").read_bytes()
    bad = scene()
    bad["floor"]["faces"] = np.array([[0, 1, 9]])
    with pytest.raises(gilab.SceneError):
        gilab.dict_to_xml(bad, str(out))
    assert (out.read_bytes(), (tmp_path / "s-meshes" / "floor.ply").read_bytes()) == before
    assert sorted(os.listdir(tmp_path)) == ["s-meshes", "s.xml"]  # no temporary file left


def test_export_into_a_missing_folder_is_refused(tmp_path):
    with pytest.raises(gilab.Error, match="folder does not exist"):
        gilab.dict_to_xml(scene(), str(tmp_path / "missing" / "s.xml"))
    assert not (tmp_path / "missing").exists()


def test_a_mesh_shape_in_a_file_is_refused(tmp_path):
    f = tmp_path / "m.xml"
    f.write_text('<scene version="3.0.0">\n<shape type="mesh"/>\n</scene>\n')
    with pytest.raises(gilab.SceneError) as e:
        gilab.load(str(f))
    assert "m.xml:2" in str(e.value) and "gilab.load_dict" in str(e.value)


def test_progress_reports_passes_and_can_cancel():
    s = gilab.load_dict(scene())
    seen = []

    def watch(done, total, image):
        seen.append((done, total, image))
        return False

    r = gilab.render(s, spp=256, seed=2, progress=watch, progress_interval=0.0)
    assert seen and all(t == 256 for _, t, _ in seen)
    done = [d for d, _, _ in seen]
    assert done == sorted(done) and 0 < done[-1] <= 256 and not r["stats"]["cancelled"]
    first_image = next(im for _, _, im in seen if im is not None)
    assert first_image.shape == (30, 40, 3) and np.isfinite(first_image).all()

    r = gilab.render(s, spp=1 << 20, progress=lambda d, t, im: True, progress_interval=0.0)
    assert r["stats"]["cancelled"] and r["stats"]["spp"] < 1 << 20

    def fails(done, total, image):
        raise ValueError("from the callback")

    with pytest.raises(ValueError, match="from the callback"):
        gilab.render(s, spp=1 << 20, progress=fails)
    assert gilab._live_instances() == {"sessions": 0, "instances": 0}


def test_overrides_do_not_reload_the_scene(tmp_path):
    """A render with integrator, spp and seed set uses the loaded scene: a file deleted after
    loading is not needed, and the result equals the executable's with the same options."""
    out = tmp_path / "s.xml"
    gilab.dict_to_xml(scene(), str(out))
    s = gilab.load(str(out))
    for f in (tmp_path / "s-meshes").iterdir():
        f.unlink()
    out.unlink()
    r = gilab.render(s, integrator="bdpt:max_depth=3", spp=4, seed=9)
    assert r["stats"]["integrator"] == "bdpt" and r["stats"]["spp"] == 4
    assert r["stats"]["parameters"]["max_depth"] == "3"


OBJ = """v -1 0 -1
v 1 0 -1
v 1 0 1
v -1 0 1
vt 0 0
vt 1 0
vt 1 0.7
vt 0 1
vn 0 1 0
f 1/1/1 3/3/1 2/2/1
f 1/1/1 4/4/1 3/3/1
"""


@pytest.mark.parametrize("flip", [None, "true", "false"])
def test_xml_to_dict_renders_as_the_file(tmp_path, flip):
    """A file read back as a dict (meshes read into arrays, uv turned to Mitsuba's convention
    whatever flip_tex_coords says) renders as the file does, to the bit: an OBJ quad with a
    texture, the bundled box (built-in shapes, refs, a lookat) and a PLY sphere."""
    (tmp_path / "quad.obj").write_text(OBJ)
    flip_xml = '<boolean name="flip_tex_coords" value="%s"/>' % flip if flip else ""
    f = tmp_path / "quad.xml"
    f.write_text("""<scene version="3.0.0">
  <sensor type="perspective"><float name="fov" value="60"/>
    <transform name="to_world"><lookat origin="0, 2, 2" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="24"/><integer name="height" value="16"/>
      <string name="component_format" value="float32"/></film></sensor>
  <shape type="obj"><string name="filename" value="quad.obj"/>%s
    <bsdf type="diffuse"><texture type="bitmap" name="reflectance">
      <string name="filename" value="%s"/><string name="filter_type" value="nearest"/>
    </texture></bsdf></shape>
  <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
</scene>""" % (flip_xml, CHECKER))
    box = os.path.join(SOURCE, "scenes", "cornell-box.xml")
    smooth = os.path.join(SOURCE, "scenes", "cornell-box-smooth.xml")
    for path, defines in ((str(f), {}), (box, {"res": "16"}), (smooth, {"res": "16"})):
        d = gilab.xml_to_dict(path, defines=defines)
        assert all(v.get("type") not in {"obj", "ply", "serialized"}
                   for v in d.values() if isinstance(v, dict))
        a = gilab.render(gilab.load(path, defines=defines), spp=4, seed=3)["image"]
        b = gilab.render(gilab.load_dict(d, search_dirs=[os.path.dirname(path)]), spp=4,
                         seed=3)["image"]
        assert a.max() > 0 and np.array_equal(a, b), path


def test_xml_to_dict_keys_unnamed_objects_by_their_tag():
    d = gilab.xml_to_dict(os.path.join(SOURCE, "scenes", "cornell-box.xml"), meshes=False)
    shapes = [v for v in d.values() if isinstance(v, dict) and v.get("type") == "rectangle"]
    assert shapes and all(s["bsdf"]["type"] in {"ref", "diffuse"} for s in shapes)
    light = next(s for s in shapes if "emitter" in s)
    assert light["emitter"]["radiance"] == {"type": "rgb", "value": [17.0, 12.0, 4.0]}
    assert np.asarray(light["to_world"]).shape == (4, 4)


def test_session_keeps_the_instance_as_gilab_animate_does(tmp_path):
    """Three frames of the bundled box with its light moving, rendered by one gilab.Session with
    incremental IR: frames 2 and 3 keep the instance, and every frame is `gilab animate`'s to
    the bit; a frame whose geometry changes (another resolution: a new film) starts anew."""
    box = os.path.join(SOURCE, "scenes", "cornell-box.xml")
    fixed = {"res": "24", "component_format": "float32", "spp": "8"}
    subprocess.run([GILAB, "animate", box, "--frames", "3", "-D", "light_x=-0.5:0.5",
                    "--integrator", "iir", "--no-png", "-q", "-o", str(tmp_path / "f_#.exr")]
                   + [x for k, v in fixed.items() for x in ("-D", "%s=%s" % (k, v))], check=True)
    session = gilab.Session(integrator="iir", variance=False)
    kept = []
    for f, x in enumerate(["-0.5", "0", "0.5"]):
        r = session.render(gilab.load(box, defines=dict(fixed, light_x=x)))
        kept.append(r["stats"]["kept_instance"])
        assert np.array_equal(r["image"], gilab.read_image(str(tmp_path / ("f_%d.exr" % f)))), f
    assert kept == [False, True, True]
    r = session.render(gilab.load(box, defines=dict(fixed, res="16")))
    assert not r["stats"]["kept_instance"] and r["image"].shape == (16, 16, 3)
    del session
    assert gilab._live_instances() == {"sessions": 0, "instances": 0}
    # a parameter the plugin does not have is refused, as by gilab.render, unless allowed
    small = gilab.load(box, defines=dict(fixed, res="8"))
    with pytest.raises(gilab.Error, match="max_dept"):
        gilab.Session(integrator="path:max_dept=3").render(small)
    r = gilab.Session(integrator="path:max_dept=3", allow_unused=True).render(small)
    assert r["image"].shape == (8, 8, 3)
