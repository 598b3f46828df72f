"""Classic job-shop instances load into the same graph and solve to hand-computed optima."""

from __future__ import annotations

import pytest

from imr.errors import InstanceFormatError
from imr.jobshop import load_jssp, parse_jssp
from imr.solvers import SOLVERS, SolverOptions, SolveStatus, solve

# Two jobs on two machines: J0 = M0(3) then M1(2); J1 = M1(2) then M0(4).
# Best: J0 on M0 in [0,3), J1 on M1 in [0,2); J0 on M1 in [3,5), J1 on M0 in [3,7) -> 7.
TINY = "2 2\n0 3 1 2\n1 2 0 4\n"


def test_tiny_instance_structure() -> None:
    g = parse_jssp(TINY, name="tiny")
    assert [n.id for n in g.nodes] == ["J0.0", "J0.1", "J1.0", "J1.1"]
    assert [(n.machine_1, n.duration) for n in g.nodes] == [
        ("M0", 3),
        ("M1", 2),
        ("M1", 2),
        ("M0", 4),
    ]
    assert {(a.tail, a.head) for a in g.machine_edges} == {("J0.0", "J1.1"), ("J0.1", "J1.0")}
    assert g.robot_edges == ()


@pytest.mark.parametrize("solver", sorted(SOLVERS))
def test_tiny_instance_optimum(solver: str) -> None:
    result = solve(parse_jssp(TINY), solver, SolverOptions(time_limit=5))
    assert result.makespan == 7


def test_cpsat_proves_the_tiny_optimum() -> None:
    result = solve(parse_jssp(TINY), "cpsat", SolverOptions(time_limit=5))
    assert result.status is SolveStatus.OPTIMAL
    assert result.lower_bound == 7


def test_tabs_trailing_spaces_and_comments_are_accepted() -> None:
    g = parse_jssp("# a comment\n2\t2 \n0 3\t1 2  \n1 2 0 4\n")
    assert len(g.nodes) == 4


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "the file is empty"),
        ("2\n0 1\n", "line 1: expected 'n_jobs n_machines' (two positive integers)"),
        ("2 2\n0 3 1 2\n", "header says 2 jobs but 1 job lines follow"),
        ("1 2\n0 3 1\n", "line 2: expected pairs of 'machine time'"),
        ("1 2\n0 3 5 2\n", "line 2: machine 5 is not in 0..1"),
        ("1 2\n0 x 1 2\n", "line 2: 'x' is not an integer"),
        ("1 2\n0 0 1 2\n", "line 2: processing time 0 must be >= 1"),
        ("1 2\n0 1_0 1 2\n", "line 2: '1_0' is not an integer"),
    ],
)
def test_malformed_instances_name_the_line(text: str, message: str) -> None:
    with pytest.raises(InstanceFormatError) as info:
        parse_jssp(text, source="bad.txt")
    assert [str(p) for p in info.value.problems] == [message]


def test_missing_file_is_a_clear_error(tmp_path) -> None:
    with pytest.raises(InstanceFormatError, match="cannot read file"):
        load_jssp(tmp_path / "nope.txt")
