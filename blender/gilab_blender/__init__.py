"""gilab in Blender: a render engine (GILAB) for gilab's integrators, with their parameters in
the Render properties, and Mitsuba XML export. Everything goes through gilab's Python module."""
bl_info = {
    "name": "gilab",
    "author": "gilab",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "Render properties > Render Engine > gilab; File > Import, File > Export",
    "description": "Render with gilab's light-transport integrators (BDPT, instant radiosity, ...)",
    "category": "Render",
}

import bpy

from . import compare, engine, export, importer, properties

# Blender's own panels that also serve gilab (materials, lights, world, camera, output)
_PANEL_PREFIXES = ("MATERIAL_PT_", "DATA_PT_", "WORLD_PT_", "RENDER_PT_format",
                   "RENDER_PT_output", "RENDER_PT_color_management", "NODE_")
_shared_panels = []


def _share_panels():
    for name in dir(bpy.types):
        cls = getattr(bpy.types, name, None)
        engines = getattr(cls, "COMPAT_ENGINES", None)
        if isinstance(engines, set) and name.startswith(_PANEL_PREFIXES) and \
                ("CYCLES" in engines or "BLENDER_EEVEE" in engines):
            engines.add("GILAB")
            _shared_panels.append(cls)


def register():
    g = engine.gilab_or_none()
    properties.register(g.plugins() if g else [])
    bpy.utils.register_class(engine.GilabRenderEngine)
    bpy.utils.register_class(properties.GILAB_PT_render)
    bpy.utils.register_class(export.GILAB_OT_export)
    bpy.utils.register_class(compare.GILAB_OT_compare)
    bpy.utils.register_class(importer.GILAB_OT_import)
    bpy.types.TOPBAR_MT_file_export.append(export.menu)
    bpy.types.TOPBAR_MT_file_import.append(importer.menu)
    _share_panels()


def unregister():
    for cls in _shared_panels:
        cls.COMPAT_ENGINES.discard("GILAB")
    _shared_panels.clear()
    bpy.types.TOPBAR_MT_file_import.remove(importer.menu)
    bpy.types.TOPBAR_MT_file_export.remove(export.menu)
    bpy.utils.unregister_class(importer.GILAB_OT_import)
    bpy.utils.unregister_class(compare.GILAB_OT_compare)
    bpy.utils.unregister_class(export.GILAB_OT_export)
    bpy.utils.unregister_class(properties.GILAB_PT_render)
    bpy.utils.unregister_class(engine.GilabRenderEngine)
    properties.unregister()
