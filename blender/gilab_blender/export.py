"""File > Export > Mitsuba scene (gilab): the scene the engine renders, written as Mitsuba 3 XML
with its meshes as PLY files beside it, so that `gilab render` gives the add-on's image."""
import bpy
from bpy_extras.io_utils import ExportHelper

from . import engine


class GILAB_OT_export(bpy.types.Operator, ExportHelper):
    """Write the scene as Mitsuba 3 XML, as gilab renders it"""
    bl_idname = "export_scene.gilab_mitsuba"
    bl_label = "Export Mitsuba scene (gilab)"
    filename_ext = ".xml"
    filter_glob: bpy.props.StringProperty(default="*.xml", options={"HIDDEN"})

    def execute(self, context):
        gilab = engine.gilab_or_none()
        if gilab is None:
            self.report({"ERROR"}, engine.missing_reason)
            return {"CANCELLED"}
        notes = []
        try:
            d = engine.build_scene(context.evaluated_depsgraph_get(), notes.append)
            gilab.dict_to_xml(d, self.filepath)
        except Exception as e:
            self.report({"ERROR"}, engine.error_text(gilab, e))
            return {"CANCELLED"}
        for n in notes:
            self.report({"WARNING"}, "gilab: " + n)
        self.report({"INFO"}, "gilab: wrote %s" % self.filepath)
        return {"FINISHED"}


def menu(self, context):
    self.layout.operator(GILAB_OT_export.bl_idname, text="Mitsuba scene, gilab (.xml)")
