"""A miniature benchmark tree in the layout of ``../shared/benchmarks``, with our own instances.

The real sets are read in place and never copied into the repository, and a clean clone has
no ``../shared``: tests run the loaders and bench commands on these tiny instances, whose
optima are small enough to check by hand (see each docstring).
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["FJSP_OPTIMUM", "MSPSP_OPTIMUM", "PSPLIB_OPTIMUM", "write_mini_benchmarks"]

PSPLIB_OPTIMUM = 11
"""j30tiny_1: jobs 2 (3 h, R1x2), 3 (2 h, R1+R2), 4 (2 h, R2x2, after 2), 5 (4 h, R1x2+R2,
after 3), capacities R1 = R2 = 2. Jobs 2, 3, 5 pairwise exceed R1 and 4 exceeds R2 with 3 and
5, so every order needs 11 h (e.g. 3 [0,2), 5 [2,6), 2 [6,9), 4 [9,11))."""

MSPSP_OPTIMUM = 5
"""tiny_00: W1 {s1, s2}, W2 {s1}, W3 {s2}; A2 3 h needs s1 + s2, A3 2 h needs s1 x2 (W1 and
W2), A4 2 h needs s2 after A2. A2 on W2 + W3 at 0, A3 on W1 + W2 at 3, A4 on W3 at 3: 5 h,
the length of the chain A2 -> A4."""

FJSP_OPTIMUM = 7
"""Mk01 (ours, not Brandimarte's): J1 = op (M1: 3 | M2: 5) then op (M2: 4); J2 = op (M1: 2 |
M2: 2). J1 on M1 then M2 takes 7 h, J2 fits on M2 before; 3 + 4 is also the chain bound."""

_SM = """\
************************************************************************
file with basedata            : tiny.bas
initial value random generator: 1
************************************************************************
projects                      :  1
jobs (incl. supersource/sink ):  6
horizon                       :  20
RESOURCES
  - renewable                 :  2   R
  - nonrenewable              :  0   N
  - doubly constrained        :  0   D
************************************************************************
PROJECT INFORMATION:
pronr.  #jobs rel.date duedate tardcost  MPM-Time
    1      4      0       10        1       10
************************************************************************
PRECEDENCE RELATIONS:
jobnr.    #modes  #successors   successors
   1        1          2           2   3
   2        1          1           4
   3        1          1           5
   4        1          1           6
   5        1          1           6
   6        1          0
************************************************************************
REQUESTS/DURATIONS:
jobnr. mode duration  R 1  R 2
------------------------------------------------------------------------
  1      1     0       0    0
  2      1     3       2    0
  3      1     2       1    1
  4      1     2       0    2
  5      1     4       2    1
  6      1     0       0    0
************************************************************************
RESOURCEAVAILABILITIES:
  R 1  R 2
    2    2
************************************************************************
"""

_DZN = """\
% a tiny MSPSP instance written for sitetwin's tests
mint = 5;
nActs = 5;
dur = [0,3,2,2,0];
nSkills = 2;
sreq = [| 0,0,
\t| 1,1,
\t| 2,0,
\t| 0,1,
\t| 0,0, |];
nResources = 3;
mastery = [| true,true,
\t| true,false,
\t| false,true, |];
nPrecs = 5;
pred = [1,1,2,3,4];
succ = [2,3,4,5,5];
"""

_FJS = "2 2 1.5\n2 2 1 3 2 5 1 2 4\n1 2 1 2 2 2\n"


def write_mini_benchmarks(root: Path) -> Path:
    """Write the tree under ``root`` and return it (pass it as ``--data``)."""
    psplib = root / "psplib_j30"
    (psplib / "sm").mkdir(parents=True)
    (psplib / "sm" / "j30tiny_1.sm").write_text(_SM)
    (psplib / "j30_optimum_kobe.csv").write_text(
        f"problem,optimum\nj30tiny_1.sm,{PSPLIB_OPTIMUM}\n"
    )
    subset = root / "mspsp" / "instances" / "set-1" / "set-1a"
    subset.mkdir(parents=True)
    (subset / "tiny_00.dzn").write_text(_DZN)
    (root / "mspsp" / "mspsp_bks.csv").write_text(
        "instance,subset,optimal,LB,makespan,runtime_s\n"
        f"instances/set-1/set-1a/tiny_00.dzn,set-1a,1,{MSPSP_OPTIMUM},{MSPSP_OPTIMUM},0.01\n"
    )
    fjsp = root / "fjsp_brandimarte"
    fjsp.mkdir()
    (fjsp / "Mk01.fjs").write_text(_FJS)
    (fjsp / "optimum_kobe.csv").write_text(f"problem, optimum\nMk01.fjs, {FJSP_OPTIMUM}\n")
    (fjsp / "bks_pyjobshop_experiments.csv").write_text(f"instance,bks\n1,{FJSP_OPTIMUM}\n")
    return root
