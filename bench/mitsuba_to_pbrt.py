#!/usr/bin/env python3
"""Writes a Mitsuba 0.5/0.6 scene in pbrt-v4's format, for the peer benchmark (bench/peer-pbrt-v4.sh).

Usage: mitsuba_to_pbrt.py SCENE.xml OUT_DIR [SEARCH_DIR...]

It translates the plugins that the textured production scenes of the benchmark use, each into
pbrt-v4's nearest material of its own, with Mitsuba 0.x's defaults for what a file leaves out,
and stops with an error that names the file, line and element for anything else (another
plugin or property, a default pbrt-v4 cannot state, a missing value): a scene it cannot state
faithfully is refused, not approximated in silence. The OBJ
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
import xml.parsers.expat
from array import array


class Unsupported(Exception):
    """What cannot be translated, and the element it is about (located by Converter.where)."""

    def __init__(self, el, what):
        super().__init__(what)
        self.el = el


def fail(el, what):
    raise Unsupported(el, what)


def parse(path):
    """The element tree of an XML file, and the line each element starts on."""
    builder, lines = ET.TreeBuilder(), {}
    p = xml.parsers.expat.ParserCreate()
    p.StartElementHandler = lambda tag, attrs: lines.setdefault(builder.start(tag, attrs),
                                                                p.CurrentLineNumber)
    p.EndElementHandler = builder.end
    p.CharacterDataHandler = builder.data
    with open(path, "rb") as f:
        p.ParseFile(f)
    return builder.close(), lines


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


def numbers(el, text):
    """The numbers of an attribute's text (commas or spaces between them)."""
    try:
        return [float(x) for x in text.replace(",", " ").split()]
    except ValueError:
        fail(el, f"expected numbers, found '{text}'")


def transform(el):
    """The 4x4 matrix of a <transform>: each operation applied after the ones before it."""
    m = identity()
    for op in el:
        a = op.attrib
        n = lambda k, d=None: numbers(op, a[k])[0] if k in a else d
        if op.tag == "matrix":
            v = numbers(op, a.get("value", ""))
            if len(v) != 16:
                fail(op, "expected 16 numbers")
            t = [v[4 * i:4 * i + 4] for i in range(4)]
        elif op.tag == "translate":
            t = identity()
            for i, k in enumerate("xyz"):
                t[i][3] = n(k, 0.0)
        elif op.tag == "scale":
            t = identity()
            for i, k in enumerate("xyz"):
                t[i][i] = n("value") if "value" in a else n(k, 1.0)
        elif op.tag == "rotate" and "angle" in a:
            t = rotation([n(k, 0.0) for k in "xyz"], n("angle"))
        else:
            fail(op, "not a transform operation translated (matrix, translate, scale, rotate)")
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
        self.scene, self.out = scene, out
        self.search = [os.path.dirname(os.path.abspath(scene))] + search
        self.root, self.starts = parse(scene)
        self.defaults = {d.get("name"): d.get("value") for d in self.root.iter("default")}
        self.ids = {el.get("id"): el for el in self.root.iter() if el.get("id") and el.tag != "ref"}
        self.lines, self.materials, self.textures, self.plys = [], {}, {}, {}

    def where(self, el):
        key = next((k for k in ("type", "name", "id") if el.get(k)), None)
        kind = f' {key}="{el.get(key)}"' if key else ""
        return f"{self.scene}:{self.starts.get(el, '?')}: <{el.tag}{kind}>"

    def value(self, el, attr="value"):
        v = el.get(attr)
        if v is None:
            fail(el, f"has no {attr}")
        for k, d in self.defaults.items():
            v = v.replace("$" + k, d)
        return v

    def number(self, el, default=None):
        """The single number of a property element (its default where it is absent)."""
        if el is None:
            return default
        v = numbers(el, self.value(el))
        if len(v) != 1:
            fail(el, "expected one number")
        return v[0]

    def resolve(self, el):
        """A <ref> as the element it names."""
        if el.tag != "ref":
            return el
        if el.get("id") not in self.ids:
            fail(el, f"no element has the id '{el.get('id')}'")
        return self.ids[el.get("id")]

    def check(self, el, allowed):
        """Every named property of el is one the translation reads."""
        for c in el:
            if c.get("name") is not None and c.get("name") not in allowed:
                fail(c, f"not translated for <{el.tag} type=\"{el.get('type')}\">")

    def file(self, el, name):
        for d in self.search:
            if os.path.exists(os.path.join(d, name)):
                return os.path.abspath(os.path.join(d, name))
        fail(el, f"file {name} not found in {', '.join(self.search)}")

    def need(self, el, p, name):
        """The property element `name` of el, which has no default."""
        if name not in p:
            fail(el, f"needs its {name}")
        return p[name]

    def spectrum(self, el):
        """A Mitsuba colour property as three RGB numbers."""
        if el.tag in ("rgb", "srgb"):
            v = numbers(el, self.value(el))
            if len(v) not in (1, 3):
                fail(el, "expected one or three numbers")
            return v * 3 if len(v) == 1 else v
        if el.tag in ("spectrum", "float"):
            v = numbers(el, self.value(el))
            if len(v) != 1:
                fail(el, "a sampled spectrum is not translated")
            return v * 3
        fail(el, "expected a constant colour")

    def texture(self, el, kind):
        """A pbrt texture for a <texture type="bitmap">; returns its name."""
        p = props(el)
        if el.get("type") != "bitmap":
            fail(el, "only bitmap textures are translated")
        self.check(el, ("filename", "filterType", "gamma"))
        filters = {"ewa": "ewa", "trilinear": "trilinear", "nearest": "point"}
        filt = self.value(p["filterType"]) if "filterType" in p else "ewa"  # Mitsuba's default
        if filt not in filters:
            fail(p["filterType"], f"filter {filt} is not translated")
        # Mitsuba 0.x: gamma -1 (its default) is sRGB, pbrt's default for 8-bit images
        gamma = self.number(p.get("gamma"), -1.0)
        enc = "" if gamma == -1 else ' "string encoding" "linear"' if gamma == 1 else \
            f' "string encoding" "gamma {gamma:g}"'
        name = self.value(self.need(el, p, "filename"))
        decl = (f'"{kind}" "imagemap" "string filename" "{self.file(el, name)}" '
                f'"string filter" "{filters[filt]}"{enc}')
        if decl not in self.textures:  # one texture for each image read the same way
            self.textures[decl] = f"tex{len(self.textures) + 1}"
            self.lines.append(f'Texture "{self.textures[decl]}" {decl}')
        return self.textures[decl]

    def colour(self, el, pname):
        if el.tag == "texture":
            return f'"texture {pname}" "{self.texture(el, "spectrum")}"'
        if el.tag == "ref":
            return self.colour(self.resolve(el), pname)
        return f'"rgb {pname}" [{" ".join(f"{x:g}" for x in self.spectrum(el))}]'

    def material(self, el):
        """(pbrt material parameters, alpha) of a BSDF element, wrappers resolved."""
        el = self.resolve(el)
        t, p = el.get("type"), props(el)
        inner = [c for c in el if c.tag in ("bsdf", "ref")]
        num = lambda k, d: self.number(p.get(k), d)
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
        self.check(el, allowed[t])
        if t.startswith("rough"):  # Mitsuba 0.x's default distribution is beckmann
            distribution = self.value(p["distribution"]) if "distribution" in p else "beckmann"
            if distribution != "ggx":
                fail(el, f"distribution {distribution}: pbrt-v4's microfacets are GGX only "
                         "(and Mitsuba's default is beckmann)")
        # Mitsuba 0.x's rough BSDFs default to alpha 0.1
        rough = (f' "float roughness" {num("alpha", 0.1 if t.startswith("rough") else 0):g} '
                 '"bool remaproughness" false')
        if t in ("twosided", "bumpmap", "mask") and len(inner) != 1:
            fail(el, "expected one nested BSDF")
        if t == "twosided":
            return self.material(inner[0])
        if t == "bumpmap":
            params, alpha = self.material(inner[0])
            tex = self.texture(self.need(el, p, "map"), "float")
            if num("scale", 1) != 1:
                self.lines.append(f'Texture "{tex}s" "float" "scale" "texture tex" "{tex}" '
                                  f'"float scale" {num("scale", 1):g}')
                tex += "s"
            return params + f' "texture displacement" "{tex}"', alpha
        if t == "mask":
            params, alpha = self.material(inner[0])
            return params, sum(self.spectrum(self.need(el, p, "opacity"))) / 3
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
            eta, k = self.spectrum(self.need(el, p, "eta")), self.spectrum(self.need(el, p, "k"))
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
        for c in el:
            if c.tag not in ("bsdf", "ref", "transform", "string", "boolean"):
                fail(c, "not translated inside a shape")
        name, alpha = self.named_material(bsdf[0]) if bsdf else (None, None)
        body = [f'NamedMaterial "{name}"'] if name else []
        if "toWorld" in p:
            body.append("ConcatTransform " + pbrt_matrix(transform(p["toWorld"])))
        a = f' "float alpha" {alpha:g}' if alpha is not None else ""
        if t == "obj":
            self.check(el, ("filename", "toWorld", "faceNormals"))
            obj = self.file(el, self.value(self.need(el, p, "filename")))
            face_normals = "faceNormals" in p and self.value(p["faceNormals"]) == "true"
            if (obj, face_normals) not in self.plys:  # a mesh named twice is written once
                ply = f"mesh{len(self.plys) + 1}.ply"
                write_ply(os.path.join(self.out, ply), obj, face_normals)
                self.plys[(obj, face_normals)] = ply
            body.append(f'Shape "plymesh" "string filename" "{self.plys[(obj, face_normals)]}"{a}')
        elif t == "rectangle":
            self.check(el, ("toWorld",))
            # Mitsuba's uv has v down the image, pbrt's up: v = 0 at y = -1 is pbrt's t = 1
            body.append('Shape "trianglemesh" "point3 P" [-1 -1 0  1 -1 0  1 1 0  -1 1 0] '
                        f'"point2 uv" [0 1 1 1 1 0 0 0] "integer indices" [0 1 2 0 2 3]{a}')
        else:
            fail(el, "not translated to pbrt-v4")
        return ["AttributeBegin"] + ["  " + b for b in body] + ["AttributeEnd"]

    def camera(self, el):
        p = props(el)
        if el.get("type") != "perspective":
            fail(el, "not translated to pbrt-v4")
        self.check(el, ("fov", "fovAxis", "toWorld"))
        film, sampler = el.find("film"), el.find("sampler")
        if film is None or film.get("type") != "hdrfilm":
            fail(el, "needs an hdrfilm")
        # what the film writes (its banner, pixel and file formats) is not what it measures
        self.check(film, ("width", "height", "banner", "pixelFormat", "componentFormat",
                          "fileFormat"))
        fp = props(film)
        w, h = (int(self.number(self.need(film, fp, k))) for k in ("width", "height"))
        rf = film.find("rfilter")
        if rf is None or rf.get("type") != "box":
            fail(film, "only a box-filtered film is translated (Mitsuba's default is gaussian)")
        if sampler is None or sampler.get("type") != "independent":
            fail(el, "only the independent sampler is translated")
        self.check(sampler, ("sampleCount",))
        # pbrt's fov spans the shorter image axis; Mitsuba 0.x's spans fovAxis (default x)
        fov = self.number(self.need(el, p, "fov"))
        axis = self.value(p["fovAxis"]) if "fovAxis" in p else "x"
        spans = {"x": w, "y": h, "smaller": min(w, h), "larger": max(w, h)}
        if axis not in spans:
            fail(p["fovAxis"], f"fovAxis {axis} is not translated")
        along = spans[axis]
        fov = math.degrees(2 * math.atan(math.tan(math.radians(fov / 2)) * min(w, h) / along))
        # pbrt's camera space is left-handed, Mitsuba's right-handed: -1 on x keeps left left
        to_world = transform(p["toWorld"]) if "toWorld" in p else identity()
        cam = mul([[-1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], inverse(to_world))
        spp = int(self.number(props(sampler).get("sampleCount"), 4))  # Mitsuba's default: 4
        return [f"Transform {pbrt_matrix(cam)}",
                f'Camera "perspective" "float fov" {fov:.9g}',
                f'Film "rgb" "integer xresolution" {w} "integer yresolution" {h} '
                '"string filename" "image.exr"',
                'PixelFilter "box"', f'Sampler "independent" "integer pixelsamples" {spp}']

    def integrator(self, el):
        p = props(el)
        if el.get("type") != "path":
            fail(el, "only path is translated")
        self.check(el, ("maxDepth",))  # pbrt's roulette has no rrDepth to set
        depth = int(self.number(p.get("maxDepth"), -1))
        # pbrt counts bounces, Mitsuba path segments
        return [f'Integrator "path" "integer maxdepth" {depth - 1 if depth > 0 else 1 << 30}']

    def emitter(self, el):
        p = props(el)
        if el.get("type") != "constant":
            fail(el, "only the constant emitter is translated")
        self.check(el, ("radiance",))
        rgb = self.spectrum(self.need(el, p, "radiance"))
        return ["AttributeBegin", f'  LightSource "infinite" "rgb L" [{" ".join(map(str, rgb))}]',
                "AttributeEnd"]

    def run(self):
        version = self.root.get("version", "0.6.0")
        if not version.startswith("0."):
            fail(self.root, f"version {version}: only 0.x files are translated (their names, "
                            "their defaults)")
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
                fail(el, "not translated at the top level")
        with open(os.path.join(self.out, "scene.pbrt"), "w") as f:
            f.write("\n".join(head + ["WorldBegin"] + self.lines + world) + "\n")


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__.split("\n\n")[1])
    os.makedirs(sys.argv[2], exist_ok=True)
    try:
        conv = Converter(sys.argv[1], sys.argv[2], sys.argv[3:])
        conv.run()
    except xml.parsers.expat.ExpatError as e:
        sys.exit(f"{sys.argv[1]}:{e.lineno}: not well-formed XML ({xml.parsers.expat.ErrorString(e.code)})")
    except OSError as e:
        sys.exit(f"{sys.argv[1]}: {e}")
    except Unsupported as e:
        sys.exit(f"{conv.where(e.el)}: {e}")


if __name__ == "__main__":
    main()
