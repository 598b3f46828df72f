"""Light commands import what they use: `imr validate`, `imr schema` and `imr examples`
never load the solver, the LLM client, the plotting library or the bench (import-time
checks in a fresh interpreter, not timings; the timings are benchmarks/startup_bench.py)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import ROOT

SCENE = ROOT / "src" / "imr" / "examples" / "polishing" / "scene.json"
HEAVY = ("ortools", "openai", "matplotlib", "imr.bench", "imr.pipeline", "imr.solvers", "imr.llm")

PROBE = """
import json, sys
sys.argv = ["imr", *json.loads(sys.argv[1])]
from imr.cli import main
try:
    main()
except SystemExit:
    pass
print(json.dumps(sorted({m.split(".")[0] if not m.startswith("imr") else ".".join(m.split(".")[:2])
                         for m in sys.modules})))
"""


def _modules(*args: str) -> set[str]:
    out = subprocess.run(
        [sys.executable, "-c", PROBE, json.dumps(list(args))],
        check=True, capture_output=True, text=True,
    )  # fmt: skip
    return set(json.loads(out.stdout.strip().splitlines()[-1]))


@pytest.mark.parametrize(
    "args",
    [("validate", str(SCENE)), ("schema", "scene"), ("examples",), ("validate", "--help")],
    ids=lambda a: " ".join(a)[:30],
)
def test_a_light_command_imports_no_heavy_module(args: tuple[str, ...]) -> None:
    loaded = _modules(*args)
    assert not loaded & set(HEAVY), sorted(loaded & set(HEAVY))


def test_the_probe_sees_heavy_modules_where_they_are_used() -> None:
    """The check above could pass by looking wrongly: a command that schedules loads them."""
    loaded = _modules("schedule", "--example", "polishing", "--solver", "cpsat")
    assert {"ortools", "imr.solvers"} <= loaded


def test_every_command_is_registered_for_the_library_and_the_tests() -> None:
    from imr.cli import COMMAND_MODULES, app

    names = {c.name or c.callback.__name__ for c in app.registered_commands if c.callback}
    assert {"validate", "schema", "run", "schedule"} <= names
    assert len(COMMAND_MODULES) == len(set(COMMAND_MODULES))


def test_the_top_level_help_loads_no_command_module() -> None:
    for args in ((), ("--help",)):
        loaded = _modules(*args)
        unwanted = {*HEAVY, "pydantic", "typer", "rich", "imr.errors"}
        assert not loaded & unwanted, sorted(loaded & unwanted)


def test_the_plain_help_lists_every_command_with_its_summary() -> None:
    from imr.cli import COMMANDS, TITLE, index_text

    text = index_text()
    assert TITLE in text
    for name, entry in COMMANDS.items():
        assert any(line.split() == [name, *entry.summary.split()] for line in text.splitlines())


def test_the_help_index_reads_as_the_registered_commands() -> None:
    """`imr --help` is drawn from the index: it must say what the real commands say."""
    from typer.testing import CliRunner

    from imr.cli import app, index_app

    runner = CliRunner()
    env = {"COLUMNS": "120", "TERM": "dumb"}
    fast = runner.invoke(index_app(), ["--help"], env=env)
    full = runner.invoke(app, ["--help"], env=env)
    assert fast.exit_code == full.exit_code == 0
    assert fast.output == full.output
    assert "schedule" in fast.output and "bench" in fast.output


def test_every_command_is_in_the_index_with_its_module() -> None:
    from imr.cli import COMMANDS, app

    for command in app.registered_commands:
        name = command.name or command.callback.__name__
        module = command.callback.__module__.removeprefix("imr.cli.")
        assert name in COMMANDS and module in COMMANDS[name].modules, name
    groups = {g.name for g in app.registered_groups}
    for group in app.registered_groups:
        entry = COMMANDS[group.name or ""]
        for sub in group.typer_instance.registered_commands:
            assert sub.callback.__module__.removeprefix("imr.cli.") in entry.modules
    assert groups == {name for name, entry in COMMANDS.items() if entry.group}
    assert len(COMMANDS) == len(app.registered_commands) + len(groups)


def test_each_command_loaded_alone_is_still_a_command_of_imr() -> None:
    """`main()` registers only the given command's modules; with one command registered,
    typer would take the command's name for its first argument. Every command's help must
    still read `Usage: imr NAME`."""
    from imr.cli import COMMANDS

    code = "import sys; from imr.cli import main; sys.argv = ['imr', {!r}, '--help']; main()"
    env = {"COLUMNS": "120", "PATH": ""}
    pipes = {"stdout": subprocess.PIPE, "stderr": subprocess.PIPE, "text": True, "env": env}
    running = {
        name: subprocess.Popen([sys.executable, "-c", code.format(name)], **pipes)  # type: ignore[call-overload]
        for name in COMMANDS
    }
    for name, proc in running.items():
        stdout, stderr = proc.communicate(timeout=120)
        assert proc.returncode == 0, (name, stderr[-300:])
        assert f"Usage: imr {name} " in stdout, (name, stdout[:300])


def test_the_offline_run_with_fifo_loads_neither_the_llm_client_nor_or_tools(
    tmp_path: Path,
) -> None:
    """`imr run --example polishing` (FIFO, no model): openai and OR-Tools are the two
    slowest imports, and such a run uses neither."""
    loaded = _modules("run", "--example", "polishing", "--out", str(tmp_path / "run"))
    assert (tmp_path / "run" / "report.html").is_file()  # the run did happen
    assert "imr.pipeline" in loaded
    assert not loaded & {"openai", "ortools"}, sorted(loaded & {"openai", "ortools"})


def test_a_cpsat_run_loads_or_tools(tmp_path: Path) -> None:
    """The check above could pass by the probe missing OR-Tools: asking for CP-SAT loads it."""
    out = str(tmp_path / "run")
    loaded = _modules("run", "--example", "polishing", "--solver", "cpsat", "--out", out)
    assert "ortools" in loaded
