"""The parameter classes are generated from the engine's parameter tables: same keys, defaults,
ranges and units as the scene files."""

import copy

import pytest
import tensegrity as t


def test_defaults_and_keys_are_the_tables():
    p = t.TensegrityParams()
    keys = [f["key"] for f in t.TensegrityParams.fields]
    assert keys[:3] == ["k_pp", "k_aa", "k_ap"]
    assert set(p.to_dict()) == set(keys)
    for f in t.TensegrityParams.fields:
        assert getattr(p, f["key"]) == f["default"]
    assert t.TensegrityParams.table == "object: tensegrity"
    assert t.Environment().drag == 0.05


def test_docstrings_carry_unit_range_and_default():
    doc = t.TensegrityParams.k_ap.__doc__
    assert "force/diameter" in doc and "> 0" in doc and "default 0.1" in doc
    assert "k_ap:" in t.TensegrityParams.__doc__


def test_every_set_is_checked():
    p = t.TensegrityParams()
    with pytest.raises(t.ParameterError, match=r"k_ap must be > 0, got -1"):
        p.k_ap = -1
    assert p.k_ap == 0.1  # nothing changed
    with pytest.raises(t.ParameterError, match="must be a number"):
        p.k_aa = "stiff"
    with pytest.raises(t.ParameterError, match="whole number"):
        p.n_sections = 2.5
    with pytest.raises(t.ParameterError, match="no key 'k_app'"):
        t.TensegrityParams(k_app=1)
    with pytest.raises(t.ParameterError, match="dynamics"):
        t.Environment(dynamics="brownian")
    assert isinstance(t.ParameterError("x"), ValueError)


def test_keywords_copy_equality_and_vectors():
    p = t.TensegrityParams(k_ap=0.3, n_sections=12, twist_brace=True)
    q = copy.copy(p)
    assert q == p and q is not p
    q.k_ap = 0.4
    assert q != p
    env = t.Environment(gravity=[0, -1e-6, 0])
    assert env.gravity == (0.0, -1e-6, 0.0)
    with pytest.raises(t.ParameterError, match="three numbers"):
        env.gravity = [0, 1]
    assert "k_ap = 0.3" in p.toml()
    assert repr(p).startswith("TensegrityParams(k_pp=0.1")
