"""Inside Blender, for check-zip.sh: install the add-on's zip with Blender's installer, enable
it, and render a cube (mode renders OUT), or check the message when the module is gone (mode
refuses MISSING_DIR)."""
import os
import sys

import addon_utils
import bpy

zip_path, mode, arg = sys.argv[sys.argv.index("--") + 1:][:3]
bpy.ops.preferences.addon_install(filepath=zip_path)
addon_utils.enable("gilab_blender", default_set=True)
import gilab_blender  # noqa: E402
from gilab_blender import engine  # noqa: E402

assert os.environ["BLENDER_USER_SCRIPTS"] in gilab_blender.__file__, gilab_blender.__file__
sc = bpy.context.scene
sc.render.engine = "GILAB"
sc.render.resolution_x, sc.render.resolution_y, sc.render.resolution_percentage = 32, 24, 100
sc.render.image_settings.file_format = "OPEN_EXR"
sc.render.filepath = arg
if mode == "renders":
    g = engine.gilab_or_none()
    assert g is not None, engine.missing_reason
    assert g.__file__.startswith(os.path.dirname(os.path.dirname(zip_path))[:-len("share")]), g.__file__
    sc.gilab.spp = 4
    bpy.ops.render.render(write_still=True)
    img = g.read_image(arg)
    assert img.shape == (24, 32, 3) and img.mean() > 0.01, img.mean()
else:
    assert engine.gilab_or_none() is None
    assert arg in engine.missing_reason and "GILAB_PYTHONPATH" in engine.missing_reason, \
        engine.missing_reason
    try:
        bpy.ops.render.render(write_still=True)
        raise AssertionError("rendered without gilab")
    except RuntimeError as e:
        assert "gilab's Python module was not found" in str(e), e
    assert not os.path.exists(os.path.join(os.path.dirname(arg), "out.exr"))
print("zip_check: %s ok" % mode)
sys.stdout.flush()
