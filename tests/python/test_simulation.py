"""Scenes and simulations from Python against the command line and the engine itself."""

import os
import pathlib
import signal
import subprocess
import sys
import textwrap

import numpy as np
import pytest
import tensegrity as t


def test_a_trajectory_is_the_command_lines_bit_for_bit(examples, tsg_binary, tmp_path):
    """The same scene and seed through tsg run and through Simulation + write_trajectory give
    the same file, byte for byte (same frames, same engine, same writer)."""
    scene_file = tmp_path / "warm.toml"
    text = (examples / "cantilever.toml").read_text()
    text = text.replace("temperature = 0", "temperature = 1e-5\nseed = 7")
    text = text.replace("cycles = 150000", "cycles = 2000")
    text = text.replace("trajectory_every = 10000", "trajectory_every = 500")
    scene_file.write_text(text)
    out = tmp_path / "cli"
    subprocess.run([tsg_binary, "run", str(scene_file), "--out", str(out)], check=True,
                   capture_output=True)
    sim = t.Simulation(t.Scene.load(str(scene_file)), backend="cpu")
    mine = tmp_path / "python.xyz"
    w = sim.write_trajectory(str(mine), every=500)
    sim.run(1500)
    sim.run(500)  # split runs equal whole ones
    sim.close_trajectory(w)
    assert w.frames == 5 and not w.open
    cli = (out / "cantilever.xyz").read_bytes()
    assert mine.read_bytes() == cli


def test_zero_copy_write_is_seen_by_the_next_run(examples):
    scene = t.Scene.load(str(examples / "cantilever.toml"))
    for backend, dtype in (("cpu", np.float32), ("reference", np.float64)):
        sim = t.Simulation(scene, backend=backend)
        free = int(np.flatnonzero(np.asarray(scene.fixed) == 0)[-1])
        with sim.state.cpu_local_snapshot as s:
            assert s.in_place and s.position.dtype == dtype
            assert s.position.shape == (scene.node_count, 3)
            before = s.position[free].copy()
            s.velocity[free] = [0.0, 0.25, 0.0]
            with pytest.raises(RuntimeError, match="snapshot is open"):
                sim.run(1)
        sim.run(1)
        after = sim.state.positions[free]
        # One cycle moves the node by its velocity (0.25 along y) plus what its springs and
        # drag do in one cycle, which is far below 0.25 at rest: the written velocity was used.
        assert after[1] - before[1] == pytest.approx(0.25 * (1 - 0.05), rel=0.05)
        # And a write of a position: the state reads back what was written.
        with sim.state.cpu_local_snapshot as s:
            s.position[free, 2] += 1.5
            z = float(s.position[free, 2])
        assert sim.state.positions[free, 2] == pytest.approx(z, rel=1e-6)


def test_numerical_error_names_node_and_cycle():
    b = t.SceneBuilder(units="simulation")
    b.environment(drag=0.0)
    b.add_tensegrity("f", t.TensegrityParams(k_pp=5.0, k_aa=5.0, k_ap=5.0, n_sections=3,
                                             section_length=4))
    sim = t.Simulation(b.build(), backend="cpu")
    with sim.state.cpu_local_snapshot as s:
        s.position[3] = [1e30, 0, 0]  # a spring stretched far past anything finite
    with pytest.raises(t.NumericalError) as e:
        sim.run(100)
    assert e.value.cycle < 100 and 0 <= e.value.node < sim.scene.node_count
    assert isinstance(e.value, ArithmeticError)
    assert f"node {e.value.node}" in str(e.value)


def test_analyzers_traps_forces_and_live_parameters(examples):
    scene = t.Scene.load(str(examples / "cantilever.toml"))
    sim = t.Simulation(scene)
    seen = []
    a = sim.add_analyzer(lambda s: seen.append(s.cycle), every=250)
    sim.run(1000)
    assert seen == [250, 500, 750, 1000]
    sim.remove_analyzer(a)
    sim.run(10)
    assert seen[-1] == 1000
    tip = int(scene.objects[0].particles[-1])
    h = sim.add_trap(tip, sim.state.positions[tip] + [0, 0, 1.0], 0.05)
    z0 = sim.state.positions[tip, 2]
    sim.run(2000)
    assert sim.state.positions[tip, 2] > z0 + 0.05  # pulled towards the target
    sim.remove_trap(h)
    sim.set_force(tip, [0, 0, -1e-5])
    assert sim.forces[tip, 2] == -1e-5
    sim.set_parameter("microtubule", "k_aa", 0.2)
    with pytest.raises(t.ParameterError, match="no tensegrity object named 'x'"):
        sim.set_parameter("x", "k_aa", 0.2)
    with pytest.raises(t.ParameterError, match="not a live parameter"):
        sim.set_parameter("microtubule", "n_sections", 3)
    sim.set_environment(temperature=1e-6)
    assert sim.environment.temperature == 1e-6
    with pytest.raises(t.ParameterError, match="drag"):
        sim.set_environment(drag=2.0)


def test_ctrl_c_stops_a_long_run_between_batches(tmp_path, examples):
    script = tmp_path / "long.py"
    script.write_text(textwrap.dedent(f"""
        import sys, tensegrity as t
        sim = t.Simulation(t.Scene.load({str(examples / "mt_swarm_128.toml")!r}))
        print("running", flush=True)
        try:
            sim.run(10**9)
        except KeyboardInterrupt:
            print("interrupted at", sim.cycle, flush=True)
            sys.exit(3)
    """))
    p = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True,
                         env=os.environ)
    assert p.stdout.readline().strip() == "running"
    import time
    time.sleep(2.0)  # well into the run (the scene is built by then)
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=60)
    assert p.returncode == 3, out
    cycle = int(out.split()[-1])
    assert 0 < cycle < 10**9


def test_scene_builder_matches_the_file(examples):
    b = t.SceneBuilder(units="microtubule")
    b.environment(drag=0.05, temperature=0)
    b.run(cycles=150000)
    b.add_tensegrity("microtubule", t.TensegrityParams(), origin=[0, 0, 0], direction=[1, 0, 0],
                     fix_anchor_sets=[0]).load(end_particles=10, force=[0, 1e-5, 0])
    built = b.build()
    from_file = t.Scene.load(str(examples / "cantilever.toml"))
    assert built.node_count == from_file.node_count
    assert built.spring_count == from_file.spring_count
    assert np.array_equal(built.positions, from_file.positions)
    a, c = t.Simulation(built), t.Simulation(from_file)
    a.run(500), c.run(500)
    assert np.array_equal(a.state.positions, c.state.positions)


def test_scene_errors_name_file_line_and_column(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[environment]\ndrag = 0.05\ndrgg = 1\n")
    with pytest.raises(t.SceneError) as e:
        t.Scene.load(str(bad))
    assert (e.value.file, e.value.line, e.value.column) == (str(bad), 3, 1)
    assert "did you mean 'drag'" in e.value.reason
    assert isinstance(e.value, t.ParameterError) and isinstance(e.value, ValueError)
    with pytest.raises(t.SceneError) as e:
        t.Scene.load(str(tmp_path / "missing.toml"))
    assert "missing.toml" in str(e.value)
    b = t.SceneBuilder()
    b.add_tensegrity("f", k_ap=-1.0)
    with pytest.raises(t.SceneError, match=r"k_ap: must be > 0.*\(in add_tensegrity\('f'\)\)"):
        b.build()
