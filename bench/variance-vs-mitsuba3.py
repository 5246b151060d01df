#!/usr/bin/env python3
"""Noise per sample against Mitsuba 3 on its 16 BSDF reference scenes (../shared/scenes/
m3-test-bsdf-spheres), whose *_ref_rgb_var.exr images hold Mitsuba's per-sample variance.

What Mitsuba's variance image is: its `moment` integrator squares each sample in XYZ, the
variance m2 - m1^2 is taken per XYZ channel, and that variance image is written through the
XYZ-to-RGB matrix as if it were a colour (Mitsuba's test_renders.py; its z-test converts it
back to XYZ). So the per-channel RGB variance of gilab's estimator is not comparable with the
file's channels (a green surface's RGB variance is 1.3-2x the file's "RGB" numbers for the
same estimator). This benchmark compares like with like: Mitsuba's variance back in XYZ, and
gilab's per-sample variance of X, Y and Z, estimated from BATCHES independent renders of
BATCH_SPP samples each (the variance of a batch mean times BATCH_SPP).

Each scene is rendered with the files' settings (max_depth 2). Over the lit pixels with noise
(Mitsuba's mean above 0.01 in some channel, its per-sample standard deviation above a tenth of
the mean: below, its float rounding), the three channels summed, the table gives gilab's
per-sample variance over Mitsuba's as the ratio of their means, each pixel's variance taken
relative to its squared mean (as relMSE weighs the error), and in brackets the 2.5-97.5 % range
of that ratio over pixel bootstraps, the estimate's own spread. A ratio of 1.3 means 1.3x
Mitsuba's variance, that is 1.3x the time to equal error at equal speed.

Both means are unbiased. The median of the pixels' ratios, which this benchmark reported
before and still prints beside, is not where the two variance estimates have different
noise: Mitsuba's are moments of single samples, gilab's spreads of batch means, and their
skews differ most where samples are heavy-tailed (glossy highlights). Set against a moment
estimate of its own variance (512 single-sample renders), gilab's batch estimate read 1.023
[1.001-1.043] by the median on roughplastic_linear, and 1.014 [0.999-1.030] by the mean.

Usage: PYTHONPATH=BUILD/python bench/variance-vs-mitsuba3.py [INTEGRATOR ...] (default path)
Environment: SHARED (default ../shared beside the checkout), ONLY (a regular expression over
the scene names), BATCHES (default 24), BATCH_SPP (default 48).
"""
import os
import re
import sys
import time

import numpy as np

try:
    import gilab
except ImportError:
    sys.exit("variance-vs-mitsuba3: the gilab Python module is not on the path "
             "(PYTHONPATH=BUILD/python)")

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.environ.get("SHARED", os.path.join(HERE, "..", "shared"))
DIR = os.path.join(SHARED, "scenes/m3-test-bsdf-spheres/tests/scenes/bsdf_spheres")
SCENES = ["arealight", "pointlight", "constant", "envmap", "textured_diffuse",
          "textured_roughconductor", "roughdielectric", "roughplastic_linear",
          "roughplastic_nonlinear", "bumpmap", "normalmap", "normalmap_roughconductor",
          "normalmap_identity_roughconductor", "texturedprincipled1", "texturedprincipled2",
          "texturedprincipledthin"]
BATCHES = int(os.environ.get("BATCHES", "24"))
BATCH_SPP = int(os.environ.get("BATCH_SPP", "48"))
# linear sRGB (Rec. 709 primaries, D65) to CIE XYZ, as Mitsuba's srgb_to_xyz
RGB_TO_XYZ = np.array([[0.412453, 0.357580, 0.180423],
                       [0.212671, 0.715160, 0.072169],
                       [0.019334, 0.119193, 0.950227]])


def xyz(img):
    return img.astype(np.float64) @ RGB_TO_XYZ.T


def per_sample_variance_xyz(scene, integrator):
    """gilab's per-sample variance of X, Y, Z: the spread of independent batch means."""
    s1 = s2 = 0.0
    for seed in range(BATCHES):
        res = gilab.render(scene, integrator=integrator, spp=BATCH_SPP, seed=1000 + seed)
        m = xyz(res["image"])
        s1 = s1 + m
        s2 = s2 + m * m
    mean = s1 / BATCHES
    return (s2 / BATCHES - mean * mean) * (BATCHES / (BATCHES - 1.0)) * BATCH_SPP


def mean_ratio(var_xyz, ref, ref_var_xyz, rng):
    """gilab's per-sample variance over Mitsuba's as the ratio of their means over the lit
    pixels with noise, each pixel's relative to its squared mean (relMSE's weighting): both
    means are unbiased, whatever the two estimates' noise. With the 2.5-97.5 % range of the
    ratio over pixel bootstraps."""
    ref_xyz = xyz(ref).sum(axis=2)
    v_ref = ref_var_xyz.sum(axis=2)
    noisy = (ref.max(axis=2) > 0.01) & (v_ref > 1e-2 * ref_xyz * ref_xyz)
    norm = ref_xyz[noisy] ** 2
    g, m = var_xyz.sum(axis=2)[noisy] / norm, v_ref[noisy] / norm
    boot = []
    for _ in range(200):
        i = rng.integers(0, g.size, g.size)
        boot.append(g[i].sum() / m[i].sum())
    lo, hi = np.percentile(boot, [2.5, 97.5])
    return float(g.sum() / m.sum()), float(lo), float(hi), int(noisy.sum())


def median_ratio(var_xyz, ref, ref_var_xyz, rng):
    # Lit pixels with noise to compare: Mitsuba's variance, m2 - m1^2 in float, is rounding
    # (about 2e-4 at a mean of 1) where the estimator has none, as on a constant background.
    ref_xyz = xyz(ref).sum(axis=2)
    v_ref = ref_var_xyz.sum(axis=2)
    noisy = (ref.max(axis=2) > 0.01) & (v_ref > 1e-2 * ref_xyz * ref_xyz)
    r = var_xyz.sum(axis=2)[noisy] / v_ref[noisy]
    # the median of a variance estimated from BATCHES (near-normal) batch means falls short of
    # the variance by the median of chi-square(BATCHES - 1) / (BATCHES - 1): divided out
    k = BATCHES - 1
    r = r / np.median(rng.chisquare(k, 200000) / k)
    boot = [np.median(rng.choice(r, r.size)) for _ in range(200)]
    lo, hi = np.percentile(boot, [2.5, 97.5])
    return float(np.median(r)), float(lo), float(hi), int(noisy.sum())


def main():
    if not os.path.isdir(DIR):
        print("variance-vs-mitsuba3: %s not found (../shared is absent); skipped" % DIR)
        return 0
    integrators = sys.argv[1:] or ["path"]
    only = re.compile(os.environ.get("ONLY", ""))
    rng = np.random.default_rng(1)
    print("variance-vs-mitsuba3: gilab per-sample variance (XYZ) / Mitsuba 3's, the ratio of "
          "their means over lit pixels (relative variance) [2.5-97.5 %% bootstrap], and the "
          "median of the pixels' ratios; %d batches of %d spp" % (BATCHES, BATCH_SPP))
    print("%-36s" % "scene" + "".join("%-44s" % i for i in integrators))
    worst = {}
    for name in SCENES:
        if not only.search(name):
            continue
        ref = gilab.read_image(os.path.join(DIR, "refs/test_%s_ref_rgb.exr" % name))
        ref_var = xyz(gilab.read_image(os.path.join(DIR, "refs/test_%s_ref_rgb_var.exr" % name)))
        scene = gilab.load(os.path.join(DIR, "test_%s_path.xml" % name))
        row = "%-36s" % name
        for integ in integrators:
            t0 = time.time()
            spec = integ + ("," if ":" in integ else ":") + "max_depth=2"
            var = per_sample_variance_xyz(scene, spec)
            m, lo, hi, n = mean_ratio(var, ref, ref_var, rng)
            med = median_ratio(var, ref, ref_var, rng)[0]
            worst[integ] = max(worst.get(integ, 0.0), lo)
            row += "%-44s" % ("%.3f [%.3f-%.3f] (median %.3f) %4d px %.0fs" %
                              (m, lo, hi, med, n, time.time() - t0))
        print(row, flush=True)
    print("largest lower bound: " + ", ".join("%s %.3f" % kv for kv in worst.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
