"""Finite-element solutions kept on disk (`mechanics.kept`): read back bit for bit, solved
again when the solver changes or the file is damaged, and never in the way of a solve."""

from __future__ import annotations

import math

import numpy as np
import pytest

from endmill_gui.mechanics import kept, torsion
from endmill_gui.model import ToolDesign


class Solver:
    """A solve that counts its calls and returns values JSON must carry exactly."""

    def __init__(self):
        self.calls = 0

    def __call__(self) -> list[float]:
        self.calls += 1
        return [math.pi / 7, 1e-300, math.nan, -0.0]


def same(a: list[float], b: list[float]) -> bool:
    return np.array_equal(np.array(a), np.array(b), equal_nan=True) and all(
        math.copysign(1, x) == math.copysign(1, y) for x, y in zip(a, b, strict=True)
    )


@pytest.fixture
def folder(tmp_path, monkeypatch):
    monkeypatch.setenv(kept.FOLDER_ENV, str(tmp_path / "solutions"))
    return tmp_path / "solutions"


def test_a_kept_solution_is_read_back_bit_for_bit_without_solving(folder):
    solve = Solver()
    first = kept.solution(b"shape", "solver", solve)
    again = kept.solution(b"shape", "solver", solve)
    assert solve.calls == 1
    assert same(again, first)
    assert same(first, Solver()())
    assert len(list(folder.glob("*.json"))) == 1


def test_another_input_or_solver_is_solved_again(folder):
    solve = Solver()
    kept.solution(b"shape", "solver", solve)
    kept.solution(b"other shape", "solver", solve)
    kept.solution(b"shape", "changed solver", solve)
    assert solve.calls == 3


@pytest.mark.parametrize("text", ["", "[0.5, ", '{"j": 1.0}', "[1, 2]", "\xff"])
def test_a_damaged_file_is_solved_again_and_rewritten(folder, text):
    solve = Solver()
    kept.solution(b"shape", "solver", solve)
    (path,) = folder.glob("*.json")
    path.write_text(text, encoding="latin-1")
    assert same(kept.solution(b"shape", "solver", solve), Solver()())
    assert solve.calls == 2
    assert same(kept.solution(b"shape", "solver", solve), Solver()())
    assert solve.calls == 2  # rewritten


def test_a_folder_that_cannot_be_written_only_costs_the_solve(tmp_path, monkeypatch):
    (tmp_path / "a file").write_text("")
    monkeypatch.setenv(kept.FOLDER_ENV, str(tmp_path / "a file" / "solutions"))
    solve = Solver()
    assert same(kept.solution(b"shape", "solver", solve), Solver()())
    assert same(kept.solution(b"shape", "solver", solve), Solver()())
    assert solve.calls == 2


def test_an_empty_folder_setting_keeps_nothing(tmp_path, monkeypatch):
    monkeypatch.setenv(kept.FOLDER_ENV, "")
    monkeypatch.chdir(tmp_path)
    solve = Solver()
    kept.solution(b"shape", "solver", solve)
    kept.solution(b"shape", "solver", solve)
    assert solve.calls == 2
    assert kept.folder() is None
    assert not list(tmp_path.iterdir())


def test_the_default_folder_is_the_users_cache(monkeypatch):
    import platformdirs

    monkeypatch.delenv(kept.FOLDER_ENV, raising=False)
    assert kept.folder() == (
        platformdirs.user_cache_path("endmill-studio") / "torsion"
    )  # fmt: skip


def test_a_process_that_finds_the_necks_solutions_solves_nothing(folder, monkeypatch):
    """A later process (here: the memory caches emptied) takes every shape of a design's
    torsion from the folder: the same numbers, no finite element run."""
    monkeypatch.setattr(torsion, "NECK_DEPTHS", (0.5,))  # one neck shape: two solves in all
    d = ToolDesign.preset("thesis-table-2.1").with_changes(rake_angle=7.25)  # shapes of its own
    first = torsion.neck_torsion(d), torsion.reference_torsion(d)
    assert len(list(folder.glob("*.json"))) == 2
    torsion._unit_torsion.cache_clear()
    torsion._unit_neck_torsion.cache_clear()

    def no_solve(*_args, **_kwargs):
        raise AssertionError("a kept shape was solved again")

    monkeypatch.setattr(torsion, "torsion", no_solve)
    again = torsion.neck_torsion(d), torsion.reference_torsion(d)
    for a, b in zip(first[0], again[0], strict=True):
        np.testing.assert_array_equal(a, b)
    assert again[1] == first[1]
