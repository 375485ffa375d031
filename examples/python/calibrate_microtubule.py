"""Calibrate a tensegrity filament to a microtubule's flexural rigidity (2.2e-23 N m^2,
Gittes et al. 1993), check it with the thesis's cantilever bend, and plot the bent profile
against beam theory (Eq. 28).

    ./tsg python examples/python/calibrate_microtubule.py --out out/python
"""

import argparse
import os
import pathlib

import matplotlib
import tensegrity as t

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--out", default="out/python", help="folder for the plot and the JSON")
args = parser.parse_args()
out = pathlib.Path(args.out)
out.mkdir(parents=True, exist_ok=True)
quick = os.environ.get("TSG_EXAMPLE_QUICK") == "1"  # the tests: the static solve only

target = 2.2e-23  # N m^2
r = t.calibrate(target)
print(f"calibrated: k_ap = {r.params.k_ap:.4g}, anchor distance {r.params.anchor_distance:.3g} "
      f"diameters; static EI = {r.ei_measured:.4g} N m^2 ({r.relative_error:+.2e})")

bend = t.bend(r.params, method="static" if quick else "dynamic")
print(f"{bend.method} bend: EI_sim = {bend.ei_sim:.6g} = {bend.ei_si:.4g} N m^2, "
      f"y(L) = {100 * bend.deflection_ratio:.2f} % of L = {bend.length_m * 1e6:.2f} um long")
bend.save(out / "calibrated_bend.json")

d_nm = 24.0  # one diameter (microtubule units)
fig, ax = plt.subplots(figsize=(6, 3.5))
ax.plot([x * d_nm for x in bend.x], [y * d_nm for y in bend.y], "o", ms=3,
        label=f"tensegrity ({bend.method})")
ax.plot([x * d_nm for x in bend.x], [y * d_nm for y in bend.y_eq28], "-",
        label="Eq. 28, EI = %.3g N m$^2$" % bend.ei_si)
ax.set_xlabel("x (nm)")
ax.set_ylabel("deflection y (nm)")
ax.set_title("Cantilever calibrated to EI = 2.2e-23 N m$^2$")
ax.legend()
fig.tight_layout()
fig.savefig(out / "calibrated_bend.png", dpi=120)
print(f"wrote {out / 'calibrated_bend.png'}")
