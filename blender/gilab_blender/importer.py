"""File > Import > Mitsuba scene (gilab): a Mitsuba XML file (gilab.xml_to_dict: includes,
0.x upgrades and defaults done by gilab's loader) as Blender objects, lights, a camera, a world
and shader nodes, for editing. It inverts the export's mapping, so that export, import and
export again write the same scene; what Blender cannot hold is reported, once each."""
import math
import os

import bpy
import numpy as np
from mathutils import Matrix, Vector

from . import properties, translate

IORS = {"vacuum": 1.0, "air": 1.000277, "water": 1.333, "ethanol": 1.361, "acrylic": 1.49,
        "polypropylene": 1.49, "bk7": 1.5046, "glass": 1.5046, "sodium chloride": 1.544,
        "amber": 1.55, "pet": 1.575, "diamond": 2.419, "water ice": 1.31, "fused quartz": 1.458,
        "pyrex": 1.47, "silicone oil": 1.52, "benzene": 1.501, "carbon tetrachloride": 1.461}


def strip(key, prefix):
    return key[len(prefix):] if key.startswith(prefix) else key


def color_of(v, default=(0.5, 0.5, 0.5)):
    if isinstance(v, dict) and v.get("type") == "rgb":
        c = v["value"]
        return tuple(float(x) for x in (c if len(c) == 3 else c * 3))
    if isinstance(v, (int, float)):
        return (float(v),) * 3
    return default


def ior(v, default):
    if isinstance(v, str):
        return IORS.get(v.lower(), default)
    return float(v) if isinstance(v, (int, float)) else default


class Importer:
    def __init__(self, scene_dict, context, report):
        self.d = scene_dict
        self.context = context
        self.report = report
        self.said = set()
        self.materials = {}
        self.meshes = {}  # group id -> mesh data

    def say(self, message):
        if message not in self.said:
            self.said.add(message)
            self.report(message)

    def resolve(self, value):
        return self.d[value["id"]] if isinstance(value, dict) and value.get("type") == "ref" \
            else value

    # --- textures and BSDFs as shader nodes ------------------------------------------------
    def texture_node(self, nt, tex, raw, where):
        if tex.get("type") != "bitmap":
            self.say("%s: a %s texture is not imported (its mean is not known here): grey"
                     % (where, tex.get("type")))
            return None
        node = nt.nodes.new("ShaderNodeTexImage")
        node.image = bpy.data.images.load(tex["filename"], check_existing=True)
        node.interpolation = "Closest" if tex.get("filter_type") == "nearest" else "Linear"
        wrap = tex.get("wrap_mode", "repeat")
        node.extension = {"clamp": "EXTEND"}.get(wrap, "REPEAT")
        if wrap not in {"repeat", "clamp"}:
            self.say("%s: Blender 3.4's images do not wrap by %s: repeated" % (where, wrap))
        if raw or tex.get("raw"):
            node.image.colorspace_settings.name = "Non-Color"
        if "to_uv" in tex:
            self.say("%s: a texture's to_uv is not imported" % where)
        return node

    def feed(self, nt, socket, value, where, kind="color"):
        """A socket gets a colour, a number or an image texture."""
        value = self.resolve(value)
        if isinstance(value, dict) and value.get("type") not in {"rgb", None}:
            node = self.texture_node(nt, value, kind == "float", where)
            if node is not None:
                nt.links.new(node.outputs["Color"], socket)
            return
        if kind == "float":
            socket.default_value = float(value) if isinstance(value, (int, float)) else \
                color_of(value)[0]
        else:
            socket.default_value = (*color_of(value), 1.0)

    def shader(self, nt, b, where):
        """The shader node of a BSDF dict (twosided unwrapped: Blender shades both sides)."""
        b = self.resolve(b)
        t = b.get("type")
        if t == "twosided":
            inner = [v for k, v in b.items() if k != "type"]
            if len(inner) > 1:
                self.say("%s: a twosided BSDF with two BSDFs: the front's is imported" % where)
            return self.shader(nt, inner[0], where)
        if t in {"normalmap", "bumpmap"}:
            node = self.shader(nt, b["bsdf"], where)
            if t == "normalmap":
                nm = nt.nodes.new("ShaderNodeNormalMap")
                tex = self.texture_node(nt, self.resolve(b["normalmap"]), True, where)
                if tex is not None:
                    nt.links.new(tex.outputs["Color"], nm.inputs["Color"])
            else:
                nm = nt.nodes.new("ShaderNodeBump")
                nm.inputs["Strength"].default_value = float(b.get("scale", 1.0))
                tex_dict = next((v for k, v in b.items() if k not in {"type", "bsdf", "scale"}), None)
                tex = self.texture_node(nt, self.resolve(tex_dict), True, where) if tex_dict else None
                if tex is not None:
                    nt.links.new(tex.outputs["Color"], nm.inputs["Height"])
            if "Normal" in node.inputs:
                nt.links.new(nm.outputs["Normal"], node.inputs["Normal"])
            return node
        if t == "principled":
            n = nt.nodes.new("ShaderNodeBsdfPrincipled")
            for key, socket, kind in (("base_color", "Base Color", "color"),
                                      ("metallic", "Metallic", "float"),
                                      ("roughness", "Roughness", "float"),
                                      ("anisotropic", "Anisotropic", "float"),
                                      ("spec_tint", "Specular Tint", "float"),
                                      ("sheen", "Sheen", "float"),
                                      ("sheen_tint", "Sheen Tint", "float"),
                                      ("clearcoat", "Clearcoat", "float"),
                                      ("spec_trans", "Transmission", "float")):
                if key in b:
                    self.feed(nt, n.inputs[socket], b[key], where, kind)
                elif socket in {"Base Color"}:
                    n.inputs[socket].default_value = (0.5, 0.5, 0.5, 1)
                elif socket in {"Roughness"}:
                    n.inputs[socket].default_value = 0.5
                elif socket == "Sheen Tint":
                    n.inputs[socket].default_value = 0.0
            n.inputs["Specular"].default_value = float(b.get("specular", 0.5))
            if "eta" in b:
                n.inputs["IOR"].default_value = float(b["eta"])
            if "clearcoat_gloss" in b:
                n.inputs["Clearcoat Roughness"].default_value = 1.0 - float(b["clearcoat_gloss"])
            return n
        if t == "diffuse":
            n = nt.nodes.new("ShaderNodeBsdfDiffuse")
            self.feed(nt, n.inputs["Color"], b.get("reflectance", 0.5), where)
            return n
        if t in {"conductor", "roughconductor"}:
            n = nt.nodes.new("ShaderNodeBsdfGlossy")
            n.distribution = "GGX"
            alpha = b.get("alpha", 0.1 if t == "roughconductor" else 0.0)
            n.inputs["Roughness"].default_value = math.sqrt(float(alpha)) if \
                isinstance(alpha, (int, float)) else 0.3
            if "specular_reflectance" in b:
                self.feed(nt, n.inputs["Color"], b["specular_reflectance"], where)
            else:
                n.inputs["Color"].default_value = (0.9, 0.9, 0.9, 1)
            if "material" in b or "eta" in b:
                self.say("%s: a conductor's index (%s) is imported as a Glossy BSDF's colour"
                         % (where, b.get("material", "eta, k")))
            return n
        if t in {"dielectric", "roughdielectric", "thindielectric"}:
            n = nt.nodes.new("ShaderNodeBsdfGlass")
            n.distribution = "GGX"
            n.inputs["IOR"].default_value = ior(b.get("int_ior", "bk7"), 1.5046) / \
                ior(b.get("ext_ior", "air"), 1.000277)
            alpha = b.get("alpha", 0.1 if t == "roughdielectric" else 0.0)
            n.inputs["Roughness"].default_value = math.sqrt(float(alpha)) if \
                isinstance(alpha, (int, float)) else 0.3
            if "specular_transmittance" in b:
                self.feed(nt, n.inputs["Color"], b["specular_transmittance"], where)
            if t == "thindielectric":
                self.say("%s: a thin dielectric is imported as Glass" % where)
            return n
        if t in {"plastic", "roughplastic"}:
            n = nt.nodes.new("ShaderNodeBsdfPrincipled")
            self.feed(nt, n.inputs["Base Color"], b.get("diffuse_reflectance", 0.5), where)
            alpha = b.get("alpha", 0.1 if t == "roughplastic" else 0.0)
            n.inputs["Roughness"].default_value = math.sqrt(float(alpha)) if \
                isinstance(alpha, (int, float)) else 0.3
            eta = ior(b.get("int_ior", "polypropylene"), 1.49)
            n.inputs["Specular"].default_value = ((eta - 1) / (eta + 1)) ** 2 / 0.08
            self.say("%s: a %s is imported as a Principled BSDF (its coat's layering differs)"
                     % (where, t))
            return n
        if t == "null":
            return nt.nodes.new("ShaderNodeBsdfTransparent")
        if t == "blendbsdf":
            n = nt.nodes.new("ShaderNodeMixShader")
            self.feed(nt, n.inputs["Fac"], b.get("weight", 0.5), where, "float")
            parts = [v for k, v in b.items() if k not in {"type", "weight"}]
            for i, part in enumerate(parts[:2]):
                nt.links.new(self.shader(nt, part, where).outputs[0], n.inputs[1 + i])
            return n
        if t == "mask":
            n = nt.nodes.new("ShaderNodeMixShader")
            self.feed(nt, n.inputs["Fac"], b.get("opacity", 0.5), where, "float")
            nt.links.new(nt.nodes.new("ShaderNodeBsdfTransparent").outputs[0], n.inputs[1])
            inner = next(v for k, v in b.items() if k not in {"type", "opacity"})
            nt.links.new(self.shader(nt, inner, where).outputs[0], n.inputs[2])
            return n
        self.say("%s: the %s BSDF is not imported: grey Diffuse" % (where, t))
        return nt.nodes.new("ShaderNodeBsdfDiffuse")

    def material(self, b, name, emission=None, one_sided=False):
        """A material of BSDF b; emitting `emission` from both faces, or from the front alone
        (a Mix Shader by Backfacing: Emission and the BSDF in front, the BSDF behind)."""
        key = (b.get("id") if isinstance(b, dict) and b.get("type") == "ref" else None) or name
        if (key, emission, one_sided) in self.materials:
            return self.materials[(key, emission, one_sided)]
        label = strip(key, "mat:") + (".emitting" if emission and key != name else "")
        m = bpy.data.materials.new(label)
        m.use_nodes = True
        nt = m.node_tree
        nt.nodes.clear()
        out = nt.nodes.new("ShaderNodeOutputMaterial")
        black = self.resolve(b).get("type") == "diffuse" and \
            color_of(self.resolve(b).get("reflectance", 0.5)) == (0.0, 0.0, 0.0)
        surface = self.shader(nt, b, "material '%s'" % m.name) if not (emission and black) else None
        if emission is not None:
            em = nt.nodes.new("ShaderNodeEmission")
            em.inputs["Color"].default_value = (*emission, 1.0)
            em.inputs["Strength"].default_value = 1.0
            front = em
            if surface is not None:
                front = nt.nodes.new("ShaderNodeAddShader")
                nt.links.new(em.outputs[0], front.inputs[0])
                nt.links.new(surface.outputs[0], front.inputs[1])
            if one_sided:
                mix = nt.nodes.new("ShaderNodeMixShader")
                geo = nt.nodes.new("ShaderNodeNewGeometry")
                nt.links.new(geo.outputs["Backfacing"], mix.inputs["Fac"])
                nt.links.new(front.outputs[0], mix.inputs[1])
                back = surface if surface is not None else self.shader(nt, b, m.name)
                nt.links.new(back.outputs[0], mix.inputs[2])
                front = mix
            n = front
        else:
            n = surface
        nt.links.new(n.outputs[0], out.inputs["Surface"])
        self.materials[(key, emission, one_sided)] = m
        return m

    # --- shapes ----------------------------------------------------------------------------
    def mesh_data(self, name, parts):
        """One mesh of [(mesh dict, material)] parts, a material slot each."""
        me = bpy.data.meshes.new(name)
        verts, faces, uvs, normals, mats, has_uv, has_n = [], [], [], [], [], False, False
        base = 0
        for slot, (d, _) in enumerate(parts):
            p = np.asarray(d["vertex_positions"], float)
            f = np.asarray(d["faces"], int)
            verts.append(p)
            faces.append(f + base)
            mats.append(np.full(len(f), slot))
            uv = d.get("vertex_texcoords")
            uvs.append(np.asarray(uv, float) if uv is not None else np.zeros((len(p), 2)))
            has_uv |= uv is not None
            n = d.get("vertex_normals")
            normals.append(np.asarray(n, float) if n is not None else np.zeros((len(p), 3)))
            has_n |= n is not None and not d.get("face_normals", False)
            base += len(p)
        verts, faces = np.concatenate(verts), np.concatenate(faces)
        me.vertices.add(len(verts))
        me.vertices.foreach_set("co", verts.astype(np.float32).ravel())
        me.loops.add(faces.size)
        me.loops.foreach_set("vertex_index", faces.astype(np.int32).ravel())
        me.polygons.add(len(faces))
        me.polygons.foreach_set("loop_start", (np.arange(len(faces)) * 3).astype(np.int32))
        me.polygons.foreach_set("loop_total", np.full(len(faces), 3, np.int32))
        me.polygons.foreach_set("material_index", np.concatenate(mats).astype(np.int32))
        flat = all(d.get("face_normals", False) for d, _ in parts)
        me.polygons.foreach_set("use_smooth", np.full(len(faces), not flat, bool))
        if has_uv:
            uv = np.concatenate(uvs)[faces.ravel()].copy()
            uv[:, 1] = 1.0 - uv[:, 1]  # Blender's v runs up the image
            me.uv_layers.new(name="UVMap").data.foreach_set("uv", uv.astype(np.float32).ravel())
        me.update()
        me.validate(clean_customdata=False)
        if has_n:  # the given normals, per corner (Blender keeps them to about 1e-4)
            me.use_auto_smooth = True
            corner = np.concatenate(normals)[faces.ravel()]
            me.normals_split_custom_set([tuple(n) for n in corner])
        for d, mat in parts:
            me.materials.append(mat)
        return me

    def builtin(self, d, name):
        """Mitsuba's built-in shapes as meshes of their own geometry."""
        t = d["type"]
        bpy.ops.object.select_all(action="DESELECT")
        if t == "rectangle":
            bpy.ops.mesh.primitive_plane_add(size=2)
        elif t == "cube":
            bpy.ops.mesh.primitive_cube_add(size=2)
        elif t == "disk":
            bpy.ops.mesh.primitive_circle_add(radius=1, fill_type="NGON", vertices=64)
        elif t == "sphere":
            bpy.ops.mesh.primitive_uv_sphere_add(radius=float(d.get("radius", 1.0)),
                                                 location=d.get("center", (0, 0, 0)),
                                                 segments=64, ring_count=32)
            bpy.ops.object.shade_smooth()
            self.say("shape '%s': an exact sphere is imported as a 64 x 32 mesh" % name)
        elif t == "cylinder":
            p0, p1 = Vector(d.get("p0", (0, 0, 0))), Vector(d.get("p1", (0, 0, 1)))
            r = float(d.get("radius", 1.0))
            bpy.ops.mesh.primitive_cylinder_add(radius=r, depth=(p1 - p0).length,
                                                location=(p0 + p1) / 2, end_fill_type="NOTHING",
                                                vertices=64)
            o = bpy.context.object
            o.rotation_mode = "QUATERNION"
            o.rotation_quaternion = (p1 - p0).to_track_quat("Z", "Y")
            bpy.ops.object.transform_apply(location=True, rotation=True, scale=True)
            bpy.ops.object.shade_smooth()
            self.say("shape '%s': a cylinder is imported as a 64-sided mesh" % name)
        else:
            self.say("shape '%s': the %s shape is not imported" % (name, t))
            return None
        o = bpy.context.object
        if t == "sphere":
            bpy.ops.object.transform_apply(location=True)
        o.name = name
        return o

    def area_light(self, name, d, emitter):
        """A rectangle or disk with a null BSDF that emits: a Blender area light (the export's
        own form of one)."""
        m = Matrix(np.asarray(d.get("to_world", np.identity(4))).tolist()) @ translate.LIGHT_FLIP
        sx, sy = 2 * m.col[0].xyz.length, 2 * m.col[1].xyz.length
        for i in range(3):
            m.col[i].xyz = m.col[i].xyz.normalized()
        disk = d["type"] == "disk"
        L = bpy.data.lights.new(name, "AREA")
        L.shape = ("DISK" if abs(sx - sy) < 1e-6 * sx else "ELLIPSE") if disk else \
            ("SQUARE" if abs(sx - sy) < 1e-6 * sx else "RECTANGLE")
        L.size, L.size_y = sx, sy
        radiance = color_of(emitter.get("radiance", 1.0))
        area = (math.pi * sx * sy / 4) if disk else sx * sy
        peak = max(radiance) or 1.0
        L.color = tuple(c / peak for c in radiance)
        L.energy = peak * 4 * area
        o = bpy.data.objects.new(name, L)
        o.matrix_world = m
        self.context.collection.objects.link(o)

    def shape(self, key, d):
        name = strip(key, "mesh:")
        emitter = d.get("emitter")
        if emitter is not None and d["type"] in {"rectangle", "disk"} and \
                self.resolve(d.get("bsdf", {})).get("type") == "null":
            return self.area_light(strip(key, "light:"), d, emitter)
        if key.endswith(":back") and d.get("flip_normals") and key[:-5] in self.d:
            return  # the export's back face of a two-sided emitter: Blender's emission is so
        radiance = color_of(emitter["radiance"]) if emitter else None
        one_sided = emitter is not None and (key + ":back") not in self.d  # as Mitsuba emits
        mat = self.material(d.get("bsdf", {"type": "diffuse"}), key + ".bsdf",
                            emission=radiance, one_sided=one_sided)
        if d["type"] == "mesh":
            o = bpy.data.objects.new(name, self.mesh_data(name, [(d, mat)]))
            self.context.collection.objects.link(o)
        else:
            o = self.builtin(d, name)
            if o is None:
                return
            o.data.materials.append(mat)
        if "to_world" in d:
            o.matrix_world = Matrix(np.asarray(d["to_world"]).tolist()) @ o.matrix_world
        if d.get("flip_normals"):
            self.say("shape '%s': flip_normals is not imported" % name)

    def group(self, key, d, instances):
        parts = [(v, self.material(v.get("bsdf", {"type": "diffuse"}), key + "." + k))
                 for k, v in d.items() if isinstance(v, dict) and v.get("type") == "mesh"]
        if len(parts) != len([v for v in d.values() if isinstance(v, dict)]):
            self.say("shapegroup '%s': only its meshes are imported" % key)
        me = self.mesh_data(strip(key, "group:"), parts)
        for ikey, inst in instances:
            o = bpy.data.objects.new(strip(ikey, "inst:"), me)
            o.matrix_world = Matrix(np.asarray(inst.get("to_world", np.identity(4))).tolist())
            self.context.collection.objects.link(o)

    # --- lights, world, camera, integrator --------------------------------------------------
    def light(self, key, e):
        name = strip(key, "light:")
        t = e["type"]
        if t in {"constant", "envmap"}:
            return self.world(e)
        if t not in {"point", "spot", "directional"}:
            self.say("emitter '%s': the %s emitter is not imported" % (name, t))
            return
        value = color_of(e.get("intensity" if t != "directional" else "irradiance", 1.0), (1, 1, 1))
        peak = max(value) or 1.0
        L = bpy.data.lights.new(name, {"point": "POINT", "spot": "SPOT", "directional": "SUN"}[t])
        L.color = tuple(c / peak for c in value)
        o = bpy.data.objects.new(name, L)
        if t == "directional":
            L.energy, L.angle = peak, 0.0
            d = Vector(e.get("direction", (0, 0, 1)))
            o.matrix_world = d.to_track_quat("-Z", "Y").to_matrix().to_4x4()
        else:
            L.energy, L.shadow_soft_size = peak * 4 * math.pi, 0.0
            if t == "point":
                o.location = e.get("position", (0, 0, 0))
            else:
                cutoff = float(e.get("cutoff_angle", 20.0))
                L.spot_size = math.radians(2 * cutoff)
                L.spot_blend = 1.0 - float(e.get("beam_width", cutoff * 0.75)) / cutoff
                o.matrix_world = Matrix(np.asarray(e.get("to_world", np.identity(4))).tolist()) \
                    @ translate.LIGHT_FLIP
        self.context.collection.objects.link(o)

    def world(self, e):
        w = bpy.data.worlds.new("World")
        self.context.scene.world = w
        w.use_nodes = True
        bg = w.node_tree.nodes["Background"]
        if e["type"] == "constant":
            bg.inputs["Color"].default_value = (*color_of(e.get("radiance", 1.0)), 1.0)
            bg.inputs["Strength"].default_value = 1.0
            return
        env = w.node_tree.nodes.new("ShaderNodeTexEnvironment")
        env.image = bpy.data.images.load(e["filename"], check_existing=True)
        w.node_tree.links.new(env.outputs["Color"], bg.inputs["Color"])
        bg.inputs["Strength"].default_value = float(e.get("scale", 1.0))
        frame = np.asarray(e.get("to_world", np.identity(4)))
        if not np.allclose(frame, np.array(translate.ENVMAP_FRAME), atol=1e-6):
            self.say("world: the environment's to_world is not imported: Blender's frame is used")

    def camera(self, s):
        sc = self.context.scene
        film = s.get("film", {})
        w, h = int(film.get("width", 768)), int(film.get("height", 576))
        sc.render.resolution_x, sc.render.resolution_y = w, h
        sc.render.resolution_percentage = 100
        rf = film.get("rfilter", {}).get("type", "gaussian")
        if rf in {"gaussian", "box", "tent"}:
            sc.gilab.rfilter = rf
        else:
            self.say("film: the %s filter is not one of the add-on's: Gaussian" % rf)
        sampler = s.get("sampler", {})
        if "sample_count" in sampler:
            sc.gilab.spp = int(sampler["sample_count"])
        sc.gilab.seed = int(sampler.get("seed", 0))
        cam = bpy.data.cameras.new("Camera")
        o = bpy.data.objects.new("Camera", cam)
        self.context.collection.objects.link(o)
        sc.camera = o
        m = Matrix(np.asarray(s.get("to_world", np.identity(4))).tolist())
        cam.clip_start = float(s.get("near_clip", 1e-2))
        cam.clip_end = float(s.get("far_clip", 1e4))
        if s["type"] == "orthographic":
            cam.type = "ORTHO"
            half = m.col[0].xyz.length
            cam.ortho_scale = 2 * half * (1.0 if w >= h else h / w)
            for i in range(3):
                m.col[i].xyz = m.col[i].xyz.normalized()
        else:
            axis = s.get("fov_axis", "x")
            if "fov" in s:
                fov = math.radians(float(s["fov"]))
            else:  # Mitsuba's focal length on 35 mm film: the angle along the diagonal
                mm = float(str(s.get("focal_length", "50")).rstrip("m"))
                fov, axis = 2 * math.atan(math.hypot(36, 24) / (2 * mm)), "diagonal"
            larger = "x" if w >= h else "y"
            if axis in {"smaller", "diagonal"}:  # as the angle along x
                t = math.tan(fov / 2)
                if axis == "diagonal":
                    t *= w / math.hypot(w, h)
                elif larger == "x":
                    t *= w / h
                fov, axis = 2 * math.atan(t), "x"
            cam.sensor_fit = {"larger": "AUTO", "x": "HORIZONTAL", "y": "VERTICAL"}[axis]
            if axis == "larger":
                cam.angle = fov
            elif axis == "x":
                cam.angle_x = fov
            else:
                cam.angle_y = fov
            if s["type"] == "thinlens":
                cam.dof.use_dof = True
                cam.dof.focus_distance = float(s.get("focus_distance", cam.clip_end))
                radius = float(s.get("aperture_radius", 0.01))
                cam.dof.aperture_fstop = cam.lens / 1000.0 / (2 * radius)
        o.matrix_world = m @ translate.CAMERA_FLIP

    def integrator(self, i):
        g = self.context.scene.gilab
        schema = properties._schemas.get(i["type"])
        if schema is None:
            self.say("integrator '%s' is not provided by any plugin found" % i["type"])
            return
        g.integrator = i["type"]
        group = getattr(g, "params_" + i["type"])
        names = {p["name"] for p in schema["parameters"]}
        for k, v in i.items():
            if k == "type":
                continue
            if k in names:
                setattr(group, k, v)
            else:
                self.say("integrator parameter '%s' is not one of %s's" % (k, i["type"]))

    def run(self):
        sc = self.context.scene
        sc.render.engine = "GILAB"
        instances = {}
        for key, v in self.d.items():
            if isinstance(v, dict) and v.get("type") == "instance":
                instances.setdefault(v["group"]["id"], []).append((key, v))
        for key, v in self.d.items():
            if not isinstance(v, dict):
                continue
            t = v.get("type")
            if key.startswith("integrator") or t in properties._schemas:
                self.integrator(v)
            elif t in {"perspective", "thinlens", "orthographic"}:
                self.camera(v)
            elif t == "shapegroup":
                self.group(key, v, instances.get(key, []))
            elif t in {"instance"}:
                continue
            elif "vertex_positions" in v or t in {"rectangle", "cube", "disk", "sphere",
                                                  "cylinder", "obj", "ply", "serialized"}:
                self.shape(key, v)
            elif t in {"point", "spot", "directional", "constant", "envmap"}:
                self.light(key, v)
        return self.said


def import_file(context, path, report=print):
    """Reads PATH into the current scene; returns the messages said."""
    from . import engine
    gilab = engine.gilab_or_none()
    if gilab is None:
        raise ImportError(engine.missing_reason)
    d = gilab.xml_to_dict(os.path.abspath(path))
    return Importer(d, context, report).run()


from bpy_extras.io_utils import ImportHelper  # noqa: E402


class GILAB_OT_import(bpy.types.Operator, ImportHelper):
    """Read a Mitsuba XML scene into Blender objects and shader nodes"""
    bl_idname = "import_scene.gilab_mitsuba"
    bl_label = "Import Mitsuba scene (gilab)"
    filename_ext = ".xml"
    filter_glob: bpy.props.StringProperty(default="*.xml", options={"HIDDEN"})

    def execute(self, context):
        from . import engine
        try:
            import_file(context, self.filepath,
                        lambda m: self.report({"WARNING"}, "gilab: " + m))
        except Exception as e:
            self.report({"ERROR"}, engine.error_text(engine.gilab_or_none(), e))
            return {"CANCELLED"}
        return {"FINISHED"}


def menu(self, context):
    self.layout.operator(GILAB_OT_import.bl_idname, text="Mitsuba scene, gilab (.xml)")
