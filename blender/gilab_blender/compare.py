"""Side by side in Blender: the current frame rendered with several integrator configurations,
each measured against a reference, by `gilab compare` (its report: the error-against-time
curve, the table, error maps). The scene is exported into the report folder first, so that the
report says what was rendered; the comparison runs in its own process, as on the command line."""
import json
import os
import shutil
import subprocess

import bpy

from . import engine


def executable(gilab):
    """The gilab executable beside the module: build/python -> build/gilab, and
    PREFIX/lib/gilab/python -> PREFIX/bin/gilab; else the one on PATH."""
    here = os.path.dirname(os.path.abspath(gilab.__file__))
    for path in (os.path.join(here, "..", "gilab"),
                 os.path.join(here, "..", "..", "..", "bin", "gilab")):
        if os.path.isfile(path) and os.access(path, os.X_OK):
            return os.path.normpath(path)
    found = shutil.which("gilab")
    if found:
        return found
    raise FileNotFoundError("the gilab executable was found neither beside the module (%s) nor "
                            "on PATH; gilab compare runs it" % here)


def command(gilab, context, configurations, output, reference_integrator="bdpt",
            reference_time=60.0, time_budgets="", spp=0, reference="", report=print):
    """Exports the frame into OUTPUT/scene/ and returns the `gilab compare` command line."""
    configurations = [c.strip() for c in configurations if c.strip()]
    if not configurations:
        raise ValueError("no integrator configuration to compare")
    scene_dir = os.path.join(output, "scene")
    os.makedirs(scene_dir, exist_ok=True)
    xml = os.path.join(scene_dir, "scene.xml")
    gilab.dict_to_xml(engine.build_scene(context.evaluated_depsgraph_get(), report), xml)
    cmd = [executable(gilab), "compare", xml, "-o", output, "-q"]
    for c in configurations:
        cmd += ["--integrator", c]
    if reference:
        cmd += ["--reference", reference]
    else:
        cmd += ["--reference-integrator", reference_integrator,
                "--reference-time", repr(float(reference_time))]
    if time_budgets.strip():
        cmd += ["--time-budgets", time_budgets.strip()]
    elif spp:
        cmd += ["--spp", str(int(spp))]
    return cmd


def results(output):
    with open(os.path.join(output, "results.json")) as f:
        return json.load(f)


def compare(context, configurations, output, **options):
    """From Python: runs the comparison to its end and returns its results.json (as a dict).
    Raises RuntimeError with gilab compare's last words when it fails."""
    gilab = engine.gilab_or_none()
    if gilab is None:
        raise ImportError(engine.missing_reason)
    cmd = command(gilab, context, configurations, output, **options)
    done = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if done.returncode != 0:
        raise RuntimeError("gilab compare failed (%d): %s" % (done.returncode, done.stdout.strip()))
    return results(output)


class GILAB_OT_compare(bpy.types.Operator):
    """Render the current frame with each configuration and measure it against a reference
    (gilab compare); the report is written to the output folder"""
    bl_idname = "gilab.compare_integrators"
    bl_label = "Compare integrators"

    _process = None
    _timer = None

    def execute(self, context):
        s = context.scene.gilab
        gilab = engine.gilab_or_none()
        if gilab is None:
            self.report({"ERROR"}, engine.missing_reason)
            return {"CANCELLED"}
        output = bpy.path.abspath(s.compare_output)
        try:
            cmd = command(gilab, context, s.compare_configurations.split(";"), output,
                          s.compare_reference_integrator, s.compare_reference_time,
                          s.compare_time_budgets, s.spp,
                          report=lambda m: self.report({"WARNING"}, "gilab: " + m))
        except Exception as e:
            self.report({"ERROR"}, engine.error_text(gilab, e))
            return {"CANCELLED"}
        self._output = output
        if bpy.app.background:  # blender -b: no event loop to watch it from, so wait
            done = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            return self.finish(done.returncode, done.stdout)
        self._process = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                         text=True)
        self._timer = context.window_manager.event_timer_add(0.5, window=context.window)
        context.window_manager.modal_handler_add(self)
        self.report({"INFO"}, "gilab: comparing %d configurations into %s"
                    % (len(s.compare_configurations.split(";")), output))
        return {"RUNNING_MODAL"}

    def modal(self, context, event):
        if event.type == "ESC":
            self._process.terminate()
            self._process.wait()
            context.window_manager.event_timer_remove(self._timer)
            self.report({"WARNING"}, "gilab: comparison cancelled")
            return {"CANCELLED"}
        if event.type != "TIMER" or self._process.poll() is None:
            return {"PASS_THROUGH"}
        context.window_manager.event_timer_remove(self._timer)
        return self.finish(self._process.returncode, self._process.stdout.read())

    def finish(self, code, log):
        if code != 0:
            self.report({"ERROR"}, "gilab compare failed: %s" % log.strip()[-500:])
            return {"CANCELLED"}
        rows = results(self._output).get("results", [])
        self.report({"INFO"}, "gilab: %d results; report in %s"
                    % (len(rows), os.path.join(self._output, "report.html")))
        return {"FINISHED"}
