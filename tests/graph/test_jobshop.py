"""Classic job-shop instances load into the same graph and solve to hand-computed optima."""

from __future__ import annotations

import pytest

from imr.errors import InstanceFormatError
from imr.graph.jobshop import load_fjsp, load_jssp, parse_fjsp, parse_jssp
from imr.solvers import SOLVERS, SolverOptions, SolveStatus, solve
from tests.conftest import ROOT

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
        ("1 2\n0 0 1 2\n", "line 2: processing time 0 must be 1 to 1000000000"),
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


# Flexible job shop (Brandimarte .fjs format, machines 1-based).
# J0 = (M1 3 | M2 5) then (M2 2); J1 = (M2 1 | M1 4). Header average is a float.
FLEX = "2\t2  1.5\n2  2 1 3 2 5\t1 2 2 \n1 2 2 1 1 4\n"

# Three one-operation jobs, each 2 on M1 or (5, 5, 3) on M2. All on M1 take 6. Two or
# more on M2 take >= 8. One on M2 leaves two on M1 (4): J2 there gives max(4, 3) = 4, J0
# or J1 there gives 5. So the optimum is 4, reached only with J2 on M2, though every
# job is quickest on M1.
FLEX_OPT = "3 2 2\n1 2 1 2 2 5\n1 2 1 2 2 5\n1 2 1 2 2 3\n"


def test_fjsp_instance_structure() -> None:
    g = parse_fjsp(FLEX, name="flex")
    assert [n.id for n in g.nodes] == ["J0.0", "J0.1", "J1.0"]
    assert [n.index for n in g.nodes] == [0, 1, 2]
    assert [n.workpiece for n in g.nodes] == ["J0", "J0", "J1"]
    assert [n.candidates for n in g.nodes] == [("M1", "M2"), ("M2",), ("M2", "M1")]
    assert [n.durations for n in g.nodes] == [
        (("M1", 3), ("M2", 5)),
        (("M2", 2),),
        (("M2", 1), ("M1", 4)),
    ]
    assert [n.duration for n in g.nodes] == [3, 2, 1]
    assert g.nodes[0].duration_on("M2") == 5
    assert all(n.robot is None and n.type == "process" for n in g.nodes)
    assert {n.machine_1 for n in g.nodes} == {"shop"}
    assert g.resources.exclusive_machines == frozenset()
    assert g.machine_edges == () and g.robot_edges == ()
    assert {(a.tail, a.head) for a in g.conjunctive} == {
        ("S", "J0.0"),
        ("J0.0", "J0.1"),
        ("J0.1", "T"),
        ("S", "J1.0"),
        ("J1.0", "T"),
    }
    assert g.flexible and g.name == "flex"


@pytest.mark.parametrize("solver", sorted(SOLVERS))
def test_fjsp_schedules_pass_the_checker(solver: str) -> None:
    g = parse_fjsp(FLEX_OPT)
    result = solve(g, solver, SolverOptions(time_limit=5))  # solve() runs the checker
    assert result.schedule is not None
    for slot in result.schedule.slots:
        node = g.by_id[slot.op]
        assert slot.robot in node.candidates
        assert slot.end - slot.start == node.duration_on(slot.robot)
    assert result.makespan is not None and result.makespan >= 4


def test_cpsat_proves_the_fjsp_optimum() -> None:
    g = parse_fjsp(FLEX_OPT)
    result = solve(g, "cpsat", SolverOptions(time_limit=5))
    assert result.status is SolveStatus.OPTIMAL
    assert result.makespan == 4
    assert result.lower_bound == 4
    assert result.schedule is not None
    assert result.schedule.allocation == {"J0.0": "M1", "J1.0": "M1", "J2.0": "M2"}


def test_cpsat_fjsp_chain_optimum() -> None:
    # J0.0 on M1 [0,3), J0.1 on M2 [3,5), J1.0 on M2 [0,1): 5 = J0's shortest chain.
    result = solve(parse_fjsp(FLEX), "cpsat", SolverOptions(time_limit=5))
    assert result.status is SolveStatus.OPTIMAL
    assert result.makespan == 5


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "the file is empty"),
        ("# only a comment\n", "the file is empty"),
        (
            "2\n1 1 1 3\n",
            "line 1: expected 'n_jobs n_machines [avg_machines_per_operation]' (two positive "
            "integers, then an optional number)",
        ),
        (
            "1 2 x\n1 1 1 3\n",
            "line 1: expected 'n_jobs n_machines [avg_machines_per_operation]' (two positive "
            "integers, then an optional number)",
        ),
        ("2 2 1\n1 1 1 3\n", "header says 2 jobs but 1 job lines follow"),
        ("1 2 1\n2 1 1 3\n", "line 2: the job has 2 operations but the line ends after 1"),
        (
            "1 2 1\n1 2 1 3 2\n",
            "line 2: operation 1 lists 2 machines but the line ends before their times",
        ),
        ("1 2 1\n1 1 3 3\n", "line 2: operation 1: machine 3 is not in 1..2"),
        ("1 2 1\n1 1 0 3\n", "line 2: operation 1: machine 0 is not in 1..2"),
        ("1 2 1\n1 2 1 3 1 4\n", "line 2: operation 1 lists machine 1 twice"),
        ("1 2 1\n1 1 1 0\n", "line 2: operation 1: processing time 0 must be >= 1"),
        ("1 2 1\n1 0\n", "line 2: operation 1 has 0 machines; it needs at least 1"),
        ("1 2 1\n0\n", "line 2: number of operations 0 must be >= 1"),
        ("1 2 1\n1 1 1 3 7\n", "line 2: 1 numbers left after the last operation"),
        ("1 2 1\n1 1 1 3.5\n", "line 2: '3.5' is not an integer"),
        ("2 2 1\n1 1 1 3\n\n# c\n1 1 9 3\n", "line 5: operation 1: machine 9 is not in 1..2"),
    ],
)
def test_malformed_fjsp_instances_name_the_line(text: str, message: str) -> None:
    with pytest.raises(InstanceFormatError) as info:
        parse_fjsp(text, source="bad.fjs")
    assert [str(p) for p in info.value.problems] == [message]


def test_fjsp_problems_of_several_jobs_are_all_reported() -> None:
    with pytest.raises(InstanceFormatError) as info:
        parse_fjsp("2 2 1\n1 1 5 3\n1 1 1 0\n", source="bad.fjs")
    assert [str(p) for p in info.value.problems] == [
        "line 2: operation 1: machine 5 is not in 1..2",
        "line 3: operation 1: processing time 0 must be >= 1",
    ]
    assert str(info.value).startswith("bad.fjs: invalid job-shop instance (2 problems)")


def test_fjsp_missing_or_binary_file_is_a_clear_error(tmp_path) -> None:
    with pytest.raises(InstanceFormatError, match="cannot read file"):
        load_fjsp(tmp_path / "nope.txt")
    binary = tmp_path / "bin.fjs"
    binary.write_bytes(b"\xff\xfe\x00")
    with pytest.raises(InstanceFormatError, match="not UTF-8"):
        load_fjsp(binary)


def test_carried_fjsp_instances_all_parse() -> None:
    data = ROOT / "benchmarks" / "data" / "fjsp"
    files = sorted(data.glob("*.txt"))
    assert len(files) == 39
    graphs = {f.stem: load_fjsp(f) for f in files}
    mk01 = graphs["mk01"]
    assert len(mk01.nodes) == 55
    assert len({n.workpiece for n in mk01.nodes}) == 10
    assert sorted(mk01.robots, key=lambda r: int(r[1:])) == [f"M{k}" for k in range(1, 7)]
    assert len(graphs["mk10"].nodes) == 240
