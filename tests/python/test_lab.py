"""The mechanics lab from Python gives the command line's documents: the same fields and the
same numbers."""

import json
import subprocess

import pytest
import tensegrity as t


def cli_json(tsg_binary, *args):
    out = subprocess.run([tsg_binary, *args, "--json", "-"], check=True, capture_output=True,
                         text=True)
    return json.loads(out.stdout)


def test_bend_is_the_command_lines(tsg_binary, examples):
    """Same EI to 1e-12 relative (the same code on the same inputs: any difference would be a
    second path), and the same fields."""
    p = t.TensegrityParams(k_ap=0.2, n_sections=6)
    mine = t.bend(p, method="both")
    cli = cli_json(tsg_binary, "bend", "--k-ap", "0.2", "--n-sections", "6", "--method", "both")
    assert set(mine.keys()) == set(cli)
    for method in ("static", "dynamic"):
        assert mine[method].ei_sim == pytest.approx(cli[method]["ei_sim"], rel=1e-12)
        assert mine[method].ei_si == pytest.approx(cli[method]["ei_si"], rel=1e-12)
    assert mine.dynamic.cycles == cli["dynamic"]["cycles"]
    assert mine.ei_sim == mine.dynamic.ei_sim  # the headline is the dynamic one
    # Eq. 26: EI = EI_sim m d^3 / t^2 in the microtubule units.
    mt = t.Scene.load(str(examples / "cantilever.toml")).units
    assert mt.name == "microtubule"
    assert mine.ei_si == pytest.approx(
        mine.ei_sim * mt.mass_kg * mt.diameter_m**3 / mt.cycle_s**2, rel=1e-12)
    # The static profile follows Eq. 28 within the bend's own measure.
    assert len(mine.static.x) == len(mine.static.y) == len(mine.static.y_eq28)
    assert mine.static.profile_max_error < 0.05


def test_calibrate_to_a_microtubule(tsg_binary):
    r = t.calibrate(2.2e-23)
    cli = cli_json(tsg_binary, "calibrate", "--ei", "2.2e-23")
    assert r.ei_measured == pytest.approx(2.2e-23, rel=0.005)  # the calibration's tolerance
    assert r.ei_measured == pytest.approx(cli["ei_measured"], rel=1e-12)
    assert isinstance(r.params, t.TensegrityParams)
    assert r.params.to_dict() == cli["params"]
    # The parameters it found give that EI when bent statically.
    assert t.bend(r.params, method="static").ei_si == pytest.approx(2.2e-23, rel=0.005)


def test_stability_sweep_and_creep_have_the_cli_fields(tsg_binary):
    m = t.stability(k_aa=[0.1], k_ap=[0.1, 1.5])
    assert [c.observed for c in map(t.Result, m["cells"])] == ["stable", "break"]
    cli = cli_json(tsg_binary, "stability", "--kaa-values", "0.1", "--kap-values", "0.1,1.5")
    assert m.to_dict()["cells"] == cli["cells"]
    c = t.creep(t.TensegrityParams(n_sections=4))
    assert c.r2_load > 0.9 and c.tau_load_s == pytest.approx(c.tau_load * 4e-6 / 90, rel=1e-9)


def test_bad_arguments_are_parameter_errors():
    with pytest.raises(t.ParameterError, match="method"):
        t.bend(method="sideways")
    with pytest.raises(t.ParameterError, match="backend"):
        t.bend(backend="abacus")
    with pytest.raises(t.ParameterError, match="units"):
        t.bend(units="furlongs")


def test_molecules(fixtures):
    m = t.read_molecule(str(fixtures / "tubulin_fragment.pdb"))
    s = t.summarise(m)
    assert s["atoms"] == len(m) == m.positions.shape[0]
    assert s["b_min"] <= float(m.b_factors.min()) + 1e-9
    c = t.coarse_grain(m, t.MoleculeModelParams(grains=4))
    assert len(c["grains"]) == 4
    assert sum(g["atoms"] for g in c["grains"]) == len(m)
    assert set(c["grain_of_atom"].tolist()) == {0, 1, 2, 3}
    with pytest.raises(t.ParameterError, match="nothing.pdb"):
        t.read_molecule("nothing.pdb")


def test_hands_replay_is_the_command_lines(examples, tsg_binary, tmp_path):
    scene = t.Scene.load(str(examples / "hands_push.toml"))
    mine = t.replay_hands(scene, "procedural:push", max_frames=60)
    cli = cli_json(tsg_binary, "haptics", "replay", "procedural:push",
                   str(examples / "hands_push.toml"), "--frames", "60")
    assert mine.frames == cli["frames"] == 60
    assert mine.to_dict()["hands"] == cli["hands"]
    assert mine.events == cli["events"]
    rec = tmp_path / "push.hands"
    t.record_gesture("push", str(rec))
    frames = t.recording_frames(str(rec))
    assert len(frames) > 10 and len(frames[0]["joints"]) == 26
