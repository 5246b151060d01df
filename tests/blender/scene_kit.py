"""Scenes built in Blender by the tests: a Cornell box from primitives, a textured mesh, each
light type, an environment; and rendering them through the engine to an EXR."""
import math
import os

import bpy
import numpy as np

SOURCE = os.environ.get("GILAB_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
CHECKER = os.path.join(SOURCE, "tests", "data", "checker.png")


def fresh():
    """An empty scene, with the add-on enabled (factory settings turn add-ons off)."""
    import addon_utils
    bpy.ops.wm.read_factory_settings(use_empty=True)
    addon_utils.enable("gilab_blender", default_set=True)


def material(name, shader="ShaderNodeBsdfDiffuse", **inputs):
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    nt = m.node_tree
    nt.nodes.clear()
    out = nt.nodes.new("ShaderNodeOutputMaterial")
    s = nt.nodes.new(shader)
    for k, v in inputs.items():
        s.inputs[k].default_value = v
    nt.links.new(s.outputs[0], out.inputs["Surface"])
    return m, s


def textured(name, image_path, shader="ShaderNodeBsdfDiffuse", socket="Color"):
    m, s = material(name, shader)
    tex = m.node_tree.nodes.new("ShaderNodeTexImage")
    tex.image = bpy.data.images.load(image_path)
    m.node_tree.links.new(tex.outputs["Color"], s.inputs[socket])
    return m


def plane(name, size, location, rotation, mat):
    bpy.ops.mesh.primitive_plane_add(size=size, location=location, rotation=rotation)
    o = bpy.context.object
    o.name = name
    o.data.materials.append(mat)
    return o


def camera(location, target, lens=35.0, kind="PERSP"):
    bpy.ops.object.camera_add(location=location)
    cam = bpy.context.object
    d = np.array(target, float) - np.array(location, float)
    cam.rotation_mode = "QUATERNION"
    from mathutils import Vector
    cam.rotation_quaternion = Vector(d).to_track_quat("-Z", "Y")
    cam.data.lens = lens
    cam.data.type = kind
    bpy.context.scene.camera = cam
    return cam


def light(kind, location, energy, **props):
    data = bpy.data.lights.new(kind.lower(), kind)
    data.energy = energy
    for k, v in props.items():
        setattr(data, k, v)
    o = bpy.data.objects.new(kind.lower(), data)
    bpy.context.scene.collection.objects.link(o)
    o.location = location
    return o


def world(color=None, strength=1.0, image=None):
    w = bpy.data.worlds.new("world")
    bpy.context.scene.world = w
    w.use_nodes = True
    bg = w.node_tree.nodes["Background"]
    bg.inputs["Strength"].default_value = strength
    if color is not None:
        bg.inputs["Color"].default_value = (*color, 1.0)
    if image is not None:
        env = w.node_tree.nodes.new("ShaderNodeTexEnvironment")
        env.image = bpy.data.images.load(image)
        w.node_tree.links.new(env.outputs["Color"], bg.inputs["Color"])
    return w


def cornell_box():
    """The box from planes, a textured sphere, a glossy cube, and every light type."""
    white, _ = material("white", **{"Color": (0.7, 0.7, 0.7, 1)})
    red, _ = material("red", **{"Color": (0.6, 0.05, 0.05, 1)})
    green, _ = material("green", **{"Color": (0.1, 0.5, 0.1, 1)})
    h = math.pi / 2
    plane("floor", 2, (0, 0, 0), (0, 0, 0), white)
    plane("ceiling", 2, (0, 0, 2), (math.pi, 0, 0), white)
    plane("back", 2, (0, 1, 1), (h, 0, 0), white)
    plane("left", 2, (-1, 0, 1), (0, h, 0), red)
    plane("right", 2, (1, 0, 1), (0, -h, 0), green)
    bpy.ops.mesh.primitive_uv_sphere_add(radius=0.35, location=(-0.35, 0.2, 0.35), segments=24,
                                         ring_count=12)
    bpy.ops.object.shade_smooth()
    bpy.context.object.data.materials.append(textured("checker", CHECKER))
    bpy.ops.mesh.primitive_cube_add(size=0.5, location=(0.4, -0.2, 0.25), rotation=(0, 0, 0.4))
    glossy, _ = material("principled", "ShaderNodeBsdfPrincipled",
                         **{"Base Color": (0.2, 0.3, 0.8, 1), "Roughness": 0.3, "Metallic": 0.5})
    bpy.context.object.data.materials.append(glossy)
    light("AREA", (0, 0, 1.98), 20.0, size=0.5)
    light("POINT", (0.5, -0.5, 1.5), 5.0, shadow_soft_size=0.0)
    spot = light("SPOT", (-0.6, -0.8, 1.6), 20.0, spot_size=math.radians(50), shadow_soft_size=0.0)
    spot.rotation_euler = (math.radians(40), 0, math.radians(-30))
    sun = light("SUN", (0, 0, 5), 0.5, angle=0.0)
    sun.rotation_euler = (math.radians(20), 0, 0)
    world(color=(0.05, 0.06, 0.08))
    camera((0, -3.2, 1.0), (0, 0, 1.0), lens=32)


def settings(integrator="path", spp=16, seed=3, width=48, height=36, **params):
    sc = bpy.context.scene
    sc.render.engine = "GILAB"
    sc.render.resolution_x, sc.render.resolution_y = width, height
    sc.render.resolution_percentage = 100
    g = sc.gilab
    g.integrator = integrator
    g.spp, g.seed = spp, seed
    for k, v in params.items():
        setattr(getattr(g, "params_" + integrator), k, v)


def render_to(path):
    """F12 as the command line does it: the engine's image, saved as a 32-bit float EXR."""
    sc = bpy.context.scene
    sc.render.image_settings.file_format = "OPEN_EXR"
    sc.render.image_settings.color_depth = "32"
    sc.render.filepath = str(path)
    bpy.ops.render.render(write_still=True)
    return str(path)
