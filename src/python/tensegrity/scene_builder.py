"""Building a scene in Python: the same tables and keys as a scene file (docs/scenes.md),
written as TOML and read by the engine's scene reader, so that every key is checked in one place
(with its range, unit and did-you-mean) and a built scene is the file's scene exactly."""

import math

from . import _core


class ObjectBuilder:
    """One ``[[object]]``: its keys, and its ``[object.load]`` and ``[[object.shape]]`` tables."""

    def __init__(self, table, call):
        self._table = table
        self._call = call

    def load(self, **keys):
        """``[object.load]``: a constant force on the end particles (end_particles, force)."""
        self._table["load"] = dict(keys)
        return self

    def shape(self, name, **keys):
        """``[[object.shape]]``: a named shape (name, path, smooth) the object can take."""
        self._table.setdefault("shape", []).append({"name": name, **keys})
        return self


class SceneBuilder:
    """A scene built in Python::

        b = tensegrity.SceneBuilder(units="microtubule")
        b.environment(drag=0.05, temperature=0)
        b.add_tensegrity("microtubule", tensegrity.TensegrityParams(k_ap=0.2),
                         fix_anchor_sets=[0]).load(end_particles=10, force=[0, 1e-5, 0])
        scene = b.build()

    Parameter objects (``TensegrityParams``, ``Environment``, ...) and keywords mix: keywords
    win. ``toml()`` is the scene file it stands for.
    """

    def __init__(self, units="microtubule", name="<python scene>"):
        self._name = name
        self._tables = {}
        self._objects = []   # (table, call)
        self._arrays = {"joint": [], "trap": [], "trigger": []}
        if isinstance(units, str):
            self._tables["units"] = {"preset": units}
        else:
            self._tables["units"] = _keys(units, {})

    def environment(self, env=None, **keys):
        """``[environment]``: an Environment and/or its keys."""
        self._tables["environment"] = _keys(env, keys)
        return self

    def run(self, **keys):
        """``[run]``: cycles, backend, threads."""
        self._tables["run"] = dict(keys)
        return self

    def output(self, **keys):
        """``[output]``: trajectory, trajectory_every, observables, observables_every."""
        self._tables["output"] = dict(keys)
        return self

    def add_object(self, type, name, params=None, **keys):
        """An ``[[object]]`` of any type (``tensegrity.object_types()`` lists them)."""
        table = {"name": name, "type": type, **_keys(params, keys)}
        call = f"add_{type}({name!r})"
        self._objects.append((table, call))
        return ObjectBuilder(table, call)

    def add_tensegrity(self, name, params=None, **keys):
        """A tensegrity filament: TensegrityParams and/or keys, placement (origin, direction,
        path, lattice, random box), clamps (fix_anchor_sets, fix_particles)."""
        return self.add_object("tensegrity", name, params, **keys)

    def add_spring_compound(self, name, params=None, **keys):
        return self.add_object("spring_compound", name, params, **keys)

    def add_molecule(self, name, params=None, **keys):
        """A molecule from a PDB / mmCIF file (file = ...; MoleculeModelParams and/or keys)."""
        return self.add_object("molecule", name, params, **keys)

    def add_joint(self, **keys):
        """``[[joint]]``: type (hinge, rotational, ball_and_socket), a, b, ..."""
        self._arrays["joint"].append(dict(keys))
        return self

    def add_trap(self, **keys):
        """``[[trap]]``: object, particle, offset, stiffness, release."""
        self._arrays["trap"].append(dict(keys))
        return self

    def add_trigger(self, **keys):
        """``[[trigger]]``: at cycle, object takes shape."""
        self._arrays["trigger"].append(dict(keys))
        return self

    def hands(self, hand=None, grab=None, haptics=None, **keys):
        """``[hands]`` (frame_rate, cycles_per_frame and HandConfig's keys), ``[hands.grab]``
        (GrabConfig) and ``[haptics]`` (HapticMapping)."""
        table = _keys(hand, keys)
        if grab is not None:
            table["grab"] = _keys(grab, {})
        self._tables["hands"] = table
        if haptics is not None:
            self._tables["haptics"] = _keys(haptics, {})
        return self

    def toml(self):
        """The scene file this builder stands for."""
        lines = []
        for name, table in self._tables.items():
            _table(lines, name, table, False)
        self._lines = []
        for table, call in self._objects:
            first = len(lines) + 2
            _table(lines, "object", table, True)
            self._lines.append((first, len(lines), call))
        for name, tables in self._arrays.items():
            for table in tables:
                _table(lines, name, table, True)
        return "\n".join(lines) + "\n"

    def build(self):
        """The Scene (calibrations and molecules read here). A SceneError names the builder
        call whose key is wrong, beside the line of toml()."""
        text = self.toml()
        try:
            return _core.Scene.parse(text, self._name)
        except _core.SceneError as e:
            where = [call for first, last, call in self._lines if first <= e.line <= last]
            if not where:
                raise
            error = _core.SceneError(f"{e} (in {where[0]})")
            for key in ("file", "line", "column", "reason"):
                setattr(error, key, getattr(e, key))
            raise error from None


def _keys(params, keys):
    out = {} if params is None else dict(params.to_dict())
    out.update(keys)
    return out


def _table(lines, name, table, array):
    scalars = {k: v for k, v in table.items() if not _is_table(v)}
    lines.append(f"[[{name}]]" if array else f"[{name}]")
    for key, value in scalars.items():
        lines.append(f"{key} = {_value(value)}")
    for key, value in table.items():
        if isinstance(value, dict):
            _table(lines, f"{name}.{key}", value, False)
        elif _is_table(value):
            for t in value:
                _table(lines, f"{name}.{key}", t, True)
    lines.append("")


def _is_table(value):
    return isinstance(value, dict) or (
        isinstance(value, list) and value and all(isinstance(v, dict) for v in value))


def _value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'
    if hasattr(v, "tolist"):  # numpy arrays and scalars
        return _value(v.tolist())
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    raise TypeError(f"a scene value must be a number, string, bool or list, got {v!r}")
