"""The Python module against the executable and against known values (pytest; ctest runs it
with the build's module on PYTHONPATH and GILAB_BINARY naming the executable)."""
import _thread
import os
import subprocess
import threading
import time

import numpy as np
import pytest

import gilab

SOURCE = os.environ.get("GILAB_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BOX = os.path.join(SOURCE, "scenes", "cornell-box.xml")
GILAB = os.environ.get("GILAB_BINARY", "gilab")


def small_box():
    return gilab.load(BOX, defines={"res": "24"})


def as_written(image, scene):
    """The image as the EXR stores it: half floats unless the film asks for float32."""
    return image.astype(np.float16).astype(np.float32) if scene.component_format == "float16" else image


def test_scene_information():
    s = small_box()
    assert (s.width, s.height) == (24, 24)
    assert s.integrator == "path"
    assert s.emitter_count == 1 and s.shape_count > 0 and s.bsdf_count > 0
    lo, hi = s.bounds
    assert all(l < h for l, h in zip(lo, hi))
    assert os.path.samefile(s.source_files[0], BOX)


@pytest.mark.parametrize("integrator", ["path:max_depth=5", "clamped_ir:vpl_count=32"])
def test_render_equals_the_executable_bit_for_bit(tmp_path, integrator):
    s = small_box()
    r = gilab.render(s, integrator=integrator, spp=8, seed=11)
    out = tmp_path / "exe.exr"
    subprocess.run([GILAB, "render", BOX, "-D", "res=24", "--integrator", integrator, "--spp", "8",
                    "--seed", "11", "--no-png", "-q", "-o", str(out)], check=True)
    exe = gilab.read_image(str(out))
    img = r["image"]
    assert img.dtype == np.float32 and img.shape == (24, 24, 3)
    assert np.array_equal(as_written(img, s), exe)
    assert img.max() > 0
    st = r["stats"]
    assert st["spp"] == 8 and st["nonfinite"] == 0 and st["rays"] > 0 and st["seconds"] > 0
    assert st["integrator"] == integrator.split(":")[0]
    assert r["variance"].shape == img.shape and np.all(r["variance"] >= 0)


def test_display_image_equals_the_executables(tmp_path):
    """write_display is the executable's colour management: the same image gives the same PNG."""
    s = small_box()
    out = tmp_path / "exe.exr"
    subprocess.run([GILAB, "render", BOX, "-D", "res=24", "--spp", "4", "--seed", "5", "-q",
                    "-o", str(out)], check=True)
    r = gilab.render(s, spp=4, seed=5)
    gilab.write_display(str(tmp_path / "py.png"), r["image"])
    assert np.array_equal(gilab.read_image(str(tmp_path / "py.png")),
                          gilab.read_image(str(tmp_path / "exe.png")))


def test_thread_count_does_not_change_the_image():
    s = small_box()
    one = gilab.render(s, spp=4, seed=9, threads=1)["image"]
    two = gilab.render(s, spp=4, seed=9, threads=2)["image"]
    assert np.array_equal(one, two)


def test_seed_changes_the_image_and_repeats():
    s = small_box()
    a = gilab.render(s, spp=2, seed=1)["image"]
    b = gilab.render(s, spp=2, seed=1)["image"]
    c = gilab.render(s, spp=2, seed=2)["image"]
    assert np.array_equal(a, b) and not np.array_equal(a, c)


def test_time_budget_renders_passes_until_spent():
    r = gilab.render(small_box(), time=0.3)
    assert r["stats"]["spp"] >= 1 and r["stats"]["seconds"] >= 0.25


def test_scene_errors_carry_file_line_and_column(tmp_path):
    bad = tmp_path / "bad.xml"
    bad.write_text('<scene version="3.0.0">\n  <shape type="sphere">\n    <float name="radius" value="x"/>\n  </shape>\n</scene>\n')
    with pytest.raises(gilab.SceneError) as e:
        gilab.load(str(bad))
    assert f"{bad}:3:" in str(e.value)
    assert issubclass(gilab.SceneError, gilab.Error) and issubclass(gilab.Error, RuntimeError)
    with pytest.raises(gilab.SceneError, match="no such file|cannot|not found"):
        gilab.load(str(tmp_path / "missing.xml"))
    with pytest.raises(gilab.Error, match="nope"):
        gilab.render(small_box(), integrator="nope", spp=1)
    assert gilab._live_instances() == {"sessions": 0, "instances": 0}


def test_keyboard_interrupt_cancels_cleanly():
    s = small_box()
    threading.Timer(0.3, _thread.interrupt_main).start()
    t0 = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        gilab.render(s, spp=1_000_000)
    assert time.monotonic() - t0 < 10
    # nothing left behind, and the interpreter and module still work
    assert gilab._live_instances() == {"sessions": 0, "instances": 0}
    assert gilab.render(s, spp=1)["stats"]["spp"] == 1


def test_render_releases_the_gil():
    ticks = 0
    done = threading.Event()

    def count():
        nonlocal ticks
        while not done.is_set():
            ticks += 1
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    gilab.render(small_box(), time=0.5)
    done.set()
    t.join()
    assert ticks > 50  # a held GIL would have stopped the counter for the whole render


def test_metrics_on_known_images():
    ref = np.ones((8, 8, 3), np.float32)
    m = gilab.metrics(ref, ref)
    assert m["rmse"] == 0 and m["rel_mse"] == 0 and m["ssim"] == pytest.approx(1) and m["z_fail"] is None
    m = gilab.metrics(1.1 * ref, ref)
    assert m["rmse"] == pytest.approx(0.1, rel=1e-5)
    assert m["bias"] == pytest.approx(0.1, rel=1e-5)
    assert m["rel_mse"] == pytest.approx(0.01 / (1 + 1e-2), rel=1e-4)
    m = gilab.metrics(1.1 * ref, ref, reference_variance=np.full_like(ref, 1e-6))
    assert m["z_fail"] == 1.0  # 0.1 is 100 standard deviations off in every value
    with pytest.raises(ValueError):
        gilab.metrics(ref, np.ones((4, 4, 3), np.float32))


def test_plugins_and_their_schemas():
    by_name = {p["name"]: p for p in gilab.plugins()}
    assert {"path", "bdpt", "ir", "clamped_ir", "vpl", "rsm", "iir", "direct", "ptracer"} <= set(by_name)
    depth = {q["name"]: q for q in by_name["path"]["parameters"]}["max_depth"]
    assert depth["type"] == "int" and depth["default"] == "-1" and depth["doc"]
    assert by_name["path"]["library"].endswith("gilab_path.so")


def test_write_and_read_back(tmp_path):
    img = np.random.default_rng(1).random((6, 5, 3), dtype=np.float32)
    gilab.write_exr(str(tmp_path / "a.exr"), img)
    assert np.array_equal(gilab.read_image(str(tmp_path / "a.exr")), img)
    gilab.write_display(str(tmp_path / "a.png"), img)
    png = gilab.read_image(str(tmp_path / "a.png"))
    assert png.shape == img.shape and 0 <= png.min() and png.max() <= 1
    with pytest.raises(ValueError):
        gilab.write_exr(str(tmp_path / "b.exr"), np.ones((4, 4), np.float32))
