"""The render engine GILAB: the evaluated scene, translated in memory (translate.py), rendered by
gilab's Python module on Blender's render thread, the image shown as passes finish, Esc
cancelling within a tile, and what did not convert in the render's report."""
import numpy as np

import bpy

from . import locate, properties, translate

missing_reason = ""  # why gilab cannot render, shown in the Render properties
# The session of the frames being rendered one after the other (an animation): its settings,
# the frame it rendered last, and what each frame did with the integrator instance.
_animation = {"key": None, "session": None, "frame": None}
frame_log = []  # (frame, kept_instance), for the report and for tests


def gilab_or_none():
    global missing_reason
    try:
        g = locate.gilab_module()
        missing_reason = ""
        return g
    except ImportError as e:
        missing_reason = str(e)
        return None


def error_text(gilab, e):
    """What an error says in Blender's report: gilab's own and a ValueError as they are, any
    other (an add-on bug) with its type."""
    known = (gilab.Error, ValueError) if gilab is not None else (ValueError,)
    return "gilab: %s" % (e if isinstance(e, known) else "%s: %s" % (type(e).__name__, e))


def stop_requested(render_engine):
    """Esc in Blender's render window (a function of its own, so that headless tests can press it)."""
    return render_engine.test_break()


def render_size(scene):
    r = scene.render
    return (max(1, r.resolution_x * r.resolution_percentage // 100),
            max(1, r.resolution_y * r.resolution_percentage // 100))


def build_scene(depsgraph, report):
    """The gilab scene dict of the depsgraph, with the Render properties' integrator."""
    s = depsgraph.scene.gilab
    return translate.scene_dict(depsgraph, properties.integrator_dict(s), s.spp, s.seed, report,
                                s.rfilter)


class GilabRenderEngine(bpy.types.RenderEngine):
    bl_idname = "GILAB"
    bl_label = "gilab"
    bl_use_preview = False
    bl_use_postprocess = True

    def show(self, image, w, h):
        """Writes a (h, w, 3) image into Blender's render result (rows bottom-up, RGBA)."""
        rgba = np.ones((h, w, 4), np.float32)
        rgba[:, :, :3] = np.nan_to_num(image[::-1], nan=0.0, posinf=0.0, neginf=0.0)
        result = self.begin_result(0, 0, w, h)
        result.layers[0].passes["Combined"].rect = rgba.reshape(-1, 4)
        self.end_result(result)

    def render(self, depsgraph):
        gilab = gilab_or_none()
        if gilab is None:
            self.report({"ERROR"}, missing_reason)
            return
        try:
            self.render_with(gilab, depsgraph)
        except Exception as e:  # a scene error, or a bug of the add-on: said, never a crash
            self.report({"ERROR"}, error_text(gilab, e))

    def render_with(self, gilab, depsgraph):
        scene = depsgraph.scene
        settings = scene.gilab
        w, h = render_size(scene)
        notes = []
        d = build_scene(depsgraph, notes.append)
        for n in notes:
            self.report({"WARNING"}, "gilab: " + n)
        loaded = gilab.load_dict(d)

        def progress(done, total, image):
            if total:
                self.update_progress(done / total)
            self.update_stats("", "gilab %s: %d%s spp" % (settings.integrator, done,
                                                       "/%d" % total if total else ""))
            if image is not None:
                self.show(image, w, h)
            return stop_requested(self)

        # In an animation, the next frame of the same settings goes to the same session, so
        # that an integrator that can be told what moved (incremental IR) keeps its state; a
        # still, a cancelled frame and the last frame leave nothing alive.
        budget = settings.time_budget
        options = dict(spp=settings.spp, seed=settings.seed, variance=False,
                       time=budget if budget > 0 else None, threads=settings.threads)
        key = (scene.name, repr(sorted(properties.integrator_dict(settings).items())),
               repr(sorted(options.items())))
        a = _animation
        if not self.is_animation:
            a.update(key=None, session=None, frame=None)
            session = gilab.Session(**options)
        else:
            if a["key"] != key or a["frame"] is None or scene.frame_current != a["frame"] + 1:
                a.update(key=key, session=gilab.Session(**options))
            session = a["session"]
        a["frame"] = None  # until this frame is whole
        r = session.render(loaded, progress=progress, progress_interval=settings.update_interval)
        del session
        st = r["stats"]
        if self.is_animation and not st["cancelled"] and scene.frame_current < scene.frame_end:
            a["frame"] = scene.frame_current
        else:
            a.update(key=None, session=None, frame=None)
        frame_log.append((scene.frame_current, st["kept_instance"]))
        self.show(r["image"], w, h)
        self.report({"INFO"}, "gilab %s: %d spp in %.2f s, %.1f Mrays/s%s%s" % (
            st["integrator"], st["spp"], st["seconds"],
            st["rays"] / max(st["seconds"], 1e-9) * 1e-6,
            ", cancelled" if st["cancelled"] else "",
            ", the instance kept from the frame before" if st["kept_instance"] else ""))
