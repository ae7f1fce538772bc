"""The materials library: cited coefficients and the orthogonal-to-oblique transformation."""

from __future__ import annotations

import json
import math

import pytest

from endmill_gui.mechanics import OperationError, materials


def test_ti6al4v_oblique_coefficients_match_the_issue():
    """αn = 12°, i = 30°, h = 0.05 mm: K_tc ≈ 1510, K_rc ≈ 215, K_ac ≈ 515 N/mm²."""
    k = materials.get("Ti-6Al-4V").coefficients(math.radians(12), math.radians(30), 0.05)
    assert k.k_tc == pytest.approx(1510, abs=1.0)
    assert k.k_rc == pytest.approx(215, abs=1.0)
    assert k.k_ac == pytest.approx(515, abs=1.0)
    assert (k.k_te, k.k_re, k.k_ae) == (24.0, 43.0, 0.0)


def test_zero_inclination_is_merchants_orthogonal_cut():
    """i = 0: K_tc = τ cos(β−α) / (sin φ cos(φ+β−α)), K_rc = τ sin(β−α) / (...), K_ac = 0."""
    alpha, h = math.radians(8.0), 0.08
    k = materials.get("Ti-6Al-4V").coefficients(alpha, 0.0, h)
    a_deg = 8.0
    beta = math.radians(19.1 + 0.29 * a_deg)
    rc = (1.755 - 0.028 * a_deg) * h ** (0.331 - 0.0082 * a_deg)
    phi = math.atan(rc * math.cos(alpha) / (1 - rc * math.sin(alpha)))
    denominator = math.sin(phi) * math.cos(phi + beta - alpha)
    assert k.k_tc == pytest.approx(613 * math.cos(beta - alpha) / denominator, rel=1e-12)
    assert k.k_rc == pytest.approx(613 * math.sin(beta - alpha) / denominator, rel=1e-12)
    assert k.k_ac == pytest.approx(0.0, abs=1e-9)


def test_al7075_direct_coefficients_as_published():
    k = materials.get("Al7075-T6").coefficients(0.3, 0.5, 0.1)
    assert tuple(k) == (767.0, 168.8, 222.0, 27.7, 26.6, 0.7)


def test_every_built_in_material_cites_a_source():
    for name in materials.names():
        assert len(materials.get(name).source) > 40


def test_unknown_material_names_the_field():
    with pytest.raises(OperationError, match="Unobtainium") as info:
        materials.get("Unobtainium")
    assert info.value.fields == ("material",)


@pytest.fixture(autouse=True)
def _own_library(monkeypatch):
    """Materials added by a test are gone after it."""
    monkeypatch.setattr(materials, "_LIBRARY", dict(materials._LIBRARY))


def _write(path, entries):
    path.write_text(json.dumps({"schema": materials.SCHEMA, "version": 1, "materials": entries}))
    return path


def test_a_users_file_adds_materials(tmp_path):
    entry = {
        "model": "direct",
        "cutting": {"K_tc": 2000.0, "K_rc": 800.0, "K_ac": 300.0},
        "edge": {"K_te": 30.0, "K_re": 40.0, "K_ae": 1.0},
        "source": "test data, not a real steel",
    }
    names = materials.add_file(_write(tmp_path / "mine.json", {"Test steel": entry}))
    assert names == ("Test steel",)
    assert materials.get("Test steel").coefficients(0.1, 0.5, 0.05).k_tc == 2000.0


@pytest.mark.parametrize(
    ("entry", "message"),
    [
        ({"model": "direct", "cutting": {"K_tc": 1, "K_rc": 1, "K_ac": 1},
          "edge": {"K_te": 1, "K_re": 1, "K_ae": 1}}, "source"),
        ({"model": "guess", "source": "x"}, "model"),
        ({"model": "direct", "source": "x", "cutting": {"K_tc": 1, "K_rc": "a", "K_ac": 1},
          "edge": {"K_te": 1, "K_re": 1, "K_ae": 1}}, "K_rc"),
        ({"model": "orthogonal", "source": "x", "shear_stress": 600, "friction_angle": [1],
          "chip_ratio": [1, 0, 0, 0], "edge": {"K_te": 1, "K_re": 1, "K_ae": 1}},
         "friction_angle"),
    ],
)  # fmt: skip
def test_a_damaged_materials_file_is_refused(tmp_path, entry, message):
    with pytest.raises(OperationError, match=message):
        materials.add_file(_write(tmp_path / "bad.json", {"Bad": entry}))
    with pytest.raises(OperationError):
        materials.get("Bad")


def test_not_a_materials_file(tmp_path):
    path = tmp_path / "x.json"
    path.write_text("{not json")
    with pytest.raises(OperationError, match="cannot read"):
        materials.read(path)
