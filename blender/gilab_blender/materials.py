"""Blender shader node trees as gilab BSDFs (Mitsuba 3's names). Each conversion is exact or it is
reported: what a material uses that gilab does not model is said once per material, and the
material renders without it, never as something else silently."""
import os

import bpy

GREY = {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.8, 0.8, 0.8]}}
# Blender's Bump and Mitsuba's bumpmap differentiate the height differently (Blender in object
# space, with its Strength a blend of normals; Mitsuba over uv, its scale on the height)
BUMP_NOTE = ("a Bump node is converted as Mitsuba's bumpmap of scale Strength x Distance: the two "
             "differentiate the height differently, so the relief differs")
BLACK = {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.0, 0.0, 0.0]}}


class Conversion:
    def __init__(self, report):
        self.report = report  # report(material_name, message), once per message and material

    def warn(self, material, message):
        self.report(material, message)


class Emitted:
    """What a material emits: radiance, from both faces (Cycles' emission) or the front alone
    (a Mix Shader by Geometry > Backfacing with nothing emitted behind, as Mitsuba emits)."""

    def __init__(self, radiance, two_sided=True):
        self.radiance = radiance
        self.two_sided = two_sided


def rgb(v, scale=1.0):
    return {"type": "rgb", "value": [float(v[0]) * scale, float(v[1]) * scale, float(v[2]) * scale]}


def linked_node(socket):
    if not socket.is_linked:
        return None
    link = socket.links[0]
    node = link.from_node
    while node.bl_idname == "NodeReroute":
        if not node.inputs[0].is_linked:
            return None
        node = node.inputs[0].links[0].from_node
    return node


def image_texture(node, conv, material, raw):
    img = node.image
    if img is None:
        conv.warn(material, "an Image Texture node has no image: its default value is used")
        return None
    if img.packed_file is not None or img.source not in {"FILE"}:
        conv.warn(material, "image '%s' is packed or generated: gilab reads images from files "
                            "(unpack it to a file)" % img.name)
        return None
    path = os.path.normpath(bpy.path.abspath(img.filepath, library=img.library))
    if not os.path.isfile(path):
        conv.warn(material, "image '%s' (%s) does not exist" % (img.name, path))
        return None
    environment = node.bl_idname == "ShaderNodeTexEnvironment"  # mapped by direction
    if not environment and node.projection != "FLAT":
        conv.warn(material, "image '%s' uses %s projection: gilab maps images by uv only"
                  % (img.name, node.projection))
    vector = node.inputs["Vector"]
    if vector.is_linked and not environment:
        src = linked_node(vector)
        if not (src and src.bl_idname == "ShaderNodeUVMap" or
                src and src.bl_idname == "ShaderNodeTexCoord"
                and vector.links[0].from_socket.name == "UV"):
            conv.warn(material, "image '%s' is mapped by a %s node: gilab maps images by the "
                                "mesh's uv only" % (img.name, src.bl_label if src else "?"))
    extension = getattr(node, "extension", "REPEAT")
    tex = {
        "type": "bitmap",
        "filename": path,
        "filter_type": "nearest" if node.interpolation == "Closest" else "bilinear",
        "wrap_mode": {"REPEAT": "repeat", "CLIP": "clamp", "EXTEND": "clamp",
                      "MIRROR": "mirror"}.get(extension, "repeat"),  # (MIRROR: Blender 3.5+)
    }
    if node.interpolation in {"Cubic", "Smart"}:
        conv.warn(material, "image '%s': %s interpolation is rendered bilinear"
                  % (img.name, node.interpolation.lower()))
    if extension == "CLIP":
        conv.warn(material, "image '%s' clips to black outside [0, 1]: gilab clamps to its edge"
                  % img.name)
    colorspace = img.colorspace_settings.name
    if raw or colorspace in {"Non-Color", "Raw", "Linear", "Linear Rec.709"}:
        tex["raw"] = True
    elif colorspace != "sRGB":
        conv.warn(material, "image '%s' is in colour space %s: read as sRGB" % (img.name, colorspace))
    return tex


def value_of(socket, conv, material, kind="color", raw=False):
    """A socket's texture, colour or number: an Image Texture node linked in, else its value."""
    node = linked_node(socket)
    if node is not None:
        if node.bl_idname == "ShaderNodeTexImage":
            tex = image_texture(node, conv, material, raw or kind == "float")
            if tex is not None:
                return tex
        else:
            conv.warn(material, "a %s node drives '%s': gilab takes the socket's own value"
                      % (node.bl_label, socket.name))
    v = socket.default_value
    if kind == "float":
        return float(v)
    return rgb(v)


def constant(socket):
    return None if socket.is_linked else socket.default_value


def number(socket, conv, material):
    """A socket gilab takes as a plain number: its own value, said where something drives it."""
    if socket.is_linked:
        conv.warn(material, "a node drives '%s': gilab takes the socket's own value" % socket.name)
    return float(socket.default_value)


def alpha_of(socket, conv, material):
    """Blender's roughness r as Mitsuba's microfacet alpha, r squared (as Cycles squares it)."""
    node = linked_node(socket)
    if node is not None:
        conv.warn(material, "a texture drives '%s': gilab takes the socket's own value (alpha = "
                            "roughness squared is not applied to textures)" % socket.name)
    return float(socket.default_value) ** 2


def principled(node, conv, material):
    inp = node.inputs
    for name, ignored in (("Subsurface", 0.0), ("Anisotropic Rotation", 0.0),
                          ("Transmission Roughness", 0.0)):
        v = constant(inp[name])
        if v is None or abs(v - ignored) > 1e-6:
            conv.warn(material, "Principled BSDF '%s' is not modelled: rendered as %g"
                      % (name, ignored))
    if inp["Alpha"].is_linked or inp["Alpha"].default_value < 1.0:
        conv.warn(material, "Principled BSDF 'Alpha' (cut-outs) is not converted: rendered opaque")
    if inp["Clearcoat Normal"].is_linked or inp["Tangent"].is_linked:
        conv.warn(material, "Principled BSDF clear-coat normals and tangents are not converted")
    d = {
        "type": "principled",
        "base_color": value_of(inp["Base Color"], conv, material),
        "metallic": value_of(inp["Metallic"], conv, material, "float"),
        "roughness": value_of(inp["Roughness"], conv, material, "float"),
        "anisotropic": value_of(inp["Anisotropic"], conv, material, "float"),
        "spec_tint": value_of(inp["Specular Tint"], conv, material, "float"),
        "sheen": value_of(inp["Sheen"], conv, material, "float"),
        "sheen_tint": value_of(inp["Sheen Tint"], conv, material, "float"),
        "clearcoat": value_of(inp["Clearcoat"], conv, material, "float"),
        "spec_trans": value_of(inp["Transmission"], conv, material, "float"),
    }
    cc = constant(inp["Clearcoat"])
    if cc is None or cc > 0:
        # Disney's gloss runs the other way from Blender's clear-coat roughness
        d["clearcoat_gloss"] = 1.0 - number(inp["Clearcoat Roughness"], conv, material)
        conv.warn(material, "Principled BSDF clear coat: 'Clearcoat Roughness' r is taken as "
                            "Disney's clearcoat_gloss 1 - r")
    st = constant(inp["Transmission"])
    if st is None or st > 0:
        d["eta"] = number(inp["IOR"], conv, material)  # transmission refracts by the IOR
    else:
        d["specular"] = number(inp["Specular"], conv, material)
    return with_normals(d, node, conv, material)


def with_normals(bsdf, node, conv, material):
    """A Normal Map or Bump node on the shader's Normal input wraps the BSDF."""
    if "Normal" not in node.inputs:
        return bsdf
    src = linked_node(node.inputs["Normal"])
    if src is None:
        return bsdf
    if src.bl_idname == "ShaderNodeNormalMap":
        tex_node = linked_node(src.inputs["Color"])
        if src.space != "TANGENT" or tex_node is None or tex_node.bl_idname != "ShaderNodeTexImage":
            conv.warn(material, "a Normal Map node other than a tangent-space image is not converted")
            return bsdf
        if abs(src.inputs["Strength"].default_value - 1.0) > 1e-6:
            conv.warn(material, "Normal Map strength other than 1 is not converted: rendered at 1")
        tex = image_texture(tex_node, conv, material, raw=True)
        if tex is None:
            return bsdf
        return {"type": "normalmap", "normalmap": tex, "bsdf": bsdf}
    if src.bl_idname == "ShaderNodeBump":
        tex_node = linked_node(src.inputs["Height"])
        if tex_node is None or tex_node.bl_idname != "ShaderNodeTexImage":
            conv.warn(material, "a Bump node without an image height is not converted")
            return bsdf
        tex = image_texture(tex_node, conv, material, raw=True)
        if tex is None:
            return bsdf
        scale = number(src.inputs["Strength"], conv, material) * \
            number(src.inputs["Distance"], conv, material) * (-1.0 if src.invert else 1.0)
        conv.warn(material, BUMP_NOTE)
        return {"type": "bumpmap", "scale": scale, "texture": tex, "bsdf": bsdf}
    conv.warn(material, "a %s node on 'Normal' is not converted" % src.bl_label)
    return bsdf


def shader(node, conv, material):
    """(bsdf, Emitted or None): the BSDF of a shader node, and what it emits."""
    kind = node.bl_idname
    if kind == "ShaderNodeBsdfPrincipled":
        em = node.inputs["Emission"]
        strength = number(node.inputs["Emission Strength"], conv, material)
        radiance = None
        if strength > 0 and (em.is_linked or max(em.default_value[:3]) > 0):
            radiance = Emitted([float(c) * strength for c in em.default_value[:3]])
            if em.is_linked:
                conv.warn(material, "a textured emission is rendered with the socket's colour")
        return principled(node, conv, material), radiance
    if kind == "ShaderNodeBsdfDiffuse":
        if float(node.inputs["Roughness"].default_value) > 0:
            conv.warn(material, "Diffuse BSDF roughness (Oren-Nayar) is not modelled: Lambertian")
        return with_normals({"type": "diffuse",
                             "reflectance": value_of(node.inputs["Color"], conv, material)},
                            node, conv, material), None
    if kind == "ShaderNodeBsdfGlossy":
        alpha = alpha_of(node.inputs["Roughness"], conv, material)
        d = {"type": "roughconductor", "distribution": "ggx", "alpha": max(alpha, 1e-4),
             "specular_reflectance": value_of(node.inputs["Color"], conv, material)}
        if alpha == 0.0:
            d = {"type": "conductor", "specular_reflectance": d["specular_reflectance"]}
        return with_normals(d, node, conv, material), None
    if kind == "ShaderNodeBsdfGlass":
        alpha = alpha_of(node.inputs["Roughness"], conv, material)
        ior = number(node.inputs["IOR"], conv, material)
        d = {"type": "dielectric", "int_ior": ior, "ext_ior": 1.0}
        if alpha > 0:
            d = {"type": "roughdielectric", "distribution": "ggx", "alpha": alpha,
                 "int_ior": ior, "ext_ior": 1.0}
        color = node.inputs["Color"]
        if color.is_linked or min(color.default_value[:3]) < 1.0:
            d["specular_transmittance"] = value_of(color, conv, material)
        return with_normals(d, node, conv, material), None
    if kind == "ShaderNodeBsdfTransparent":
        return {"type": "null"}, None
    if kind == "ShaderNodeEmission":
        c = node.inputs["Color"]
        if c.is_linked:
            conv.warn(material, "a textured emission is rendered with the socket's colour")
        s = number(node.inputs["Strength"], conv, material)
        return BLACK, Emitted([float(x) * s for x in c.default_value[:3]])
    if kind == "ShaderNodeMixShader" and node.inputs["Fac"].is_linked and \
            node.inputs["Fac"].links[0].from_node.bl_idname == "ShaderNodeNewGeometry" and \
            node.inputs["Fac"].links[0].from_socket.name == "Backfacing":
        # front faces take the first shader, back faces the second: a one-sided emitter
        front, back = linked_node(node.inputs[1]), linked_node(node.inputs[2])
        (bf, ef), (bb, eb) = (shader(n, conv, material) if n else (BLACK, None)
                              for n in (front, back))
        if bb != bf and bb != BLACK:
            conv.warn(material, "back faces shade as the front (Mitsuba's surfaces have one BSDF)")
        if eb is not None:
            conv.warn(material, "emission of back faces chosen by Backfacing is not converted")
        if ef is not None:
            ef.two_sided = False
        return bf, ef
    if kind == "ShaderNodeAddShader":
        a, b = linked_node(node.inputs[0]), linked_node(node.inputs[1])
        (ba, ea), (bb, eb) = (shader(n, conv, material) if n else (BLACK, None) for n in (a, b))
        if ea is not None and eb is not None:
            conv.warn(material, "an Add Shader of two emissions: the first is converted")
        emitted = ea or eb
        if ea is not None and ba == BLACK:  # Emission + BSDF: the BSDF, emitting
            return bb, emitted
        if eb is not None and bb == BLACK:
            return ba, emitted
        conv.warn(material, "an Add Shader of two BSDFs is converted as their even blend")
        return {"type": "blendbsdf", "weight": 0.5, "bsdf_0": ba, "bsdf_1": bb}, emitted
    if kind == "ShaderNodeMixShader":
        a, b = linked_node(node.inputs[1]), linked_node(node.inputs[2])
        if node.inputs["Fac"].is_linked:
            conv.warn(material, "a Mix Shader's factor is textured: its own value is used")
        fac = float(node.inputs["Fac"].default_value)
        (ba, ra), (bb, rb) = (shader(n, conv, material) if n else (GREY, None) for n in (a, b))
        if ra or rb:
            conv.warn(material, "emission inside a Mix Shader is not converted")
        return {"type": "blendbsdf", "weight": fac, "bsdf_0": ba, "bsdf_1": bb}, None
    conv.warn(material, "the %s shader is not converted: rendered as grey diffuse" % node.bl_label)
    return GREY, None


def material_bsdf(mat, conv):
    """(bsdf dict, Emitted or None) of a Blender material; a grey diffuse for none."""
    if mat is None:
        return GREY, None
    name = mat.name
    if not mat.use_nodes or mat.node_tree is None:
        c = mat.diffuse_color
        return {"type": "diffuse", "reflectance": rgb(c)}, None
    out = None
    for n in mat.node_tree.nodes:
        if n.bl_idname == "ShaderNodeOutputMaterial" and n.target in {"ALL", "CYCLES"}:
            if out is None or n.is_active_output:
                out = n
    if out is None or not out.inputs["Surface"].is_linked:
        conv.warn(name, "the material has no surface output: rendered as grey diffuse")
        return GREY, None
    if out.inputs["Volume"].is_linked:
        conv.warn(name, "the material's volume is not converted")
    if out.inputs["Displacement"].is_linked:
        conv.warn(name, "the material's displacement is not converted")
    bsdf, radiance = shader(linked_node(out.inputs["Surface"]), conv, name)
    if not transmits(bsdf):
        bsdf = {"type": "twosided", "bsdf": bsdf}  # Blender shades both sides of a face
    return bsdf, radiance


def transmits(bsdf):
    """Whether light passes through: such a BSDF has two sides of its own."""
    t = bsdf.get("type")
    if t in {"dielectric", "roughdielectric", "thindielectric", "null"}:
        return True
    if t == "principled":
        st = bsdf.get("spec_trans", 0.0)
        return not isinstance(st, float) or st > 0
    if t == "blendbsdf":
        return transmits(bsdf["bsdf_0"]) or transmits(bsdf["bsdf_1"])
    if t in {"normalmap", "bumpmap"}:
        return transmits(bsdf["bsdf"])
    return False
