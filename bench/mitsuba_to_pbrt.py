#!/usr/bin/env python3
"""Writes a Mitsuba 0.5/0.6 scene in pbrt-v4's format, for the peer benchmark (bench/peer-pbrt-v4.sh).

Usage: mitsuba_to_pbrt.py SCENE.xml OUT_DIR [SEARCH_DIR...]

It translates the plugins that the textured production scenes of the benchmark use, each into
pbrt-v4's nearest material of its own, and stops with an error that names the element for any
other: a scene it cannot state faithfully is refused, not approximated in silence. The OBJ
meshes become binary PLY files in OUT_DIR (pbrt-v4 reads no OBJ); textures are referred to
where they are. Each renderer's error is measured against its own converged image, so what is
compared is time at equal error on the same geometry, light and camera, with each renderer's
own models of the materials:
  diffuse                    -> diffuse
  conductor, roughconductor  -> conductor (GGX is pbrt's Trowbridge-Reitz; alpha unremapped).
                                A specularReflectance below 1 scales the normal-incidence
                                Fresnel reflectance, which pbrt's "reflectance" form takes.
  plastic, roughplastic      -> coateddiffuse (pbrt simulates the layer; Mitsuba fits it)
  dielectric                 -> dielectric; with specularTransmittance 0, a conductor whose
                                eta is the IOR and k 0 (the same Fresnel reflection, no
                                transmission)
  thindielectric             -> thindielectric
  twosided                   -> its BSDF (pbrt's shade both sides)
  bumpmap                    -> the displacement texture of its BSDF
  mask                       -> the shape's alpha
  bitmap                     -> imagemap with the same filter and encoding
  constant emitter           -> a uniform infinite light
"""
import math
import os
import struct
import sys
import xml.etree.ElementTree as ET
from array import array


class Unsupported(Exception):
    pass


def fail(el, what):
    raise Unsupported(f"<{el.tag} type=\"{el.get('type')}\">: {what}")


def floats(s):
    return [float(x) for x in s.replace(",", " ").split()]


def props(el):
    """The element's own named properties: name -> child element."""
    return {c.get("name"): c for c in el if c.get("name") is not None}


def identity():
    return [[float(i == j) for j in range(4)] for i in range(4)]


def mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def inverse(m):
    """Gauss-Jordan with partial pivoting (transforms are small and well conditioned)."""
    a = [row[:] + e for row, e in zip(m, identity())]
    for c in range(4):
        p = max(range(c, 4), key=lambda r: abs(a[r][c]))
        a[c], a[p] = a[p], a[c]
        a[c] = [v / a[c][c] for v in a[c]]
        for r in range(4):
            if r != c:
                a[r] = [v - a[r][c] * w for v, w in zip(a[r], a[c])]
    return [row[4:] for row in a]


def rotation(axis, deg):
    n = math.sqrt(sum(v * v for v in axis))
    x, y, z = (v / n for v in axis)
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    C = 1 - c
    return [[c + x * x * C, x * y * C - z * s, x * z * C + y * s, 0],
            [y * x * C + z * s, c + y * y * C, y * z * C - x * s, 0],
            [z * x * C - y * s, z * y * C + x * s, c + z * z * C, 0], [0, 0, 0, 1]]


def transform(el):
    """The 4x4 matrix of a <transform>: each operation applied after the ones before it."""
    m = identity()
    for op in el:
        a = op.attrib
        if op.tag == "matrix":
            v = floats(a["value"])
            t = [v[4 * i:4 * i + 4] for i in range(4)]
        elif op.tag == "translate":
            t = identity()
            for i, k in enumerate("xyz"):
                t[i][3] = float(a.get(k, 0))
        elif op.tag == "scale":
            t = identity()
            for i, k in enumerate("xyz"):
                t[i][i] = float(a["value"]) if "value" in a else float(a.get(k, 1))
        elif op.tag == "rotate":
            t = rotation([float(a.get(k, 0)) for k in "xyz"], float(a["angle"]))
        else:
            raise Unsupported(f"<transform>: operation <{op.tag}>")
        m = mul(t, m)
    return m


def pbrt_matrix(m):
    """pbrt's Transform/ConcatTransform take the matrix column by column."""
    return "[" + " ".join(f"{m[i][j]:.9g}" for j in range(4) for i in range(4)) + "]"


def write_ply(path, obj, face_normals):
    """An OBJ mesh as a binary PLY, one vertex for each distinct position/uv/normal triple."""
    pos, uv, nrm, index, verts, tris = [], [], [], {}, [], []

    def ref(i, items):  # an OBJ index (1-based, or negative: back from the last one read)
        return -1 if not i else int(i) - 1 if int(i) > 0 else len(items) + int(i)

    with open(obj) as f:
        for line in f:
            if line.startswith("v "):
                pos.append(line.split()[1:4])
            elif line.startswith("vt "):
                uv.append(line.split()[1:3])
            elif line.startswith("vn "):
                nrm.append(line.split()[1:4])
            elif line.startswith("f "):
                corners = []
                for c in line.split()[1:]:
                    p = c.split("/") + ["", ""]
                    corner = (ref(p[0], pos), ref(p[1], uv), -1 if face_normals else ref(p[2], nrm))
                    if corner not in index:
                        index[corner] = len(verts)
                        verts.append(corner)
                    corners.append(index[corner])
                for i in range(1, len(corners) - 1):  # a polygon as a fan
                    tris.append((corners[0], corners[i], corners[i + 1]))
    has_uv = all(t >= 0 for _, t, _ in verts)
    has_n = all(n >= 0 for _, _, n in verts)
    data = array("f")
    for p, t, n in verts:
        data.extend(float(x) for x in pos[p])
        if has_n:
            data.extend(float(x) for x in nrm[n])
        if has_uv:
            data.extend(float(x) for x in uv[t])
    head = ["ply", "format binary_little_endian 1.0", f"element vertex {len(verts)}",
            "property float x", "property float y", "property float z"]
    head += ["property float nx", "property float ny", "property float nz"] if has_n else []
    head += ["property float u", "property float v"] if has_uv else []
    head += [f"element face {len(tris)}", "property list uchar int vertex_indices", "end_header"]
    with open(path, "wb") as f:
        f.write(("\n".join(head) + "\n").encode())
        if sys.byteorder != "little":
            data.byteswap()
        f.write(data.tobytes())
        f.write(b"".join(struct.pack("<B3i", 3, *t) for t in tris))


class Converter:
    def __init__(self, scene, out, search):
        self.out, self.search = out, [os.path.dirname(os.path.abspath(scene))] + search
        self.root = ET.parse(scene).getroot()
        self.defaults = {d.get("name"): d.get("value") for d in self.root.iter("default")}
        self.ids = {el.get("id"): el for el in self.root.iter() if el.get("id") and el.tag != "ref"}
        self.lines, self.materials, self.textures, self.nmesh = [], {}, {}, 0

    def value(self, el, attr="value"):
        v = el.get(attr)
        for k, d in self.defaults.items():
            v = v.replace("$" + k, d)
        return v

    def file(self, name):
        for d in self.search:
            if os.path.exists(os.path.join(d, name)):
                return os.path.abspath(os.path.join(d, name))
        raise Unsupported(f"file {name} not found on the search path")

    def spectrum(self, el):
        """A Mitsuba colour property as three RGB numbers."""
        if el.tag in ("rgb", "srgb"):
            v = floats(self.value(el))
            return v * 3 if len(v) == 1 else v
        if el.tag in ("spectrum", "float"):
            v = floats(self.value(el))
            if len(v) != 1:
                raise Unsupported(f"<{el.tag} name=\"{el.get('name')}\">: a sampled spectrum")
            return v * 3
        raise Unsupported(f"<{el.tag} name=\"{el.get('name')}\">: not a colour")

    def texture(self, el, kind):
        """A pbrt texture for a <texture type="bitmap">; returns its name."""
        p = props(el)
        if el.get("type") != "bitmap":
            fail(el, "only bitmap textures are translated")
        for k in p:
            if k not in ("filename", "filterType", "gamma"):
                fail(el, f"property {k}")
        filt = {"ewa": "ewa", "trilinear": "trilinear", "nearest": "point"}[
            self.value(p["filterType"]) if "filterType" in p else "ewa"]
        gamma = float(self.value(p["gamma"])) if "gamma" in p else 0
        enc = "" if gamma == 0 else ' "string encoding" "linear"' if gamma == 1 else \
            f' "string encoding" "gamma {gamma:g}"'
        decl = (f'"{kind}" "imagemap" "string filename" "{self.file(self.value(p["filename"]))}" '
                f'"string filter" "{filt}"{enc}')
        if decl not in self.textures:  # one texture for each image read the same way
            self.textures[decl] = f"tex{len(self.textures) + 1}"
            self.lines.append(f'Texture "{self.textures[decl]}" {decl}')
        return self.textures[decl]

    def colour(self, el, pname):
        if el.tag == "texture":
            return f'"texture {pname}" "{self.texture(el, "spectrum")}"'
        if el.tag == "ref":
            return self.colour(self.ids[el.get("id")], pname)
        return f'"rgb {pname}" [{" ".join(f"{x:g}" for x in self.spectrum(el))}]'

    def material(self, el):
        """(pbrt material parameters, alpha) of a BSDF element, wrappers resolved."""
        if el.tag == "ref":
            el = self.ids[el.get("id")]
        t, p = el.get("type"), props(el)
        inner = [c for c in el if c.tag in ("bsdf", "ref")]
        num = lambda k, d: float(self.value(p[k])) if k in p else d
        allowed = {"diffuse": {"reflectance"},
                   "conductor": {"material", "eta", "k", "extEta", "specularReflectance"},
                   "plastic": {"diffuseReflectance", "intIOR", "extIOR", "nonlinear"},
                   "dielectric": {"intIOR", "extIOR", "specularTransmittance"},
                   "thindielectric": {"intIOR", "extIOR"},
                   "twosided": set(), "bumpmap": {"map", "scale"}, "mask": {"opacity"}}
        allowed["roughconductor"] = allowed["conductor"] | {"alpha", "distribution"}
        allowed["roughplastic"] = allowed["plastic"] | {"alpha", "distribution"}
        if t not in allowed:
            fail(el, "not translated to pbrt-v4")
        for k in p:
            if k not in allowed[t]:
                fail(el, f"property {k}")
        if "distribution" in p and self.value(p["distribution"]) != "ggx":
            fail(el, "pbrt-v4's microfacets are GGX only")
        rough = f' "float roughness" {num("alpha", 0):g} "bool remaproughness" false'
        if t == "twosided":
            return self.material(inner[0])
        if t == "bumpmap":
            params, alpha = self.material(inner[0])
            tex = self.texture(p["map"], "float")
            if num("scale", 1) != 1:
                self.lines.append(f'Texture "{tex}s" "float" "scale" "texture tex" "{tex}" '
                                  f'"float scale" {num("scale", 1):g}')
                tex += "s"
            return params + f' "texture displacement" "{tex}"', alpha
        if t == "mask":
            params, alpha = self.material(inner[0])
            return params, sum(self.spectrum(p["opacity"])) / 3
        if t == "diffuse":
            return '"diffuse" ' + (self.colour(p["reflectance"], "reflectance") if "reflectance" in p
                                   else '"rgb reflectance" [0.5 0.5 0.5]'), None
        if t in ("conductor", "roughconductor"):
            if num("extEta", 1) != 1:
                fail(el, "extEta other than 1")
            spec = self.spectrum(p["specularReflectance"]) if "specularReflectance" in p else [1] * 3
            mat = self.value(p["material"]) if "material" in p else "Cu" if "eta" not in p else None
            if mat == "none":
                return '"conductor" "rgb reflectance" [1 1 1]' + rough, None
            if mat is not None:
                if mat not in ("Ag", "Al", "Au", "Cu", "CuZn", "MgO", "TiO2"):
                    fail(el, f"metal {mat} is not among pbrt-v4's named spectra")
                if spec != [1] * 3:
                    fail(el, "a named metal with a specularReflectance")
                return (f'"conductor" "spectrum eta" "metal-{mat}-eta" "spectrum k" "metal-{mat}-k"'
                        + rough), None
            eta, k = self.spectrum(p["eta"]), self.spectrum(p["k"])
            if spec == [1] * 3:
                return (f'"conductor" "rgb eta" [{" ".join(map(str, eta))}] '
                        f'"rgb k" [{" ".join(map(str, k))}]' + rough), None
            r0 = [s * ((n - 1) ** 2 + kk ** 2) / ((n + 1) ** 2 + kk ** 2) for s, n, kk in zip(spec, eta, k)]
            return f'"conductor" "rgb reflectance" [{" ".join(f"{x:.6g}" for x in r0)}]' + rough, None
        ior = num("intIOR", 1.49 if "plastic" in t else 1.5046) / num("extIOR", 1.000277)
        if t in ("plastic", "roughplastic"):
            refl = self.colour(p["diffuseReflectance"], "reflectance") if "diffuseReflectance" in p \
                else '"rgb reflectance" [0.5 0.5 0.5]'
            return f'"coateddiffuse" {refl} "float eta" {ior:.6g}' + rough, None
        if t == "dielectric":
            if "specularTransmittance" in p:
                if self.spectrum(p["specularTransmittance"]) != [0] * 3:
                    fail(el, "a specularTransmittance other than 0 or 1")
                return f'"conductor" "rgb eta" [{ior:.6g} {ior:.6g} {ior:.6g}] "rgb k" [0 0 0]', None
            return f'"dielectric" "float eta" {ior:.6g}', None
        return f'"thindielectric" "float eta" {ior:.6g}', None

    def named_material(self, el):
        key = el.get("id") if el.tag == "ref" else id(el)
        if key not in self.materials:
            params, alpha = self.material(el)
            name = f"m{len(self.materials)}"
            self.lines.append(f'MakeNamedMaterial "{name}" "string type" {params}')
            self.materials[key] = (name, alpha)
        return self.materials[key]

    def shape(self, el):
        p, t = props(el), el.get("type")
        bsdf = [c for c in el if c.tag in ("bsdf", "ref")]
        if any(c.tag == "emitter" for c in el):
            fail(el, "area emitters are not translated")
        name, alpha = self.named_material(bsdf[0]) if bsdf else (None, None)
        body = [f'NamedMaterial "{name}"'] if name else []
        if "toWorld" in p:
            body.append("ConcatTransform " + pbrt_matrix(transform(p["toWorld"])))
        a = f' "float alpha" {alpha:g}' if alpha is not None else ""
        if t == "obj":
            for k in p:
                if k not in ("filename", "toWorld", "faceNormals"):
                    fail(el, f"property {k}")
            self.nmesh += 1
            ply = os.path.join(self.out, f"mesh{self.nmesh}.ply")
            face_normals = "faceNormals" in p and self.value(p["faceNormals"]) == "true"
            write_ply(ply, self.file(self.value(p["filename"])), face_normals)
            body.append(f'Shape "plymesh" "string filename" "{os.path.basename(ply)}"{a}')
        elif t == "rectangle":
            body.append('Shape "trianglemesh" "point3 P" [-1 -1 0  1 -1 0  1 1 0  -1 1 0] '
                        f'"point2 uv" [0 0 1 0 1 1 0 1] "integer indices" [0 1 2 0 2 3]{a}')
        else:
            fail(el, "not translated to pbrt-v4")
        return ["AttributeBegin"] + ["  " + b for b in body] + ["AttributeEnd"]

    def camera(self, el):
        p = props(el)
        if el.get("type") != "perspective":
            fail(el, "not translated to pbrt-v4")
        film = el.find("film")
        fp = props(film)
        w, h = int(self.value(fp["width"])), int(self.value(fp["height"]))
        rf = film.find("rfilter")
        if rf is None or rf.get("type") != "box":
            fail(film, "only a box-filtered film is translated")
        if (el.find("sampler").get("type")) != "independent":
            fail(el.find("sampler"), "only the independent sampler is translated")
        # pbrt's fov spans the shorter image axis; Mitsuba 0.x's spans fovAxis (default x)
        fov = float(self.value(p["fov"]))
        axis = self.value(p["fovAxis"]) if "fovAxis" in p else "x"
        along = {"x": w, "y": h, "smaller": min(w, h), "larger": max(w, h)}[axis]
        fov = math.degrees(2 * math.atan(math.tan(math.radians(fov / 2)) * min(w, h) / along))
        # pbrt's camera space is left-handed, Mitsuba's right-handed: -1 on x keeps left left
        cam = mul([[-1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], inverse(transform(p["toWorld"])))
        spp = int(self.value(props(el.find("sampler"))["sampleCount"]))
        return [f"Transform {pbrt_matrix(cam)}",
                f'Camera "perspective" "float fov" {fov:.9g}',
                f'Film "rgb" "integer xresolution" {w} "integer yresolution" {h} '
                '"string filename" "image.exr"',
                'PixelFilter "box"', f'Sampler "independent" "integer pixelsamples" {spp}']

    def integrator(self, el):
        p = props(el)
        if el.get("type") != "path":
            fail(el, "only path is translated")
        depth = int(self.value(p["maxDepth"])) if "maxDepth" in p else -1
        # pbrt counts bounces, Mitsuba path segments
        return [f'Integrator "path" "integer maxdepth" {depth - 1 if depth > 0 else 1 << 30}']

    def emitter(self, el):
        p = props(el)
        if el.get("type") != "constant":
            fail(el, "only the constant emitter is translated")
        rgb = self.spectrum(p["radiance"])
        return ["AttributeBegin", f'  LightSource "infinite" "rgb L" [{" ".join(map(str, rgb))}]',
                "AttributeEnd"]

    def run(self):
        head, world = [], []
        for el in self.root:
            if el.tag == "integrator":
                head += self.integrator(el)
            elif el.tag == "sensor":
                head += self.camera(el)
            elif el.tag == "shape":
                world += self.shape(el)
            elif el.tag == "emitter":
                world += self.emitter(el)
            elif el.tag in ("bsdf", "texture", "default"):
                pass  # defined where a shape refers to it
            else:
                raise Unsupported(f"<{el.tag}> at the top level")
        with open(os.path.join(self.out, "scene.pbrt"), "w") as f:
            f.write("\n".join(head + ["WorldBegin"] + self.lines + world) + "\n")


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__.split("\n\n")[1])
    os.makedirs(sys.argv[2], exist_ok=True)
    try:
        Converter(sys.argv[1], sys.argv[2], sys.argv[3:]).run()
    except Unsupported as e:
        sys.exit(f"{sys.argv[1]}: {e}")


if __name__ == "__main__":
    main()
