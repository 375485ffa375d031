"""Tensegrity: interactive simulation of large biomolecules as tensegrity objects.

    import tensegrity
    scene = tensegrity.Scene.load("examples/cantilever.toml")
    sim = tensegrity.Simulation(scene, backend="cpu")
    sim.run(1000)

The parameter classes (Environment, TensegrityParams, ...) are generated from the engine's
parameter tables: the same keys, units, ranges and defaults as the scene files (docs/scenes.md).
The mechanics lab (bend, creep, calibrate, stability, sweep, fit) returns Result objects with the
fields of the command line's --json output. Lengths are in particle diameters, times in cycles,
with SI beside them (docs/python.md).
"""

from . import _core
from ._core import (Atom, Environment, GrabConfig, HandConfig, HapticMapping, LocalSnapshot,
                    Molecule, MoleculeModelParams, NumericalError, ParameterError, ReadOptions,
                    Scene, SceneError, SceneObject, Simulation, SpringCompoundParams, State,
                    TensegrityParams, TrajectoryWriter, Units, backend_unavailable, backends,
                    coarse_grain, gestures, read_molecule, record_gesture, recording_frames,
                    summarise)
from .results import Result
from .scene_builder import ObjectBuilder, SceneBuilder

__version__ = "0.1.0"


def bend(params=None, units="microtubule", method="dynamic", backend="cpu", push=None, pushed=0):
    """The cantilever bend (thesis section 4.5): EI_sim (Eq. 25), EI in N m^2 (Eq. 26), the
    profile x, y against Eq. 28 (y_eq28); method "dynamic" (the thesis's protocol, with creep's
    retardation and relaxation times), "static" (one sparse solve) or "both". ``tsg bend``."""
    return Result(_core.bend(params, units, method, backend, push, pushed))


def creep(params=None, units="microtubule", backend="cpu"):
    """Load, hold, release: Kelvin-Voigt fits of both branches and the series. ``tsg creep``."""
    return Result(_core.creep(params, units, backend))


def calibrate(ei, start=None, units="microtubule", fix_anchor_distance=False, fix_length=False,
              overdamped=False, verify=False, backend="cpu"):
    """Parameters for a flexural rigidity ``ei`` in N m^2 (simulation units with
    units="simulation"), inside the stable, beam-like region; ``verify`` measures them with a
    dynamic bend. ``result.params`` is a TensegrityParams. ``tsg calibrate``."""
    r = _core.calibrate(ei, start, units, fix_anchor_distance, fix_length, overdamped, verify,
                        backend)
    return _with_params(r)


def stability(params=None, k_aa=(0.05, 0.1, 0.2, 0.3, 0.5, 0.8, 1.0, 1.5),
              k_ap=(0.05, 0.1, 0.2, 0.3, 0.5, 0.6, 1.0, 1.5), units="microtubule",
              backend="cpu"):
    """The stability map over k_aa x k_ap (the thesis's Table 12). ``tsg stability``."""
    return Result(_core.stability(params, list(k_aa), list(k_ap), units, backend))


def sweep(defaults=None, units="microtubule"):
    """The thesis's parameter study (Fig. 24) with trend fits and findings. ``tsg sweep``."""
    return Result(_core.sweep(defaults, units))


def fit():
    """Eq. 31's form fitted to the default parameter study. ``tsg fit``."""
    return Result(_core.fit())


def replay_hands(scene, recording, device="", backend="", max_frames=0):
    """A scene touched by recorded hands (a file, or procedural:push|pinch|sweep) to the
    recording's end, driving a haptic device (a serial port, log:FILE.csv, sim, or none): the
    summary of ``tsg haptics replay --json``."""
    return Result(_core.replay_hands(scene, recording, device, backend, max_frames))


def _with_params(doc):
    doc = dict(doc)
    params = TensegrityParams(**doc["params"])
    r = Result(doc)
    object.__setattr__(r, "params", params)
    return r


__all__ = [name for name in dir() if not name.startswith("_")]
