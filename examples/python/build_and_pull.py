"""Build a scene in Python (a clamped filament), pull its tip with a trap spring that moves a
little every batch, write velocities straight into the engine's memory through the local
snapshot, and record the force the clamp holds.

    ./tsg python examples/python/build_and_pull.py --out out/python
"""

import argparse
import pathlib

import numpy as np
import tensegrity as t

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--out", default="out/python", help="folder for the CSV")
args = parser.parse_args()
out = pathlib.Path(args.out)
out.mkdir(parents=True, exist_ok=True)

b = t.SceneBuilder(units="microtubule")
b.environment(t.Environment(drag=0.05, temperature=0))
b.add_tensegrity("filament", t.TensegrityParams(n_sections=6, k_ap=0.2),
                 origin=[0, 0, 0], direction=[1, 0, 0], fix_anchor_sets=[0])
scene = b.build()
print(scene)

sim = t.Simulation(scene, backend="cpu")
tip = int(scene.objects[0].particles[-1])
start = sim.state.positions[tip].copy()
trap = sim.add_trap(tip, start, stiffness=0.02)

# A sideways kick to every free node, written in place (no copy on the cpu backend).
free = np.asarray(scene.fixed) == 0
with sim.state.cpu_local_snapshot as s:
    s.velocity[free, 2] += 1e-3

rows = ["cycle,time_s,tip_y_m,clamp_force_y_n"]
for step in range(20):
    sim.move_trap(trap, start + [0, 0.1 * (step + 1), 0])
    sim.run(500)
    felt = sim.fixed_reactions()
    clamp = felt["forces"].sum(axis=0) / felt["cycles"]  # the clamp's mean force over the run
    y = sim.state.positions[tip, 1] - start[1]
    rows.append(f"{sim.cycle},{sim.time_s:.6g},{scene.units.length_m(y):.6g},"
                f"{scene.units.force_n(clamp[1]):.6g}")
(out / "pull.csv").write_text("\n".join(rows) + "\n")
print(f"tip pulled {scene.units.length_m(y) * 1e9:.1f} nm; the clamp holds "
      f"{scene.units.force_n(clamp[1]) * 1e12:.3g} pN; wrote {out / 'pull.csv'}")
