"""Error against time for two integrators on the bundled Cornell box, from Python.

    PYTHONPATH=build/python python3 examples/python/error_vs_time.py [OUT.png]

A bdpt reference first (20 s), then each integrator at growing time budgets; every image is
measured against the reference with gilab compare's relMSE and plotted on log-log axes."""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import gilab

here = os.path.dirname(os.path.abspath(__file__))
scene = gilab.load(os.path.join(here, "..", "..", "scenes", "cornell-box.xml"), defines={"res": "64"})
reference = gilab.render(scene, integrator="bdpt:max_depth=8", time=20, seed=1000)["image"]

budgets = [0.125, 0.25, 0.5, 1, 2, 4]
for integrator in ["path:max_depth=8", "bdpt:max_depth=8"]:
    seconds, errors = [], []
    for i, budget in enumerate(budgets):
        r = gilab.render(scene, integrator=integrator, time=budget, seed=i)
        seconds.append(r["stats"]["seconds"])
        errors.append(gilab.metrics(r["image"], reference)["rel_mse"])
        print(f"{integrator:18s} {seconds[-1]:6.2f} s  {r['stats']['spp']:5d} spp  relMSE {errors[-1]:.3g}")
    plt.loglog(seconds, errors, "o-", label=integrator.split(":")[0])

plt.xlabel("render time (s)")
plt.ylabel("relMSE against a 20 s bdpt reference")
plt.title("Cornell box, 64x64, max_depth 8")
plt.legend()
plt.grid(True, which="both", alpha=0.3)
out = sys.argv[1] if len(sys.argv) > 1 else "error-vs-time.png"
plt.savefig(out, dpi=100, bbox_inches="tight")
print("wrote", out)
