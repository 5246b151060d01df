"""A Blender scene (its evaluated depsgraph) as a gilab scene dict, in the form of Mitsuba 3's
load_dict: meshes in memory with their uv and (split) normals, shapes that share a mesh as
instances of one shapegroup, lights, the world and the camera. What does not map is reported."""
import math

import numpy as np
from mathutils import Matrix, Vector

from . import materials
from .materials import rgb

# Mitsuba's camera looks along +z with +x to the left; Blender's along -z with +x to the right.
CAMERA_FLIP = Matrix.Rotation(math.pi, 4, "Y")
# Spot and area lights shine along -z of their object; Mitsuba's along +z.
LIGHT_FLIP = Matrix.Rotation(math.pi, 4, "X")
# Blender's equirectangular world, u = 1/2 - atan2(y, x) / 2 pi about z up, in Mitsuba's
# envmap frame, u = atan2(x, -z) / 2 pi about y up: Mitsuba's local (x, y, z) is Blender's
# world (y, z, x).
ENVMAP_FRAME = Matrix(((0, 0, 1, 0), (1, 0, 0, 0), (0, 1, 0, 0), (0, 0, 0, 1)))


def matrix(m):
    return np.array(m, dtype=float)


class Translator:
    def __init__(self, depsgraph, report):
        self.depsgraph = depsgraph
        self.scene = depsgraph.scene
        self.report = report  # report(message), each message once
        self.said = set()
        self.conv = materials.Conversion(lambda mat, msg: self.say("material '%s': %s" % (mat, msg)))
        self.out = {"type": "scene"}
        self.bsdfs = {}  # material name -> (id, radiance)
        self.names = set()

    def say(self, message):
        if message not in self.said:
            self.said.add(message)
            self.report(message)

    def key(self, base):
        k, n = base, 2
        while k in self.names or k in self.out:
            k, n = "%s.%d" % (base, n), n + 1
        self.names.add(k)
        return k

    # --- materials -------------------------------------------------------------------------
    def material(self, mat):
        name = mat.name if mat else None
        if name not in self.bsdfs:
            bsdf, radiance = materials.material_bsdf(mat, self.conv)
            key = self.key("mat:" + (name or "default"))
            self.out[key] = bsdf
            self.bsdfs[name] = (key, radiance)
        return self.bsdfs[name]

    # --- meshes ----------------------------------------------------------------------------
    def mesh_parts(self, obj):
        """The evaluated object's triangles split by material slot: [(material, mesh dict)]."""
        me = obj.to_mesh()
        try:
            me.calc_loop_triangles()
            if hasattr(me, "calc_normals_split"):
                me.calc_normals_split()
            n_tri = len(me.loop_triangles)
            if n_tri == 0:
                return []
            co = np.empty(len(me.vertices) * 3, np.float32)
            me.vertices.foreach_get("co", co)
            co = co.reshape(-1, 3)
            loops = np.empty(n_tri * 3, np.int64)
            me.loop_triangles.foreach_get("loops", loops)
            verts = np.empty(n_tri * 3, np.int64)
            me.loop_triangles.foreach_get("vertices", verts)
            mat_index = np.empty(n_tri, np.int64)
            me.loop_triangles.foreach_get("material_index", mat_index)
            normals = np.empty(n_tri * 9, np.float32)
            me.loop_triangles.foreach_get("split_normals", normals)
            normals = normals.reshape(-1, 3)
            uv = None
            if me.uv_layers.active is not None:
                all_uv = np.empty(len(me.loops) * 2, np.float32)
                me.uv_layers.active.data.foreach_get("uv", all_uv)
                uv = all_uv.reshape(-1, 2)[loops]
                uv[:, 1] = 1.0 - uv[:, 1]  # Mitsuba's v runs down the image
            # corners that agree in vertex, normal and uv become one vertex
            cols = [verts[:, None].astype(np.float64), normals.astype(np.float64)]
            if uv is not None:
                cols.append(uv.astype(np.float64))
            corner_key = np.concatenate(cols, axis=1)
            parts = []
            slots = obj.material_slots
            for m in np.unique(mat_index):
                tris = np.nonzero(mat_index == m)[0]
                corners = (tris[:, None] * 3 + np.arange(3)).reshape(-1)
                unique, first, inverse = np.unique(corner_key[corners], axis=0, return_index=True,
                                                   return_inverse=True)
                src = corners[first]
                d = {"type": "mesh",
                     "vertex_positions": co[verts[src]],
                     "vertex_normals": normals[src],
                     "faces": inverse.reshape(-1, 3).astype(np.int64)}
                if uv is not None:
                    d["vertex_texcoords"] = uv[src]
                mat = slots[int(m)].material if int(m) < len(slots) else None
                parts.append((mat, d))
            return parts
        finally:
            obj.to_mesh_clear()

    def meshes(self):
        """Every mesh-like object instance; a mesh placed more than once (linked duplicates,
        collection and geometry-node instances) as a shapegroup and its instances."""
        placed = {}  # mesh key -> [(object, matrix)]
        for inst in self.depsgraph.object_instances:
            obj = inst.object
            if obj.type not in {"MESH", "CURVE", "SURFACE", "META", "FONT"}:
                if obj.type not in {"LIGHT", "CAMERA", "EMPTY", "ARMATURE", "LIGHT_PROBE"}:
                    self.say("object '%s' (%s) is not converted" % (obj.name, obj.type.lower()))
                continue
            if not obj.visible_camera and not inst.is_instance:
                self.say("object '%s' is hidden from the camera in Blender; gilab renders it"
                         % obj.name)
            data = obj.data
            shared = obj.type == "MESH" and not obj.original.modifiers and data is not None
            k = ("data", data.original.name) if shared else ("object", obj.original.name)
            placed.setdefault(k, []).append((obj, inst.matrix_world.copy()))
        # in the order of names, not of creation: an exported, imported and again exported
        # scene is written in the same order
        for k in sorted(placed, key=lambda k: min(o.name for o, _ in placed[k])):
            uses = sorted(placed[k], key=lambda u: u[0].name)
            obj = uses[0][0]
            parts = self.mesh_parts(obj)
            emits = any(self.material(mat)[1] is not None for mat, _ in parts)
            if len(uses) > 1 and not emits:  # emitters cannot be instanced (as in Mitsuba)
                group = {"type": "shapegroup"}
                for i, (mat, d) in enumerate(parts):
                    d["bsdf"] = {"type": "ref", "id": self.material(mat)[0]}
                    group["part%d" % i] = d
                gid = self.key("group:" + k[1])
                self.out[gid] = group
                for o, m in uses:
                    self.out[self.key("inst:" + o.name)] = {
                        "type": "instance", "to_world": matrix(m),
                        "group": {"type": "ref", "id": gid}}
                continue
            for o, m in uses:
                for mat, d in parts:
                    bsdf_id, emitted = self.material(mat)
                    shape = dict(d, to_world=matrix(m), bsdf={"type": "ref", "id": bsdf_id})
                    self.out[self.key("mesh:" + o.name)] = shape
                    if emitted is not None and max(emitted.radiance) > 0:
                        shape["emitter"] = {"type": "area", "radiance": rgb(emitted.radiance)}
                        if emitted.two_sided:
                            # Cycles' emission leaves both sides of a face, a Mitsuba area
                            # emitter the front: a second, turned copy emits from the back
                            self.out[self.key("mesh:" + o.name + ":back")] = dict(
                                shape, flip_normals=True,
                                emitter={"type": "area", "radiance": rgb(emitted.radiance)})

    # --- lights ----------------------------------------------------------------------------
    def lights(self):
        lights = [(i.object, i.matrix_world.copy()) for i in self.depsgraph.object_instances
                  if i.object.type == "LIGHT"]
        for obj, m in sorted(lights, key=lambda u: u[0].name):
            L = obj.data
            color = L.color
            name = self.key("light:" + obj.name)
            if L.type in {"POINT", "SPOT"}:
                if L.shadow_soft_size > 0:
                    self.say("light '%s': a radius (%g) is not modelled: rendered as a point"
                             % (obj.name, L.shadow_soft_size))
                intensity = rgb(color, L.energy / (4 * math.pi))  # W -> W/sr, as Cycles
                if L.type == "POINT":
                    self.out[name] = {"type": "point", "position": list(m.translation),
                                      "intensity": intensity}
                else:
                    cutoff = math.degrees(L.spot_size / 2)
                    self.out[name] = {"type": "spot", "to_world": matrix(m @ LIGHT_FLIP),
                                      "intensity": intensity, "cutoff_angle": cutoff,
                                      "beam_width": cutoff * (1 - L.spot_blend)}
                    self.say("light '%s': Cycles dims a spot light by the cosine to its axis "
                             "(and blends its edge smoothly); Mitsuba's spot, rendered here, "
                             "keeps its intensity to beam_width and falls off linearly" % obj.name)
            elif L.type == "SUN":
                if L.angle > 1e-3:
                    self.say("light '%s': the sun's angle is not modelled: a distant point"
                             % obj.name)
                direction = -(m.to_3x3() @ Vector((0.0, 0.0, 1.0)))
                self.out[name] = {"type": "directional", "direction": list(direction),
                                  "irradiance": rgb(color, L.energy)}
            elif L.type == "AREA":
                sx = L.size
                sy = L.size_y if L.shape in {"RECTANGLE", "ELLIPSE"} else L.size
                disk = L.shape in {"DISK", "ELLIPSE"}
                area = (math.pi * sx * sy / 4) if disk else sx * sy
                scale = Matrix.Diagonal((sx / 2, sy / 2, 1, 1))
                # Cycles' area light of power P has radiance P / (4 A) (measured against
                # Cycles 3.4, tests/blender), and blocks no ray: a null surface that emits.
                self.out[name] = {
                    "type": "disk" if disk else "rectangle",
                    "to_world": matrix(m @ scale @ LIGHT_FLIP),
                    "bsdf": {"type": "null"},
                    "emitter": {"type": "area", "radiance": rgb(color, L.energy / (4 * area))}}
                if L.spread < math.pi - 1e-3:
                    self.say("light '%s': area light spread is not modelled" % obj.name)

    # --- world -----------------------------------------------------------------------------
    def world(self):
        w = self.scene.world
        if w is None:
            return
        if not w.use_nodes or w.node_tree is None:
            self.out["world"] = {"type": "constant", "radiance": rgb(w.color)}
            return
        out = next((n for n in w.node_tree.nodes if n.bl_idname == "ShaderNodeOutputWorld"
                    and n.is_active_output), None)
        bg = materials.linked_node(out.inputs["Surface"]) if out else None
        if bg is None:
            return
        if bg.bl_idname != "ShaderNodeBackground":
            self.say("world: a %s node is not converted (a Background node is)" % bg.bl_label)
            return
        strength = float(bg.inputs["Strength"].default_value)
        env = materials.linked_node(bg.inputs["Color"])
        if env is None:
            c = bg.inputs["Color"].default_value
            if strength > 0 and max(c[:3]) > 0:
                self.out["world"] = {"type": "constant", "radiance": rgb(c, strength)}
            return
        if env.bl_idname != "ShaderNodeTexEnvironment" or env.image is None:
            self.say("world: a %s node on the background colour is not converted" % env.bl_label)
            return
        if env.inputs["Vector"].is_linked:
            self.say("world: the environment's mapping is not converted (Blender's default is)")
        if env.projection != "EQUIRECTANGULAR":
            self.say("world: only an equirectangular environment is converted")
            return
        tex = materials.image_texture(env, self.conv, "world", raw=False)
        if tex is not None:
            self.out["world"] = {"type": "envmap", "filename": tex["filename"], "scale": strength,
                                 "to_world": matrix(ENVMAP_FRAME)}

    # --- camera, film, sampler, integrator -------------------------------------------------
    def sensor(self, integrator, spp, seed, rfilter):
        r = self.scene.render
        w = max(1, r.resolution_x * r.resolution_percentage // 100)
        h = max(1, r.resolution_y * r.resolution_percentage // 100)
        cam_obj = self.scene.camera
        if cam_obj is None:
            raise ValueError("the scene has no camera")
        cam_obj = cam_obj.evaluated_get(self.depsgraph)
        cam = cam_obj.data
        if abs(r.pixel_aspect_x - r.pixel_aspect_y) > 1e-6:
            self.say("camera: non-square pixels are not converted")
        if cam.shift_x or cam.shift_y:
            self.say("camera: lens shift is not converted")
        to_world = cam_obj.matrix_world.normalized() @ CAMERA_FLIP
        film = {"type": "hdrfilm", "width": w, "height": h, "component_format": "float32",
                "rfilter": {"type": rfilter}}
        sensor = {"near_clip": float(cam.clip_start), "far_clip": float(cam.clip_end),
                  "film": film,
                  "sampler": {"type": "independent", "sample_count": spp, "seed": seed}}
        if cam.type == "ORTHO":
            half = cam.ortho_scale / 2 * (1.0 if w >= h else w / h)
            sensor.update(type="orthographic",
                          to_world=matrix(to_world @ Matrix.Diagonal((half, half, 1, 1))))
        else:
            if cam.type != "PERSP":
                self.say("camera: a %s camera is rendered as a perspective one" % cam.type.lower())
            fit = cam.sensor_fit
            axis = {"AUTO": "larger", "HORIZONTAL": "x", "VERTICAL": "y"}[fit]
            angle = cam.angle if fit == "AUTO" else (cam.angle_x if fit == "HORIZONTAL" else cam.angle_y)
            sensor.update(type="perspective", fov=math.degrees(angle), fov_axis=axis,
                          to_world=matrix(to_world))
            if cam.dof.use_dof:
                if cam.dof.focus_object is not None:
                    fo = cam.dof.focus_object.matrix_world.translation
                    view = -(cam_obj.matrix_world.to_3x3().normalized() @ Vector((0, 0, 1.0)))
                    focus = float((fo - cam_obj.matrix_world.translation).dot(view))
                else:
                    focus = cam.dof.focus_distance
                unit = self.scene.unit_settings.scale_length or 1.0
                sensor.update(type="thinlens", focus_distance=max(focus, 1e-4),
                              aperture_radius=cam.lens / 1000.0 / unit / (2 * cam.dof.aperture_fstop))
                if cam.dof.aperture_blades:
                    self.say("camera: aperture blades are not modelled: a round aperture")
        self.out["integrator"] = integrator
        self.out["sensor"] = sensor

    def run(self, integrator, spp, seed, rfilter):
        self.sensor(integrator, spp, seed, rfilter)
        self.world()
        self.lights()
        self.meshes()
        return self.out


def scene_dict(depsgraph, integrator, spp, seed, report, rfilter="gaussian"):
    """The gilab scene dict of the evaluated depsgraph; report(message) hears what does not map."""
    return Translator(depsgraph, report).run(integrator, spp, seed, rfilter)
