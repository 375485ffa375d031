"""Run the thesis's swarm of 128 Brownian microtubules and follow an observable every 50 cycles
with an analyzer: the mean end-to-end distance of the filaments, in nm, against time in us;
the trajectory goes to an extended XYZ file (ASE, OVITO, MDAnalysis read it).

    ./tsg python examples/python/swarm_observable.py --out out/python
"""

import argparse
import os
import pathlib

import matplotlib
import numpy as np
import tensegrity as t

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

here = pathlib.Path(__file__).resolve().parent
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--out", default="out/python", help="folder for the plot and trajectory")
parser.add_argument("--cycles", type=int, default=2000)
parser.add_argument("--backend", default="cpu")
args = parser.parse_args()
out = pathlib.Path(args.out)
out.mkdir(parents=True, exist_ok=True)
cycles = 200 if os.environ.get("TSG_EXAMPLE_QUICK") == "1" else args.cycles

scene = t.Scene.load(str(here.parent / "mt_swarm_128.toml"))
sim = t.Simulation(scene, backend=args.backend)
ends = np.array([[o.particles[0], o.particles[-1]] for o in scene.objects])
d_nm = scene.units.diameter_m * 1e9

times_us, lengths_nm = [], []


def end_to_end(s):
    x = s.state.positions
    times_us.append(s.time_s * 1e6)
    lengths_nm.append(np.linalg.norm(x[ends[:, 1]] - x[ends[:, 0]], axis=1).mean() * d_nm)


end_to_end(sim)
sim.add_analyzer(end_to_end, every=50)
trajectory = sim.write_trajectory(str(out / "swarm.xyz"), every=500)
report = sim.run(cycles)
sim.close_trajectory(trajectory)
print(f"{len(scene.objects)} filaments, {scene.node_count} nodes, {cycles} cycles on "
      f"{sim.backend}: {report['contacts']} contacts; {trajectory.frames} frames in "
      f"{trajectory.path}")
print(f"mean end-to-end distance {lengths_nm[0]:.2f} nm -> {lengths_nm[-1]:.2f} nm")

fig, ax = plt.subplots(figsize=(6, 3.5))
ax.plot(times_us, lengths_nm)
ax.set_xlabel("time (us)")
ax.set_ylabel("mean end-to-end distance (nm)")
ax.set_title(f"{len(scene.objects)} Brownian microtubules")
fig.tight_layout()
fig.savefig(out / "swarm_end_to_end.png", dpi=120)
print(f"wrote {out / 'swarm_end_to_end.png'}")
