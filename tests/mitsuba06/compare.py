#!/usr/bin/env python3
"""gilab against Mitsuba 0.6 on the scenes of make_scenes.py: each scene rendered by both, side
by side in one run (tests/mitsuba06/README.md).

    compare.py GILAB_BINARY [--spp N] [--keep DIR]

Mitsuba 0.6 is looked for at $MITSUBA_DIST (default ~/peers/src/mitsuba/dist), built by hand
from its fetched source; without it the comparison is skipped (exit code 77). The gilab Python
module is found beside the binary (BUILD/python).

For each scene: gilab at N spp with two seeds, Mitsuba at 4N spp. It passes when every
channel's mean is within 1 % of Mitsuba's, and gilab's relMSE against Mitsuba is at the noise:
at most 1.5x what two gilab renders say gilab's own noise is (Mitsuba's image, at four times
the samples, adds a quarter of its own noise per sample). A texture placed elsewhere, a
normal smoothed across another edge or a different Fresnel term each fail one or the other."""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SCENES = ["uv-formats", "bitmap-params", "minified", "conductor-exteta", "numbers",
          "smooth-angle"]


def corpus_dir():
    return os.environ.get("GILAB_EXTERNAL_SCENES",
                          os.path.expanduser("~/.cache/gilab/external-scenes"))


def kitchen(out):
    """Bitterli's kitchen as practical-path-guiding ships it (a 0.5 file: OBJ meshes, JPEG and
    PNG textures, trilinear filtering, bump maps, a mask), where tools/layout-external-scenes.sh
    has laid it out. Made comparable: 0.6.0 as its version (0.6's upgrade of 0.5 files changes
    nothing else), path in place of guided_path, a constant sky in place of sunsky (which gilab
    does not model), 350 x 200 pixels, and without the meshes the fetched copy lacks. Returns
    the scene file and its folder, or None."""
    import re
    folder = os.path.join(corpus_dir(), "practical-path-guiding", "scenes", "kitchen")
    src = os.path.join(folder, "kitchen.xml")
    if not os.path.exists(src):
        return None
    s = open(src).read()
    s = s.replace('<scene version="0.5.0" >',
                  '<scene version="0.6.0" >\n\t<default name="spp" value="64"/>')
    s = re.sub(r'<integrator type="guided_path">.*?</integrator>',
               '<integrator type="path"><integer name="maxDepth" value="8"/></integrator>', s,
               flags=re.S)
    s = re.sub(r'<emitter type="sunsky">.*?</emitter>',
               '<emitter type="constant"><spectrum name="radiance" value="5"/></emitter>', s,
               flags=re.S)
    s = re.sub(r'<integer name="sampleCount" value="\d+" />',
               '<integer name="sampleCount" value="$spp" />', s)
    s = s.replace('<integer name="width" value="700" />', '<integer name="width" value="350" />')
    s = s.replace('<integer name="height" value="400" />',
                  '<integer name="height" value="200" />')

    def present(m):
        f = re.search(r'value="(models/[^"]+)"', m.group(0))
        return m.group(0) if not f or os.path.exists(os.path.join(folder, f.group(1))) else ""
    s = re.sub(r'<shape type="obj"[^>]*>.*?</shape>', present, s, flags=re.S)
    # a name of its own: the folder on the search path holds kitchen.xml
    with open(os.path.join(out, "kitchen-compared.xml"), "w") as f:
        f.write(s)
    return "kitchen-compared", folder


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("gilab")
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--keep", help="write the scenes and images here and keep them")
    args = ap.parse_args()
    mts = os.environ.get("MITSUBA_DIST",
                         os.path.expanduser("~/peers/src/mitsuba/dist"))
    if not os.access(os.path.join(mts, "mitsuba"), os.X_OK):
        print("mitsuba06 comparison: Mitsuba 0.6 not found at %s (build it by hand from its "
              "fetched source, or set MITSUBA_DIST); skipped" % mts)
        return 77
    gilab = os.path.abspath(args.gilab)
    sys.path.insert(0, os.path.join(os.path.dirname(gilab), "python"))
    try:
        import numpy as np
        import gilab as gl
        import make_scenes
    except ImportError as e:
        print("mitsuba06 comparison: %s (needs the gilab Python module, NumPy and Pillow); "
              "skipped" % e)
        return 77

    out = args.keep or tempfile.mkdtemp(prefix="gilab-mitsuba06-")
    make_scenes.main(out)
    env = dict(os.environ, LD_LIBRARY_PATH=mts)

    def run(cmd):
        r = subprocess.run(cmd, cwd=out, env=env, capture_output=True, text=True)
        return r.returncode, r.stdout + r.stderr

    def image(name):
        return np.asarray(gl.read_image(os.path.join(out, name)), dtype=np.float32)[..., :3]

    def relmse(a, b):  # gilab compare's relMSE (eps 1e-2)
        return gl.metrics(a, b)["rel_mse"]

    scenes = [(s, None) for s in SCENES]
    external = kitchen(out)
    if external:
        scenes.append(external)
    else:
        print("(the kitchen is absent from %s: lay it out with tools/layout-external-scenes.sh "
              "to compare it too)" % corpus_dir())
    failed = []
    print("%-18s %-26s %-11s %-11s %s" % ("scene", "mean gilab / Mitsuba (rgb)",
                                          "relMSE", "gilab noise", "ratio"))
    for s, folder in scenes:
        search = ["-a", folder] if folder else []
        m = "m-%s.exr" % s
        for f in (m, "g1-%s.exr" % s, "g2-%s.exr" % s):
            if os.path.exists(os.path.join(out, f)):
                os.remove(os.path.join(out, f))
        rc, log = run([os.path.join(mts, "mitsuba"), "-q", "-D", "spp=%d" % (4 * args.spp)] +
                      search + ["-o", m, s + ".xml"])
        # Mitsuba 0.6 exits 0 when a render fails: its image says whether it rendered
        if not os.path.exists(os.path.join(out, m)):
            print("%s: Mitsuba 0.6 rendered nothing:\n%s" % (s, log))
            failed.append(s)
            continue
        bad = False
        for seed in (1, 2):
            rc, log = run([gilab, "render", s + ".xml", "-D", "spp=%d" % args.spp, "--seed",
                           str(seed), "-q", "--no-png", "-o", "g%d-%s.exr" % (seed, s)] + search)
            if rc != 0:
                print("%s: gilab failed:\n%s" % (s, log))
                bad = True
        if bad:
            failed.append(s)
            continue
        mi, g1, g2 = image(m), image("g1-%s.exr" % s), image("g2-%s.exr" % s)
        means = [x.reshape(-1, 3).mean(0, dtype=np.float64) for x in (g1, mi)]
        ratio = means[0] / means[1]
        err = relmse(g1, mi)
        noise = 0.5 * (relmse(g1, g2) + relmse(g2, g1)) / 2  # one render's, from two
        ok = bool(np.all(np.abs(ratio - 1) < 0.01)) and err <= 1.5 * noise
        print("%-18s %-26s %-11.3e %-11.3e %.2f %s" % (
            s, " ".join("%.4f" % r for r in ratio), err, noise, err / noise,
            "" if ok else "FAILED"))
        if not ok:
            failed.append(s)
    if args.keep:
        print("scenes and images kept in", out)
    else:
        shutil.rmtree(out, ignore_errors=True)
    if failed:
        print("mitsuba06 comparison: differs from Mitsuba 0.6 on", ", ".join(failed))
        return 1
    print("mitsuba06 comparison: all %d scenes agree with Mitsuba 0.6" % len(scenes))
    return 0


if __name__ == "__main__":
    sys.exit(main())
