"""Bench cases of the external sets: one per instance file, with its known value.

Instances are loaded in the worker (``build``), so only paths cross process boundaries.
"""

from __future__ import annotations

import random
from collections.abc import Callable
from functools import partial
from pathlib import Path

from sitetwin.bench.cases import Case, Problem
from sitetwin.bench.external.data import require
from sitetwin.bench.external.fjsp import load_fjs
from sitetwin.bench.external.known import (
    Known,
    read_fjsp_known,
    read_mspsp_known,
    read_psplib_known,
)
from sitetwin.bench.external.mspsp import load_dzn
from sitetwin.bench.external.psplib import load_sm
from sitetwin.domain.models import Project
from sitetwin.errors import InputError
from sitetwin.solver import SolveOptions, Weights

__all__ = [
    "MAKESPAN_ONLY",
    "MSPSP_SETS",
    "external_options",
    "fjsp_cases",
    "mspsp_cases",
    "psplib_cases",
    "select",
]

MAKESPAN_ONLY = Weights(makespan=1.0, sum_end=0.0, team_size=0.0)
"""The sets minimise makespan alone: the objective is then the makespan itself."""
MSPSP_SETS = ("1a", "2a", "2b", "2c")

Loader = Callable[[Path], Project]
_LOADERS: dict[str, Loader] = {"psplib": load_sm, "mspsp": load_dzn, "fjsp": load_fjs}


def external_options(time_limit_s: float, workers: int) -> SolveOptions:
    """One model time unit = one benchmark time unit, makespan only (one solver phase)."""
    return SolveOptions(
        weights=MAKESPAN_ONLY, time_unit_hours=1, time_limit_s=time_limit_s, workers=workers
    )


def build_external(kind: str, path: str, known: Known, _options: SolveOptions) -> Problem:
    """The ``Builder`` of an external case: load the file, attach its known value."""
    return Problem(
        project=_LOADERS[kind](Path(path)),
        known_objective=known.value,
        source=path,
        meta={
            "known_proven": known.proven,
            "known_lower_bound": known.lower_bound,
            "file": Path(path).name,
        },
    )


def _case(kind: str, family: str, name: str, path: Path, known: Known) -> Case:
    return Case(name, family, partial(build_external, kind, str(path), known))


def select(cases: list[Case], sample: int | None, seed: int) -> list[Case]:
    """All cases, or a seeded random ``sample`` of them kept in their original order."""
    if sample is None or sample >= len(cases):
        return cases
    keep = set(random.Random(f"sitetwin-external:{seed}").sample(range(len(cases)), sample))
    return [c for i, c in enumerate(cases) if i in keep]


def psplib_cases(root: Path, names: list[str] | None = None) -> list[Case]:
    """PSPLIB J30 (``psplib_j30/sm/*.sm``) against ``j30_optimum_kobe.csv``."""
    folder = root / "psplib_j30"
    known = read_psplib_known(folder / "j30_optimum_kobe.csv")
    wanted = names if names is not None else sorted(known, key=_psplib_order)
    if missing := [n for n in wanted if n not in known]:
        raise InputError(f"no known optimum for {missing[0]}", field="instances")
    return [
        _case("psplib", "j30", Path(n).stem, require(folder / "sm" / n), known[n]) for n in wanted
    ]


def _psplib_order(name: str) -> tuple[int, int]:
    """j301_1 < j301_2 < ... < j3010_1 (parameter set, then instance)."""
    stem = Path(name).stem.removeprefix("j30")
    group, _, k = stem.partition("_")
    return (int(group), int(k)) if group.isdigit() and k.isdigit() else (0, 0)


def mspsp_cases(root: Path, sets: tuple[str, ...]) -> list[Case]:
    """MSPSP subsets (``set-1a``, ``set-2a``...) against ``mspsp_bks.csv``."""
    folder = root / "mspsp"
    cases = []
    for instance, (subset, known) in read_mspsp_known(folder / "mspsp_bks.csv").items():
        short = subset.removeprefix("set-")
        if short in sets:
            path = require(folder / instance)
            cases.append(_case("mspsp", f"mspsp-{short}", path.stem, path, known))
    return cases


def fjsp_cases(root: Path, names: list[str] | None = None) -> list[Case]:
    """Brandimarte mk01-mk10 against the best known values."""
    folder = root / "fjsp_brandimarte"
    known = read_fjsp_known(folder / "bks_pyjobshop_experiments.csv", folder / "optimum_kobe.csv")
    wanted = names if names is not None else sorted(known)
    if missing := [n for n in wanted if n not in known]:
        raise InputError(f"no best known value for {missing[0]}", field="instances")
    return [
        _case("fjsp", "brandimarte", n.lower(), require(folder / f"{n}.fjs"), known[n])
        for n in wanted
    ]
