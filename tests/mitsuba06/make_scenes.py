#!/usr/bin/env python3
"""Writes the Mitsuba 0.6 comparison scenes (tests/mitsuba06/README.md) into a folder: 0.5-format
scene files with the meshes (OBJ, PLY, serialized) and the JPEG textures they use.

    python3 make_scenes.py OUT_DIR

Everything here is generated, so that the scenes are data of this project and nothing fetched.
Needs NumPy and Pillow (Debian: python3-numpy, python3-pil)."""
import math
import os
import struct
import sys
import zlib

import numpy as np
from PIL import Image


def texture(w, h):
    """An image whose every part says where it is: a 4 x 3 grid of distinct colours, a dark
    diagonal from the top-left corner, and a white dot near the top-right one."""
    img = np.zeros((h, w, 3), np.uint8)
    colours = [(230, 40, 40), (40, 200, 60), (50, 70, 230), (240, 220, 40), (220, 60, 220),
               (40, 210, 220), (250, 140, 30), (140, 90, 40), (120, 240, 140), (170, 170, 170),
               (90, 40, 140), (250, 190, 200)]
    for y in range(h):
        for x in range(w):
            img[y, x] = colours[(y * 3 // h) * 4 + x * 4 // w]
            if abs(x / w - y / h) < 0.04:
                img[y, x] = (20, 20, 20)
            if (x - 0.85 * w) ** 2 + (y - 0.15 * h) ** 2 < (0.06 * w) ** 2:
                img[y, x] = (255, 255, 255)
    return img


def bricks(w, h):
    """A fine brick pattern with mortar lines, for filtering under minification."""
    img = np.full((h, w, 3), (170, 60, 40), np.uint8)
    bh, bw = 8, 16
    for y in range(h):
        for x in range(w):
            row = y // bh
            xx = x + (bw // 2 if row % 2 else 0)
            if y % bh == 0 or xx % bw == 0:
                img[y, x] = (200, 200, 190)
    return img


# A quad in the z = 0 plane, [-1, 1]^2, two triangles, with uv spanning [u0, u1] x [v0, v1] as a
# modelling program writes them (v up the quad).
def quad(u0=-0.25, u1=1.75, v0=-0.25, v1=1.75):
    p = [(-1, -1, 0), (1, -1, 0), (1, 1, 0), (-1, 1, 0)]
    uv = [(u0, v0), (u1, v0), (u1, v1), (u0, v1)]
    n = [(0, 0, 1)] * 4
    return p, n, uv, [(0, 1, 2), (0, 2, 3)]


def faceted(kind):
    """A mesh with sharp and soft edges and no normals: a hexagonal prism (90 and 60 degree
    edges) or a coarse UV sphere (about 22 degrees between faces)."""
    p, tris = [], []
    if kind == "prism":
        k = 6
        for i in range(k):
            a = 2 * math.pi * i / k
            p += [(math.cos(a), math.sin(a), -1), (math.cos(a), math.sin(a), 1)]
        for i in range(k):
            j = (i + 1) % k
            tris += [(2 * i, 2 * j, 2 * j + 1), (2 * i, 2 * j + 1, 2 * i + 1)]
        top, bot = len(p), len(p) + 1
        p += [(0, 0, 1), (0, 0, -1)]
        for i in range(k):
            j = (i + 1) % k
            tris += [(2 * i + 1, 2 * j + 1, top), (2 * j, 2 * i, bot)]
    else:
        rings, segs = 8, 16
        for r in range(rings + 1):
            t = math.pi * r / rings
            for s in range(segs):
                f = 2 * math.pi * s / segs
                p.append((math.sin(t) * math.cos(f), math.sin(t) * math.sin(f), math.cos(t)))
        for r in range(rings):
            for s in range(segs):
                a, b = r * segs + s, r * segs + (s + 1) % segs
                c, d = a + segs, b + segs
                if r > 0:
                    tris.append((a, c, b))
                if r < rings - 1:
                    tris.append((b, c, d))
    return p, tris


def write_obj(path, p, n, uv, tris):
    with open(path, "w") as f:
        for v in p:
            f.write("v %g %g %g\n" % v)
        for v in n or []:
            f.write("vn %g %g %g\n" % v)
        for v in uv or []:
            f.write("vt %g %g\n" % v)
        for t in tris:
            a, b, c = (i + 1 for i in t)
            if uv and n:
                f.write("f %d/%d/%d %d/%d/%d %d/%d/%d\n" % (a, a, a, b, b, b, c, c, c))
            elif uv:
                f.write("f %d/%d %d/%d %d/%d\n" % (a, a, b, b, c, c))
            else:
                f.write("f %d %d %d\n" % (a, b, c))


def write_ply(path, p, n, uv, tris, uv_names=("u", "v"), colours=None):
    with open(path, "w") as f:
        f.write("ply\nformat ascii 1.0\nelement vertex %d\n" % len(p))
        f.write("property float x\nproperty float y\nproperty float z\n")
        if n:
            f.write("property float nx\nproperty float ny\nproperty float nz\n")
        if uv:
            f.write("property float %s\nproperty float %s\n" % uv_names)
        if colours:
            f.write("property uchar red\nproperty uchar green\nproperty uchar blue\n")
        f.write("element face %d\nproperty list uchar int vertex_indices\nend_header\n"
                % len(tris))
        for i, v in enumerate(p):
            row = (list(v) + (list(n[i]) if n else []) + (list(uv[i]) if uv else []) +
                   (list(colours[i]) if colours else []))
            f.write(" ".join("%g" % x for x in row) + "\n")
        for t in tris:
            f.write("3 %d %d %d\n" % t)


def write_serialized(path, meshes):
    """Mitsuba's serialized format, version 4, single precision: one zlib stream per mesh, then
    the table of their offsets."""
    out, offsets = b"", []
    for name, p, n, uv, tris in meshes:
        flags = 0x1000 | (0x0001 if n else 0) | (0x0002 if uv else 0)
        body = struct.pack("<I", flags) + name.encode() + b"\0"
        body += struct.pack("<QQ", len(p), len(tris))
        for arr in (p, n or [], uv or []):
            for v in arr:
                body += struct.pack("<%df" % len(v), *v)
        for t in tris:
            body += struct.pack("<3I", *t)
        offsets.append(len(out))
        out += struct.pack("<HH", 0x041C, 4) + zlib.compress(body)
    for o in offsets:
        out += struct.pack("<Q", o)
    out += struct.pack("<I", len(meshes))
    with open(path, "wb") as f:
        f.write(out)


HEADER = """<?xml version="1.0" encoding="utf-8"?>
<!-- Generated by tests/mitsuba06/make_scenes.py: {what} -->
<scene version="0.6.0">
\t<default name="spp" value="64"/>
\t<integrator type="path"><integer name="maxDepth" value="{depth}"/></integrator>
\t<sensor type="perspective">
\t\t<float name="fov" value="{fov}"/>
\t\t<transform name="toWorld"><lookat origin="{origin}" target="{target}" up="0, 1, 0"/></transform>
\t\t<sampler type="independent"><integer name="sampleCount" value="$spp"/></sampler>
\t\t<film type="hdrfilm">
\t\t\t<integer name="width" value="{w}"/><integer name="height" value="{h}"/>
\t\t\t<boolean name="banner" value="false"/>
\t\t</film>
\t</sensor>
"""


def header(what, w=384, h=256, fov=40, origin="0, 0, 12", target="0, 0, 0", depth=2):
    return HEADER.format(what=what, w=w, h=h, fov=fov, origin=origin, target=target,
                         depth=depth)


def write_scene(out, name, body):
    with open(os.path.join(out, name), "w") as f:
        f.write(body + "</scene>\n")


def at(x, y, extra=""):
    return ('<transform name="toWorld">%s<translate x="%g" y="%g"/></transform>'
            % (extra, x, y))


def textured(filename, extra=""):
    return ('<bsdf type="diffuse"><texture type="bitmap" name="reflectance">'
            '<string name="filename" value="%s"/>%s</texture></bsdf>' % (filename, extra))


def main(out):
    os.makedirs(out, exist_ok=True)
    Image.fromarray(texture(64, 32)).save(os.path.join(out, "where.jpg"), quality=95)
    Image.fromarray(texture(96, 40)).save(os.path.join(out, "where-npot.jpg"), quality=95)
    Image.fromarray(bricks(256, 256)).save(os.path.join(out, "bricks.jpg"), quality=95)
    # with an alpha channel that falls from 1 to 0.2 across the image: a renderer that
    # multiplies the colours by it (as image libraries do when asked for associated alpha)
    # shows a darker picture than Mitsuba, which reads the colours as stored
    rgba = texture(64, 32)
    alpha = np.tile(np.linspace(255, 50, 64).astype(np.uint8), (32, 1))[..., None]
    Image.fromarray(np.concatenate([rgba, alpha], axis=2), "RGBA").save(
        os.path.join(out, "where-alpha.png"))

    # 1. every mesh format's texture coordinates, one quad each, uv beyond [0, 1] (wrapping)
    p, n, uv, tris = quad()
    write_obj(os.path.join(out, "quad.obj"), p, n, uv, tris)
    write_ply(os.path.join(out, "quad-uv.ply"), p, n, uv, tris)
    write_ply(os.path.join(out, "quad-st.ply"), p, n, uv, tris, ("s", "t"))
    write_serialized(os.path.join(out, "quads.serialized"),
                     [("plain", p, n, uv, tris), ("shifted", p, n, quad(0.1, 0.9, 0.3, 1.2)[2],
                                                  tris)])
    shapes = [
        ('obj', '<string name="filename" value="quad.obj"/>', -4.4, 1.1),
        ('obj', '<string name="filename" value="quad.obj"/>'
                '<boolean name="flipTexCoords" value="false"/>', -2.2, 1.1),
        ('ply', '<string name="filename" value="quad-uv.ply"/>', 0, 1.1),
        ('ply', '<string name="filename" value="quad-st.ply"/>', 2.2, 1.1),
        ('serialized', '<string name="filename" value="quads.serialized"/>', 4.4, 1.1),
        ('serialized', '<string name="filename" value="quads.serialized"/>'
                       '<integer name="shapeIndex" value="1"/>', -4.4, -1.1),
        ('rectangle', '', -2.2, -1.1),
        ('cube', '', 0, -1.1),
        ('disk', '', 2.2, -1.1),
        ('sphere', '', 4.4, -1.1),
    ]
    s = header("each mesh format's texture coordinates, against Mitsuba 0.6", w=512, h=224,
               fov=50)
    s += '\t<emitter type="constant"><spectrum name="radiance" value="1"/></emitter>\n'
    for kind, params, x, y in shapes:
        extra = '<rotate x="1" angle="25"/><rotate y="1" angle="30"/>' if kind in (
            "cube", "sphere") else ""
        # 0.6's disk leaves its uv partials unset, and EWA lookups then read a previous hit's
        # footprint (blocks of blurred texture): the disk is compared without filtering
        filt = '<string name="filterType" value="nearest"/>' if kind == "disk" else ""
        s += '\t<shape type="%s">%s%s%s</shape>\n' % (kind, params, at(x, y, extra),
                                                      textured("where.jpg", filt))
    write_scene(out, "uv-formats.xml", s)

    # 2. the bitmap's own parameters: scale and offset, wrap modes, filters, a texture declared
    # at the top level, a non-power-of-two image, gamma
    s = header("the bitmap texture's parameters, against Mitsuba 0.6", w=512, h=336, fov=52)
    s += '\t<emitter type="constant"><spectrum name="radiance" value="1"/></emitter>\n'
    s += ('\t<texture type="bitmap" id="shared"><string name="filename" value="where.jpg"/>'
          '</texture>\n')
    cases = [
        '<float name="uscale" value="2"/><float name="vscale" value="3"/>',
        '<float name="uoffset" value="0.3"/><float name="voffset" value="-0.2"/>',
        '<float name="uvscale" value="1.5"/>',
        '<string name="wrapMode" value="mirror"/>',
        '<string name="wrapModeU" value="clamp"/><string name="wrapModeV" value="mirror"/>',
        '<string name="filterType" value="nearest"/>',
        '<string name="filterType" value="trilinear"/>',
        '<float name="gamma" value="1.6"/>',
        '<string name="wrapModeU" value="zero"/><string name="wrapModeV" value="one"/>',
        '<string name="filterType" value="ewa"/><float name="maxAnisotropy" value="4"/>'
        '<boolean name="cache" value="false"/>',
    ]
    spots = [(-4.4 + 2.2 * (i % 5), 2.2 - 2.2 * (i // 5)) for i in range(15)]
    for (x, y), extra in zip(spots, cases):
        s += '\t<shape type="obj"><string name="filename" value="quad.obj"/>%s%s</shape>\n' % (
            at(x, y), textured("where.jpg", extra))
    for (x, y), extra in zip(spots[12:], ['', '<string name="channel" value="a"/>',
                                          '<string name="channel" value="g"/>']):
        s += '\t<shape type="obj"><string name="filename" value="quad.obj"/>%s%s</shape>\n' % (
            at(x, y), textured("where-alpha.png", extra))
    s += ('\t<shape type="obj"><string name="filename" value="quad.obj"/>%s'
          '<bsdf type="diffuse"><ref name="reflectance" id="shared"/></bsdf></shape>\n'
          % at(*spots[10]))
    s += '\t<shape type="obj"><string name="filename" value="quad.obj"/>%s%s</shape>\n' % (
        at(*spots[11]), textured("where-npot.jpg"))
    write_scene(out, "bitmap-params.xml", s)

    # 3. a textured floor and wall seen at grazing angles: placement and filtering of a fine
    # pattern under minification, lit by a point light and the sky
    big = quad(0, 8, 0, 8)
    write_serialized(os.path.join(out, "room.serialized"), [("floor",) + big])
    s = header("a fine texture under minification, against Mitsuba 0.6", w=384, h=256, fov=60,
               origin="0, 1.2, 6", target="0, 0.2, -4", depth=3)
    s += ('\t<emitter type="point"><point name="position" x="0.5" y="3" z="0"/>'
          '<spectrum name="intensity" value="12"/></emitter>\n')
    s += '\t<emitter type="constant"><spectrum name="radiance" value="0.3"/></emitter>\n'
    s += ('\t<shape type="serialized"><string name="filename" value="room.serialized"/>'
          '<transform name="toWorld"><scale value="6"/><rotate x="1" angle="-90"/></transform>'
          '%s</shape>\n' % textured("bricks.jpg"))
    s += ('\t<shape type="serialized"><string name="filename" value="room.serialized"/>'
          '<transform name="toWorld"><scale value="6"/><translate z="-6"/></transform>'
          '%s</shape>\n' % textured("bricks.jpg", '<float name="uscale" value="0.5"/>'))
    write_scene(out, "minified.xml", s)

    # 4. conductors with an exterior index other than air's (0.6's extEta)
    s = header("conductor and roughconductor with extEta, against Mitsuba 0.6", w=384, h=192,
               fov=40)
    s += ('\t<emitter type="directional"><vector name="direction" x="-0.4" y="-0.6" z="-1"/>'
          '<spectrum name="irradiance" value="3"/></emitter>\n')
    s += '\t<emitter type="constant"><spectrum name="radiance" value="0.5"/></emitter>\n'
    s += ('\t<shape type="rectangle"><transform name="toWorld"><scale value="20"/>'
          '<translate z="-2"/></transform>%s</shape>\n'
          % textured("where.jpg", '<float name="uvscale" value="6"/>'))
    mats = [
        '<bsdf type="conductor"><string name="material" value="Cu"/></bsdf>',
        '<bsdf type="conductor"><string name="material" value="Cu"/>'
        '<float name="extEta" value="1.5"/></bsdf>',
        '<bsdf type="roughconductor"><string name="material" value="Au"/>'
        '<float name="alpha" value="0.2"/><string name="extEta" value="water"/></bsdf>',
        '<bsdf type="roughconductor"><string name="material" value="Al"/>'
        '<string name="distribution" value="ggx"/><float name="alpha" value="0.3"/>'
        '<float name="extEta" value="1.8"/></bsdf>',
    ]
    for i, m in enumerate(mats):
        s += ('\t<shape type="sphere"><point name="center" x="%g" y="0" z="0"/>'
              '<float name="radius" value="1"/>%s</shape>\n' % (-3.3 + 2.2 * i, m))
    write_scene(out, "conductor-exteta.xml", s)

    # 5. colour textures read as numbers: 0.6 takes the mean of the channels for roughness and
    # blend weights (Mitsuba 3 the luminance)
    s = header("colour textures as roughness and blend weights, against Mitsuba 0.6", w=384,
               h=192, fov=40)
    s += ('\t<emitter type="directional"><vector name="direction" x="-0.4" y="-0.6" z="-1"/>'
          '<spectrum name="irradiance" value="3"/></emitter>\n')
    s += '\t<emitter type="constant"><spectrum name="radiance" value="0.5"/></emitter>\n'
    # 0.6's scale texture, a colour times a nested bitmap
    s += ('\t<shape type="rectangle"><transform name="toWorld"><scale value="20"/>'
          '<translate z="-2"/></transform><bsdf type="diffuse"><texture type="scale" '
          'name="reflectance"><rgb name="scale" value="0.5, 0.8, 1.2"/><texture type="bitmap">'
          '<string name="filename" value="where.jpg"/><float name="uvscale" value="6"/>'
          '</texture></texture></bsdf></shape>\n')
    where = ('<texture type="bitmap" name="%s"><string name="filename" value="where.jpg"/>'
             '<float name="uvscale" value="2"/></texture>')
    checker = ('<texture type="checkerboard" name="%s"><rgb name="color0" value="%s"/>'
               '<rgb name="color1" value="%s"/><float name="uvscale" value="4"/></texture>')
    mats = [
        '<bsdf type="roughconductor"><string name="material" value="Al"/>%s</bsdf>'
        % (where % "alpha"),
        '<bsdf type="roughdielectric">%s</bsdf>'
        % (checker % ("alpha", "0.05, 0.3, 0.6", "0.4, 0.1, 0.02")),
        '<bsdf type="blendbsdf">%s<bsdf type="diffuse"><rgb name="reflectance" '
        'value="0.8, 0.1, 0.1"/></bsdf><bsdf type="conductor"/></bsdf>' % (where % "weight"),
        '<bsdf type="roughconductor"><string name="material" value="Au"/>'
        '<string name="distribution" value="ggx"/>%s%s</bsdf>'
        % (checker % ("alphaU", "0.02, 0.1, 0.5", "0.3, 0.05, 0.1"),
           checker % ("alphaV", "0.3, 0.05, 0.1", "0.02, 0.1, 0.5")),
    ]
    for i, m in enumerate(mats):
        s += ('\t<shape type="sphere"><point name="center" x="%g" y="0" z="0"/>'
              '<float name="radius" value="1"/>%s</shape>\n' % (-3.3 + 2.2 * i, m))
    write_scene(out, "numbers.xml", s)

    # 6. vertex normals recomputed with maxSmoothAngle, in each mesh format
    prism, ptris = faceted("prism")
    ball, btris = faceted("ball")
    write_obj(os.path.join(out, "prism.obj"), prism, None, None, ptris)
    write_ply(os.path.join(out, "prism.ply"), prism, None, None, ptris)
    write_ply(os.path.join(out, "prism-colours.ply"), prism, None, None, ptris,
              colours=[(int(127 + 120 * x), int(127 + 120 * y), int(127 + 120 * z))
                       for x, y, z in prism])
    write_obj(os.path.join(out, "ball.obj"), ball, None, None, btris)
    write_serialized(os.path.join(out, "faceted.serialized"),
                     [("prism", prism, None, None, ptris), ("ball", ball, None, None, btris)])
    s = header("vertex normals from maxSmoothAngle, against Mitsuba 0.6", w=512, h=224, fov=50,
               origin="0, 3, 12")
    s += ('\t<emitter type="directional"><vector name="direction" x="-0.5" y="-0.7" z="-1"/>'
          '<spectrum name="irradiance" value="3"/></emitter>\n')
    s += '\t<emitter type="constant"><spectrum name="radiance" value="0.2"/></emitter>\n'
    plastic = ('<bsdf type="plastic"><rgb name="diffuseReflectance" value="0.5, 0.4, 0.3"/>'
               '</bsdf>')
    rows = [
        ("obj", "prism.obj", "", 30), ("obj", "prism.obj", "", 75), ("ply", "prism.ply", "", 75),
        ("serialized", "faceted.serialized", "", 75), ("obj", "prism.obj", "", 100),
        ("obj", "ball.obj", "", 10), ("obj", "ball.obj", "", 30),
        ("serialized", "faceted.serialized", '<integer name="shapeIndex" value="1"/>', 30),
        ("ply", "prism-colours.ply", "", 0), ("serialized", "faceted.serialized", "", 180),
    ]
    # 0.6's vertexcolors texture reads the PLY's colours
    colours = ('<bsdf type="diffuse"><texture type="vertexcolors" name="reflectance"/>'
               '</bsdf>')
    for i, (kind, f, extra, angle) in enumerate(rows):
        x, y = -4.4 + 2.2 * (i % 5), 1.1 - 2.2 * (i // 5)
        s += ('\t<shape type="%s"><string name="filename" value="%s"/>%s'
              '<float name="maxSmoothAngle" value="%g"/>%s%s</shape>\n'
              % (kind, f, extra, angle,
                 at(x, y, '<scale value="0.8"/><rotate x="1" angle="-60"/>'),
                 colours if "colours" in f else plastic))
    write_scene(out, "smooth-angle.xml", s)
    print("scenes written to", out)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "mitsuba06-scenes")
