"""bench/mitsuba_to_pbrt.py, which writes the peer benchmark's textured scene in pbrt-v4's
format: the camera, transforms, meshes and materials it translates, and what it refuses."""
import math
import os
import re
import struct
import subprocess
import sys

import numpy as np
import pytest

SOURCE = os.environ.get("GILAB_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(SOURCE, "bench"))
import mitsuba_to_pbrt  # noqa: E402

OBJ = """v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 0 1
vn 0 0.6 0.8
f 1/1/1 2/2/1 3/3/2
f 1/1/2 3/3/2 4/4/1
"""

SCENE = """<scene version="0.6.0">
  <integrator type="path"><integer name="maxDepth" value="8"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="60"/>
    <transform name="toWorld">
      <rotate y="1" angle="30"/>
      <translate x="1" y="2" z="3"/>
    </transform>
    <sampler type="independent"><integer name="sampleCount" value="16"/></sampler>
    <film type="hdrfilm">
      <integer name="width" value="350"/><integer name="height" value="200"/>
      <rfilter type="box"/>
    </film>
  </sensor>
  <bsdf type="twosided" id="Plastic">
    <bsdf type="roughplastic">
      <float name="alpha" value="0.1"/><string name="distribution" value="ggx"/>
      <float name="intIOR" value="1.5"/><float name="extIOR" value="1"/>
      <texture name="diffuseReflectance" type="bitmap">
        <string name="filename" value="wood.png"/><string name="filterType" value="trilinear"/>
      </texture>
    </bsdf>
  </bsdf>
  <bsdf type="mask" id="Blinds">
    <rgb name="opacity" value="0.6, 0.6, 0.6"/>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.5, 0.4, 0.3"/></bsdf>
  </bsdf>
  <shape type="obj">
    <string name="filename" value="quad.obj"/>
    <transform name="toWorld"><scale value="2"/></transform>
    <ref id="Plastic"/>
  </shape>
  <shape type="obj">
    <string name="filename" value="quad.obj"/>
    <boolean name="faceNormals" value="true"/>
    <ref id="Blinds"/>
  </shape>
  <shape type="obj">
    <string name="filename" value="quad.obj"/>
    <bsdf type="roughconductor">
      <float name="alpha" value="0.2"/><string name="distribution" value="ggx"/>
      <rgb name="specularReflectance" value="0.5, 0.5, 0.5"/>
      <rgb name="eta" value="2, 2, 2"/><rgb name="k" value="3, 3, 3"/>
    </bsdf>
  </shape>
  <shape type="rectangle"><ref id="Blinds"/></shape>
  <emitter type="constant"><spectrum name="radiance" value="5"/></emitter>
</scene>
"""


def read_ply(path):
    """(vertex property names, vertex rows, faces) of a binary little-endian PLY of triangles."""
    data = open(path, "rb").read()
    head, body = data.split(b"end_header\n", 1)
    lines = head.decode().splitlines()
    nv = int(next(l for l in lines if l.startswith("element vertex")).split()[2])
    nf = int(next(l for l in lines if l.startswith("element face")).split()[2])
    names = [l.split()[2] for l in lines if l.startswith("property float")]
    verts = np.frombuffer(body[:nv * 4 * len(names)], "<f4").reshape(nv, len(names))
    rest = body[nv * 4 * len(names):]
    assert len(rest) == nf * 13
    faces = [struct.unpack_from("<B3i", rest, 13 * i) for i in range(nf)]
    assert all(f[0] == 3 for f in faces)
    return names, verts, [f[1:] for f in faces]


def matrix(text):
    """The 4x4 matrix of a pbrt Transform/ConcatTransform line (given column by column)."""
    return np.array(re.search(r"\[([^\]]*)\]", text).group(1).split(), float).reshape(4, 4).T


@pytest.fixture()
def converted(tmp_path):
    (tmp_path / "quad.obj").write_text(OBJ)
    (tmp_path / "wood.png").write_bytes(b"")
    (tmp_path / "scene.xml").write_text(SCENE)
    os.makedirs(tmp_path / "out")
    mitsuba_to_pbrt.Converter(str(tmp_path / "scene.xml"), str(tmp_path / "out"), []).run()
    return tmp_path, (tmp_path / "out" / "scene.pbrt").read_text().splitlines()


def test_the_camera_sees_what_mitsubas_sees(converted):
    _, lines = converted
    cam = matrix(next(l for l in lines if l.startswith("Transform")))
    c, s = math.cos(math.radians(30)), math.sin(math.radians(30))
    to_world = np.array([[c, 0, s, 1], [0, 1, 0, 2], [-s, 0, c, 3], [0, 0, 0, 1]])
    # pbrt's camera-from-world, after Mitsuba's camera-to-world, is the mirror that turns
    # Mitsuba's right-handed camera space into pbrt's left-handed one
    assert np.allclose(cam @ to_world, np.diag([-1, 1, 1, 1]), atol=1e-7)
    fov = float(next(l for l in lines if l.startswith("Camera")).split()[-1])
    # Mitsuba's 60 degrees span the width (fovAxis x); pbrt's span the shorter side
    assert fov == pytest.approx(math.degrees(2 * math.atan(math.tan(math.radians(30)) * 200 / 350)))
    assert 'Integrator "path" "integer maxdepth" 7' in lines  # pbrt counts bounces
    assert any('"integer xresolution" 350 "integer yresolution" 200' in l for l in lines)


def test_meshes_become_ply_with_their_normals_unless_face_normals(converted):
    tmp, lines = converted
    names, verts, faces = read_ply(tmp / "out" / "mesh1.ply")
    assert names == ["x", "y", "z", "nx", "ny", "nz", "u", "v"]
    # one vertex per distinct corner (the first corner has two normals); the OBJ's winding kept
    assert len(verts) == 5 and faces == [(0, 1, 2), (3, 2, 4)]
    assert np.allclose(verts[2], [1, 1, 0, 0, 0.6, 0.8, 1, 1])
    assert np.allclose(verts[3], [0, 0, 0, 0, 0.6, 0.8, 0, 0])
    assert np.allclose(verts[4], [0, 1, 0, 0, 0, 1, 0, 1])
    # without normals, corners that differ only in theirs are one vertex
    flat_names, flat, flat_faces = read_ply(tmp / "out" / "mesh2.ply")
    assert flat_names == ["x", "y", "z", "u", "v"] and len(flat) == 4
    assert flat_faces == [(0, 1, 2), (0, 2, 3)]
    shape = lines.index('  Shape "plymesh" "string filename" "mesh1.ply"')
    assert np.allclose(matrix(lines[shape - 1]), np.diag([2, 2, 2, 1]))
    # the third shape names the first one's mesh again: written once
    assert lines.count('  Shape "plymesh" "string filename" "mesh1.ply"') == 2
    assert not (tmp / "out" / "mesh3.ply").exists()
    # a rectangle's uv as Mitsuba's: v runs down the image, pbrt's t up it
    assert any('"point3 P" [-1 -1 0  1 -1 0  1 1 0  -1 1 0] "point2 uv" [0 1 1 1 1 0 0 0]' in l
               for l in lines)


def test_materials_are_pbrts_nearest(converted):
    tmp, lines = converted
    text = "\n".join(lines)
    tex = re.search(r'Texture "(\w+)" "spectrum" "imagemap" "string filename" "([^"]+)" '
                    r'"string filter" "trilinear"', text)
    assert tex and tex.group(2) == str(tmp / "wood.png")
    assert re.search(rf'"coateddiffuse" "texture reflectance" "{tex.group(1)}" "float eta" 1.5 '
                     r'"float roughness" 0.1 "bool remaproughness" false', text)
    # the mask's opacity is the shape's alpha
    assert 'Shape "plymesh" "string filename" "mesh2.ply" "float alpha" 0.6' in text
    # specularReflectance 0.5 scales the normal-incidence Fresnel of eta 2, k 3: (1 + 9) / (9 + 9)
    r0 = 0.5 * 10 / 18
    assert f'"conductor" "rgb reflectance" [{r0:.6g} {r0:.6g} {r0:.6g}] "float roughness" 0.2' in text
    assert 'LightSource "infinite" "rgb L" [5.0 5.0 5.0]' in text


@pytest.mark.parametrize("change, replacement, at, message", [
    ('<string name="distribution" value="ggx"/>', '<string name="distribution" value="beckmann"/>',
     '<bsdf type="roughplastic">', "GGX only"),
    # left out, the distribution is Mitsuba's default, beckmann: refused, not taken as GGX
    ('<float name="alpha" value="0.2"/><string name="distribution" value="ggx"/>',
     '<float name="alpha" value="0.2"/>', '<bsdf type="roughconductor">', "default is beckmann"),
    ('<float name="intIOR" value="1.5"/>', '<float name="unknownProperty" value="1"/>',
     '<float name="unknownProperty"', 'not translated for <bsdf type="roughplastic">'),
    ('<float name="intIOR" value="1.5"/>', '<string name="intIOR" value="bk7"/>',
     '<string name="intIOR"', "expected numbers, found 'bk7'"),
    ('<shape type="obj">', '<shape type="cylinder">', '<shape type="cylinder">',
     "not translated to pbrt-v4"),
    ('<ref id="Blinds"/>', '<ref id="Nothing"/>', '<ref id="Nothing"',
     "no element has the id 'Nothing'"),
    ('<float name="fov" value="60"/>', '', '<sensor type="perspective">', "needs its fov"),
    ('<scene version="0.6.0">', '<scene version="3.0.0">', '<scene', "only 0.x files"),
    ('</scene>', '', None, "not well-formed XML"),
])
def test_what_it_cannot_state_is_refused_with_the_element_named(tmp_path, change, replacement,
                                                                at, message):
    text = SCENE.replace(change, replacement, 1)
    (tmp_path / "quad.obj").write_text(OBJ)
    (tmp_path / "wood.png").write_bytes(b"")
    (tmp_path / "scene.xml").write_text(text)
    run = subprocess.run([sys.executable, os.path.join(SOURCE, "bench", "mitsuba_to_pbrt.py"),
                          str(tmp_path / "scene.xml"), str(tmp_path / "out")],
                         capture_output=True, text=True)
    assert run.returncode != 0
    assert str(tmp_path / "scene.xml") in run.stderr and message in run.stderr
    assert "Traceback" not in run.stderr
    if at:  # the file's line of the element the error is about
        line = next(i for i, l in enumerate(text.splitlines(), 1) if at in l)
        assert f"scene.xml:{line}: {at}" in run.stderr, run.stderr
