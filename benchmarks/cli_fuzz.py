"""A bounded fuzz of every `imr` command: bad output places, corrupted run folders for
`imr resume`, bad enum and number options, bad input files, and odd but valid scenes.

Each case runs `imr` as a subprocess (in its own session, killed with its whole process
group when it runs past its timeout: 10 s, 30 s for the commands that run the pipeline:
`run`, `resume`, `bench`), and is classified by what came back:

- "traceback": stderr holds a Python traceback;
- "exit 4": imr's internal error (a bug, by imr's own account);
- "timeout": it ran past its timeout;
- "undocumented exit code": anything but 0, 1, 2, 3, 5 (a signal included);
- "clean": a documented exit code (0 success, 1 bad input, 2 bad usage, 3 no schedule,
  5 stopped safely on a fault) and no traceback.

Every file the cases use lies under one `tempfile.mkdtemp()` folder, removed at the end.
Nothing reaches the network: the LLM options name a model with `--offline` and a base
URL on 127.0.0.1's discard port, and the API-key variables are removed. `imr serve` and
`imr llm serve-local` only get ports that cannot be bound. "/dev/full" is a private
character device (1, 7) made in the workspace: run as root, a command that writes its
output to a temporary file and renames it over the target would otherwise replace the
machine's own /dev/full; a case that replaces its copy gets a note.

    .venv/bin/python -m benchmarks.cli_fuzz --out /tmp/fuzz.json
    .venv/bin/python -m benchmarks.cli_fuzz --only resume --jobs 4
    .venv/bin/python -m benchmarks.cli_fuzz --cases 40

The script exits 1 when any case is not clean. `quick_cases()` gives about 30 cases (six
of each kind) for a test: `[run_case(c) for c in quick_cases()]`.
"""

from __future__ import annotations

import argparse
import atexit
import contextlib
import copy
import importlib.util
import json
import os
import shutil
import signal
import sqlite3
import stat
import subprocess
import sys
import tempfile
import threading
import time
from collections import Counter
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

KINDS = ("outputs", "resume", "options", "files", "scenes")
CLASSES = ("clean", "traceback", "exit 4", "timeout", "undocumented exit code")
DOCUMENTED = frozenset({0, 1, 2, 3, 5})
SHORT_TIMEOUT = 10.0
LONG_TIMEOUT = 30.0
#: No model answers here: 127.0.0.1's discard port, and every LLM case is --offline.
NO_MODEL = ("--model", "fuzz-model", "--base-url", "http://127.0.0.1:9/v1", "--offline")
#: Ports no server can bind: serve and serve-local get only these.
BAD_PORTS = ("-1", "70000", "65536", "99999999999999999999")
HUGE_INT = "99999999999999999999"
#: Environment variables that could make a case reach a real model.
SCRUBBED = ("OPENAI_API_KEY", "OPENAI_BASE_URL", "IMR_LLM_MODEL", "IMR_LLM_CACHE")


class _Delete:
    """In an edit: remove the key; as a file's content: remove the file."""


DELETE = _Delete()

Key = str | int
Edit = tuple[tuple[Key, ...], Any]
Content = bytes | str | _Delete | None  # a file's new content; None: a directory


@dataclass(frozen=True)
class Case:
    """One command line to run. `args` follow `imr`; `workdir` is the fuzz workspace."""

    kind: str
    name: str
    args: tuple[str, ...]
    workdir: str
    timeout: float = SHORT_TIMEOUT
    stdout_to: str = ""  # a file (a private /dev/full) for stdout instead of a pipe
    guard: str = ""  # a character device the case must leave one (a private /dev/full)

    @property
    def argv(self) -> list[str]:
        return ["imr", *self.args]


@dataclass
class Result:
    case: Case
    code: int | None
    cls: str
    seconds: float
    stderr_tail: list[str]
    stdout_tail: list[str]
    error_line: str = ""  # a traceback's exception line, else the last stderr line
    note: str = ""  # what else went wrong (a device replaced by a file)

    def to_json(self) -> dict[str, Any]:
        return {
            "kind": self.case.kind,
            "name": self.case.name,
            "argv": self.case.argv,
            "stdout": self.case.stdout_to or "pipe",
            "exit_code": self.code,
            "class": self.cls,
            "seconds": round(self.seconds, 2),
            "stderr_tail": self.stderr_tail,
            "error_line": self.error_line,
            "note": self.note,
        }


@dataclass
class Fixtures:
    """The files the cases point at, all under `root`."""

    root: Path
    scene: Path
    plan: Path
    goals: Path
    program: Path
    instruction: str
    timed_scene: Path
    timed_plan: Path
    tree: Path
    examples_dir: Path
    stopped: Path  # a run folder stopped on a fault (exit 5, fault.json)
    done: Path  # a run folder that finished
    bench: Path  # an `imr bench --out` folder
    jssp: Path  # ft06
    full: Path | None  # a private /dev/full (None: none could be made, as root)
    null: Path  # a private /dev/null, or the machine's
    bad: dict[str, Path] = field(default_factory=dict)  # generic bad input files
    notes: list[str] = field(default_factory=list)  # what went wrong while setting up


# ---------------------------------------------------------------------------- running


def imr_command() -> list[str]:
    """The `imr` beside this interpreter (the project's venv), else the module."""
    script = Path(sys.executable).with_name("imr")
    if script.is_file():
        return [str(script)]
    return [sys.executable, "-c", "from imr.cli import main; main()"]


def case_env(workdir: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k not in SCRUBBED}
    home = Path(workdir) / "home"
    env.update(
        HOME=str(home),
        IMR_LLM_CACHE=str(home / "llm.sqlite"),
        MPLBACKEND="Agg",
        MPLCONFIGDIR=str(home / "mpl"),
        COLUMNS="100",
        PYTHONDONTWRITEBYTECODE="1",
    )
    return env


def _kill_group(pgid: int) -> None:
    """Kill what is left of the session this script started for one case."""
    with contextlib.suppress(ProcessLookupError, PermissionError):
        os.killpg(pgid, signal.SIGKILL)


def classify(code: int | None, stderr: str, timed_out: bool) -> str:
    if timed_out:
        return "timeout"
    if "Traceback" in stderr:
        return "traceback"
    if code == 4:
        return "exit 4"
    if code not in DOCUMENTED:
        return "undocumented exit code"
    return "clean"


def exception_line(stderr: str) -> str:
    """The line that names the exception of the last traceback in `stderr` ("" if none)."""
    lines = stderr.splitlines()
    starts = [i for i, line in enumerate(lines) if line.startswith("Traceback (most recent")]
    if not starts:
        return ""
    for line in lines[starts[-1] + 1 :]:
        if line and not line[0].isspace():
            return line.strip()[:300]
    return ""


def _tail(text: str, n: int = 3) -> list[str]:
    lines = [line.rstrip() for line in text.splitlines() if line.strip()]
    return [line[:300] for line in lines[-n:]]


def run_case(case: Case) -> Result:
    """Run one case in a fresh working folder, with its timeout, and classify it."""
    cwd_root = Path(case.workdir) / "cwd"
    cwd_root.mkdir(parents=True, exist_ok=True)
    cwd = tempfile.mkdtemp(dir=cwd_root)
    sink = open(case.stdout_to, "wb") if case.stdout_to else None  # noqa: SIM115
    start = time.monotonic()
    timed_out = False
    try:
        proc = subprocess.Popen(
            [*imr_command(), *case.args],
            cwd=cwd,
            env=case_env(case.workdir),
            stdin=subprocess.DEVNULL,
            stdout=sink if sink is not None else subprocess.PIPE,
            stderr=subprocess.PIPE,
            start_new_session=True,
        )
        try:
            out, err = proc.communicate(timeout=case.timeout)
        except subprocess.TimeoutExpired:
            timed_out = True
            _kill_group(proc.pid)
            out, err = proc.communicate()
        _kill_group(proc.pid)  # anything it left behind (a server's worker, say)
        code: int | None = None if timed_out else proc.returncode
    finally:
        if sink is not None:
            sink.close()
    seconds = time.monotonic() - start
    stderr = err.decode("utf-8", "replace")
    stdout = (out or b"").decode("utf-8", "replace")
    cls = classify(code, stderr, timed_out)
    tail = _tail(stderr)
    line = exception_line(stderr) or (tail[-1] if tail else "")
    note = ""
    if case.guard and not _is_char_device(Path(case.guard)):
        note = f"{case.guard} (a character device, like /dev/full) was replaced by a file"
    return Result(case, code, cls, seconds, tail, _tail(stdout), line, note)


def _is_char_device(path: Path) -> bool:
    try:
        return stat.S_ISCHR(path.lstat().st_mode)
    except OSError:
        return False


def run_all(
    cases: Sequence[Case], jobs: int, progress: Callable[[int, Result], None] | None = None
) -> list[Result]:
    results: list[Result | None] = [None] * len(cases)
    lock = threading.Lock()
    done = [0]

    def one(i: int) -> None:
        r = run_case(cases[i])
        results[i] = r
        with lock:
            done[0] += 1
            if progress is not None:
                progress(done[0], r)

    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        list(pool.map(one, range(len(cases))))
    return [r for r in results if r is not None]


# ---------------------------------------------------------------------------- files


def _dump(data: Any) -> str:
    return json.dumps(data, indent=2, ensure_ascii=False, allow_nan=True) + "\n"


def _write(path: Path, content: bytes | str | None) -> Path:
    """Write `content` (None: make `path` a directory); return `path`."""
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.is_dir() and not path.is_symlink():
        shutil.rmtree(path)
    elif path.exists() or path.is_symlink():
        path.unlink()
    if content is None:
        path.mkdir()
    elif isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content, encoding="utf-8")
    return path


def _load(path: Path) -> Any:
    return json.loads(path.read_text(encoding="utf-8"))


def _set(data: Any, where: tuple[Key, ...], value: Any) -> None:
    for key in where[:-1]:
        data = data[key]
    if isinstance(value, _Delete):
        del data[where[-1]]
    else:
        data[where[-1]] = value


def _edited(data: Any, edits: Iterable[Edit]) -> Any:
    out = copy.deepcopy(data)
    for where, value in edits:
        _set(out, where, copy.deepcopy(value))
    return out


def _renamed(data: Any, names: dict[str, str]) -> Any:
    """`data` with every string (and dict key) equal to an old id replaced by its new id."""
    if isinstance(data, str):
        return names.get(data, data)
    if isinstance(data, list):
        return [_renamed(x, names) for x in data]
    if isinstance(data, dict):
        return {names.get(k, k): _renamed(v, names) for k, v in data.items()}
    return data


def _bad_contents(valid: str) -> dict[str, bytes | str | None]:
    """Generic corruptions of a JSON file whose good text is `valid` (None: a directory)."""
    return {
        "binary": bytes(range(256)) * 8 + b"\xff\xfe\x00",
        "empty": "",
        "null": "null",
        "list": "[1, 2, 3]",
        "string": '"scene"',
        "nan": "NaN",
        "truncated": valid[: len(valid) * 2 // 5],
        "utf16": valid.encode("utf-16"),
        "bom": "\ufeff" + valid,
        "latin1": b'{"name": "caf\xe9"}',
        "deep": "[" * 100_000 + "]" * 100_000,
        "bigint": '{"robots": ' + "9" * 5000 + "}",
        "dir": None,
    }


def _device(root: Path, name: str, major: int, minor: int) -> Path | None:
    """A private character device under `root` that acts as /dev/NAME. As root, imr's
    atomic writes (a temporary file renamed over the target) would replace the machine's
    own /dev/full with a regular file; here they replace only this copy. Where no node
    can be made: the real one when not root (who cannot rename over it), else None."""
    path = root / name
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        os.mknod(path, stat.S_IFCHR | 0o666, os.makedev(major, minor))
    except OSError:
        return None if os.geteuid() == 0 else Path("/dev") / name
    return path


def devices_intact() -> list[str]:
    """What is wrong with the machine's /dev/full and /dev/null (a case that replaced
    one would be a bug in imr, and in this script's guard)."""
    problems = []
    for name in ("full", "null"):
        path = Path("/dev") / name
        try:
            if not stat.S_ISCHR(path.lstat().st_mode):
                problems.append(f"{path} is no longer a character device")
        except OSError as exc:
            problems.append(f"{path}: {exc}")
    return problems


def _package_dir() -> Path:
    spec = importlib.util.find_spec("imr")
    if spec is None or spec.origin is None:
        raise SystemExit("imr is not installed in this interpreter")
    return Path(spec.origin).parent


def _setup_runs(root: Path) -> list[tuple[str, int | None, list[str]]]:
    """Make the run folders the cases start from, in parallel: (name, exit code, stderr)."""
    w = str(root)
    setups = [
        Case(
            "setup",
            "stopped",
            (
                *("run", "--example", "polishing", "--fail", "O4:detect_object"),
                *("--on-fault", "stop", "--out", str(root / "runs" / "stopped")),
            ),
            w,
            120.0,
        ),
        Case(
            "setup",
            "done",
            ("run", "--example", "polishing", "--out", str(root / "runs" / "done")),
            w,
            120.0,
        ),
        Case(
            "setup",
            "bench",
            (
                *("bench", "--method", "oracle", "--task", "single-01", "--jobs", "1"),
                *("--out", str(root / "runs" / "bench")),
            ),
            w,
            120.0,
        ),
    ]
    return [(r.case.name, r.code, r.stderr_tail) for r in run_all(setups, 3)]


def make_fixtures(root: Path) -> Fixtures:
    """Copy the bundled polishing example under `root`, make the run folders and the bad
    files the cases read."""
    pkg = _package_dir()
    src = pkg / "examples" / "polishing"
    timed = pkg / "examples" / "polishing-timed"
    base = root / "inputs"
    base.mkdir(parents=True, exist_ok=True)
    for name in ("scene.json", "plan.json", "goals.json", "program.py"):
        shutil.copy(src / name, base / name)
    shutil.copy(timed / "scene.json", base / "timed_scene.json")
    shutil.copy(timed / "plan.json", base / "timed_plan.json")
    shutil.copy(pkg / "process_tree" / "default_tree.json", base / "tree.json")
    jssp = base / "ft06.txt"
    shutil.copy(Path(__file__).resolve().parent / "data" / "jssp" / "ft06.txt", jssp)
    (root / "home").mkdir(exist_ok=True)
    full = _device(root / "dev", "full", 1, 7)
    null = _device(root / "dev", "null", 1, 3) or Path("/dev/null")
    fx = Fixtures(
        root=root,
        scene=base / "scene.json",
        plan=base / "plan.json",
        goals=base / "goals.json",
        program=base / "program.py",
        instruction=(src / "instruction.txt").read_text(encoding="utf-8").strip(),
        timed_scene=base / "timed_scene.json",
        timed_plan=base / "timed_plan.json",
        tree=base / "tree.json",
        examples_dir=pkg / "program_examples",
        stopped=root / "runs" / "stopped",
        done=root / "runs" / "done",
        bench=root / "runs" / "bench",
        jssp=jssp,
        full=full,
        null=null,
    )
    if full is None:
        fx.notes.append("no private /dev/full could be made: its cases are left out")
    valid = fx.scene.read_text(encoding="utf-8")
    for name, content in _bad_contents(valid).items():
        fx.bad[name] = _write(base / "bad" / f"{name}.json", content)
    fx.bad["missing"] = base / "bad" / "no-such-file.json"
    fx.bad["devnull"] = null
    expected = {"stopped": 5, "done": 0, "bench": 0}
    for name, code, tail in _setup_runs(root):
        if code != expected[name]:
            fx.notes.append(f"setup {name}: exit {code} (expected {expected[name]}): {tail}")
    return fx


def _prepare_targets(t: Path) -> dict[str, str]:
    """Output places in folder `t` (one per command, so that no two cases write to the
    same place, nor replace the /dev/full of another): the label and the path string."""
    t.mkdir(parents=True, exist_ok=True)
    full = _device(t, "full", 1, 7)
    existing = _write(t / "existing.txt", "keep me\n")
    (t / "adir").mkdir(exist_ok=True)
    ro = t / "readonly"
    ro.mkdir(exist_ok=True)
    ro.chmod(0o500)  # root writes here anyway; the case says what imr does with it
    loop_a, loop_b = t / "loop_a", t / "loop_b"
    for link, to in ((loop_a, loop_b), (loop_b, loop_a)):
        if not link.is_symlink():
            link.symlink_to(to)
    places = {
        "existing-file": str(existing),
        "under-file": str(existing / "sub"),
        "existing-dir": str(t / "adir"),
        "under-readonly": str(ro / "new"),
        "proc": "/proc/imr-fuzz/out",
        "sys": "/sys/imr-fuzz/out",
        "dev-full": str(full),
        "empty": "",
        "long-name": str(t / ("x" * 300)),
        "symlink-loop": str(loop_a),
    }
    if full is None:
        del places["dev-full"]
    return places


# ---------------------------------------------------------------------------- cases


def _timeout(args: Sequence[str]) -> float:
    if not args:
        return SHORT_TIMEOUT
    if args[0] in ("run", "resume"):
        return LONG_TIMEOUT
    if args[0] == "bench" and (len(args) < 2 or args[1] not in ("list", "show", "prompt")):
        return LONG_TIMEOUT
    return SHORT_TIMEOUT


class Builder:
    """Collects the cases of one kind."""

    def __init__(self, fx: Fixtures, kind: str) -> None:
        self.fx = fx
        self.kind = kind
        self.cases: list[Case] = []
        self.dir = fx.root / "cases" / kind
        self.dir.mkdir(parents=True, exist_ok=True)

    def add(self, name: str, *args: str | Path, stdout_to: Path | None = None) -> None:
        argv = tuple(str(a) for a in args)
        out = str(stdout_to) if stdout_to is not None else ""
        guard = next((a for a in argv if a.endswith("/full") and _is_char_device(Path(a))), "")
        root = str(self.fx.root)
        self.cases.append(Case(self.kind, name, argv, root, _timeout(argv), out, guard))


def output_cases(fx: Fixtures) -> list[Case]:
    b = Builder(fx, "outputs")
    cache = ("--cache",)
    commands: dict[str, Callable[[str], tuple[str | Path, ...]]] = {
        "run --out": lambda p: ("run", "--example", "polishing", "--out", p),
        "resume --out": lambda p: ("resume", fx.stopped, "--out", p),
        "bench --out": lambda p: (
            *("bench", "--method", "oracle", "--task", "single-01", "--jobs", "1"),
            *("--out", p),
        ),
        "program -o": lambda p: ("program", "--example", "polishing", "-o", p),
        "schedule --gantt": lambda p: ("schedule", "--example", "polishing", "--gantt", p),
        "tree show --dot": lambda p: ("tree", "show", "--dot", p),
        "tree synthesize -o": lambda p: (
            *("tree", "synthesize", fx.examples_dir, "-o", p, *NO_MODEL),
            *("--cache", fx.root / "home" / "synth.sqlite"),
        ),
        "report DIR": lambda p: ("report", p),
        "program --cache": lambda p: (
            *("program", "--example", "polishing", "--generator", "llm", *NO_MODEL),
            *(*cache, p),
        ),
        "run --cache": lambda p: (
            *("run", "--example", "polishing", "--generator", "llm", *NO_MODEL),
            *(*cache, p),
        ),
    }
    for i, (label, make) in enumerate(commands.items()):
        for target, path in _prepare_targets(fx.root / "targets" / f"{i:02d}").items():
            b.add(f"{label} -> {target}", *make(path))
    # the same commands with a bad gantt format and a cache in a /proc folder
    b.add("schedule --gantt unknown suffix", "schedule", "--example", "polishing", "--gantt",
          b.dir / "chart.xyz")  # fmt: skip
    b.add("serve --cache /proc (bad port)", "serve", "--port", "-1", "--cache", "/proc/x.db")
    # stdout that cannot be written: /dev/full
    full: list[tuple[str, tuple[str | Path, ...]]] = [
        ("schema scene", ("schema", "scene")),
        ("examples", ("examples",)),
        ("bench list", ("bench", "list")),
        ("bench show", ("bench", "show", "single-01")),
        ("graph dot", ("graph", "--example", "polishing", "--format", "dot")),
        ("schedule --json", ("schedule", "--example", "polishing", "--json")),
        ("tree show", ("tree", "show", "--snippets")),
        ("validate", ("validate", fx.scene)),
        ("execute", ("execute", fx.scene, fx.plan, fx.program)),
        ("jssp", ("jssp", fx.jssp, "--time-limit", "1")),
        ("run", ("run", "--example", "polishing")),
        ("help", ("run", "--help")),
    ]
    for label, args in full if fx.full is not None else []:
        b.add(f"stdout /dev/full: {label}", *args, stdout_to=fx.full)
    return b.cases


def _fault_edits(rec: dict[str, Any]) -> dict[str, list[Edit]]:
    ws = ("state", "workpieces")
    rs = ("state", "robots")
    w2 = (*ws, "W2")
    r1 = (*rs, "Robot 1")
    edits: dict[str, list[Edit]] = {f"no-{k}": [((k,), DELETE)] for k in rec}
    many = {f"X{i}": {"location": "Pallet", "states": []} for i in range(5000)}
    edits.update(
        {
            "policy-bad": [(("policy",), "explode")],
            "policy-null": [(("policy",), None)],
            "fault-null": [(("fault",), None)],
            "fault-list": [(("fault",), [1, 2])],
            "fault-kind-bad": [(("fault", "kind"), "melted")],
            "fault-op-unknown": [(("fault", "operation"), "O99")],
            "fault-step-nan": [(("fault", "step"), float("nan"))],
            "fault-step-neg": [(("fault", "step"), -1)],
            "fault-robot-unknown": [(("fault", "robot"), "Robot 9")],
            "fault-no-operation-data": [(("fault", "operation_data"), DELETE)],
            "fault-data-wp-unknown": [(("fault", "operation_data", "workpiece"), "W99")],
            "fault-data-machine-unknown": [(("fault", "operation_data", "machine_1"), "Nope")],
            "completed-string": [(("completed",), "O1")],
            "completed-unknown": [(("completed",), ["O1", "O2", "O99"])],
            "completed-null-item": [(("completed",), [None])],
            "completed-all": [(("completed",), [f"O{i}" for i in range(1, 10)])],
            "interrupted-unknown": [(("interrupted",), "O99")],
            "interrupted-null": [(("interrupted",), None)],
            "skipped-number": [(("skipped",), 42)],
            "state-null": [(("state",), None)],
            "state-list": [(("state",), [])],
            "state-no-robots": [((*rs,), DELETE)],
            "state-no-workpieces": [((*ws,), DELETE)],
            "workpieces-list": [((*ws,), ["W1", "W2", "W3"])],
            "workpieces-empty": [((*ws,), {})],
            "robots-list": [((*rs,), ["Robot 1"])],
            "robots-empty": [((*rs,), {})],
            "wp-unknown-extra": [((*ws, "W99"), {"location": "Pallet", "states": []})],
            "wp-W2-missing": [(w2, DELETE)],
            "wp-W2-null": [(w2, None)],
            "wp-location-unknown": [((*w2, "location"), "Nowhere")],
            "wp-location-ghost-robot": [((*w2, "location"), "robot:Ghost")],
            "wp-location-idle-robot": [((*w2, "location"), "robot:Robot 2")],
            "wp-location-dropped": [((*w2, "location"), "dropped")],
            "wp-location-null": [((*w2, "location"), None)],
            "wp-location-number": [((*w2, "location"), 42)],
            "wp-no-location": [((*w2, "location"), DELETE)],
            "wp-state-unknown": [((*w2, "states"), ["melted"])],
            "wp-states-string": [((*w2, "states"), "polished")],
            "wp-states-null": [((*w2, "states"), None)],
            "wp-states-number": [((*w2, "states"), [42])],
            "wp-many-unknown": [((*ws,), {**rec["state"]["workpieces"], **many})],
            "robot-unknown-holding": [
                ((*rs, "Robot 9"), {"holding": "W3", "gripper": "magnetic_gripper"})
            ],
            "robot-holding-unknown": [((*r1, "holding"), "W77")],
            "robot-holding-W2": [((*r1, "holding"), "W2"), ((*r1, "gripper"), "magnetic_gripper")],
            "robot-holding-number": [((*r1, "holding"), 7)],
            "robot-gripper-bad": [((*r1, "holding"), "W2"), ((*r1, "gripper"), "laser")],
            "robot-machine-unknown": [((*r1, "holding"), "W2"), ((*r1, "machine"), "Nowhere")],
            "robot-null": [(r1, None)],
        }
    )
    return edits


def resume_cases(fx: Fixtures) -> list[Case]:
    b = Builder(fx, "resume")
    record_path = fx.stopped / "fault.json"
    if not record_path.is_file():
        fx.notes.append("resume cases skipped: the stopped run has no fault.json")
        return b.cases
    rec: dict[str, Any] = _load(record_path)

    def variant(name: str, files: dict[str, Content]) -> Path:
        run = b.dir / name
        if run.exists():
            shutil.rmtree(run)
        shutil.copytree(fx.stopped, run)
        for fname, content in files.items():
            if isinstance(content, _Delete):
                (run / fname).unlink(missing_ok=True)
            else:
                _write(run / fname, content)
        return run

    valid = record_path.read_text(encoding="utf-8")
    for label, content in _bad_contents(valid).items():
        b.add(f"fault.json {label}", "resume", variant(f"fault-{label}", {"fault.json": content}))
    b.add("fault.json missing", "resume", variant("fault-missing", {"fault.json": DELETE}))
    for label, edits in _fault_edits(rec).items():
        run = variant(f"edit-{label}", {"fault.json": _dump(_edited(rec, edits))})
        b.add(f"fault.json {label}", "resume", run)
    renamed = _renamed(rec, {"W2": "W2🦄"})
    b.add("fault.json emoji workpiece", "resume", variant("emoji", {"fault.json": _dump(renamed)}))
    scene = _load(fx.stopped / "scene.json")
    no_w2 = copy.deepcopy(scene)
    no_w2["workpieces"] = [w for w in no_w2["workpieces"] if w["id"] != "W2"]
    for m in no_w2["machines"]:
        m["workpieces"] = [w for w in m.get("workpieces", []) if w != "W2"]
    goals = _load(fx.stopped / "goals.json")
    other_files: dict[str, dict[str, Content]] = {
        "goals missing": {"goals.json": DELETE},
        "goals binary": {"goals.json": _bad_contents("")["binary"]},
        "goals null": {"goals.json": "null"},
        "goals unknown workpiece": {"goals.json": _dump(_renamed(goals, {"W3": "W99"}))},
        "goals unknown machine": {
            "goals.json": _dump(_renamed(goals, {"Conveyor belt": "Nowhere"}))
        },
        "scene missing": {"scene.json": DELETE},
        "scene binary": {"scene.json": _bad_contents("")["binary"]},
        "scene null": {"scene.json": "null"},
        "scene without W2": {"scene.json": _dump(no_w2)},
        "scene renamed machine": {
            "scene.json": _dump(_renamed(scene, {"Polishing table 1": "Table X"}))
        },
        "summary binary": {"summary.json": _bad_contents("")["binary"]},
        "status null": {"status.json": "null"},
        "plan binary": {"plan.json": _bad_contents("")["binary"]},
    }
    for label, files in other_files.items():
        b.add(label, "resume", variant(label.replace(" ", "-"), files))
    b.add("run dir nonexistent", "resume", b.dir / "no-such-run")
    b.add("run dir is a file", "resume", fx.scene)
    b.add("run dir empty string", "resume", "")
    b.add("run dir /proc/self", "resume", "/proc/self")
    b.add("run dir empty folder", "resume", _write(b.dir / "empty-folder", None))
    b.add("run dir finished run", "resume", fx.done)
    b.add("run dir bench folder", "resume", fx.bench)
    s = fx.stopped
    b.add("--fail garbage", "resume", s, "--fail", "garbage")
    b.add("--fail unknown op", "resume", s, "--fail", "O99:detect_object")
    b.add("--on-fault bad", "resume", s, "--on-fault", "explode")
    b.add("--fail-rate 2", "resume", s, "--fail-rate", "2")
    b.add("--fail-rate nan", "resume", s, "--fail-rate", "nan")
    b.add("--fail again, stop", "resume", s, "--fail", "O6:detect_object", "--on-fault", "stop")
    b.add("--solver cpsat", "resume", s, "--solver", "cpsat")
    b.add("--solver bad", "resume", s, "--solver", "nope")
    return b.cases


def option_cases(fx: Fixtures) -> list[Case]:
    b = Builder(fx, "options")
    for tier in ("foo", "", "paraphrase", "ALL", " all", "single,simple", "all\n"):
        b.add(f"bench list --tier {tier!r}", "bench", "list", "--tier", tier)
    oracle = ("--method", "oracle", "--task", "single-01")
    b.add("bench --tier foo", "bench", "--tier", "foo", *oracle)
    b.add("bench --tier ''", "bench", "--tier", "", *oracle)
    b.add("bench --method nosuch", "bench", "--method", "nosuch", "--task", "single-01")
    b.add("bench --task nosuch", "bench", "--method", "oracle", "--task", "nosuch")
    for jobs in ("0", "-1", HUGE_INT):
        b.add(f"bench --jobs {jobs}", "bench", *oracle, "--jobs", jobs)
    b.add("bench paraphrase --batch nosuch", "bench", "--tier", "paraphrase", "--batch",
          "nosuch", "--method", "symbolic")  # fmt: skip
    b.add("bench --tier single --method smart-llm offline", "bench", "--method", "smart-llm",
          "--task", "single-01", *NO_MODEL, "--no-cache")  # fmt: skip
    for task in ("nosuch", "", "../../etc/passwd", "single-01 ", "SINGLE-01", "single-999"):
        b.add(f"bench show {task!r}", "bench", "show", task)
    b.add("bench prompt --method foo", "bench", "prompt", "--method", "foo", "single-01")
    b.add("bench prompt --method ''", "bench", "prompt", "--method", "", "single-01")
    b.add("bench prompt unknown task", "bench", "prompt", "nosuch")
    b.add("bench prompt smart-llm", "bench", "prompt", "--method", "smart-llm", "single-01")
    ex = ("run", "--example", "polishing")
    fails = [
        "O99:detect_object", "O4:detect_object#0", "O4:detect_object#-1", "O4:detect_object#99",
        "O4:detect_object#abc", f"O4:detect_object#{HUGE_INT}", "garbage", "", ":", "O4:",
        "O4:nosuch", "O4:detect_object:melt", "O4:detect_object:not_found:x",
        "O4:detect_object:dropped", "🦄:detect_object", " O4:detect_object ",
        "O4:detect_object\nO5:detect_object",
    ]  # fmt: skip
    for spec in fails:
        b.add(f"run --fail {spec!r}", *ex, "--fail", spec)
    b.add("run --fail twice same call", *ex, "--fail", "O4:detect_object", "--fail",
          "O4:detect_object", "--on-fault", "stop")  # fmt: skip
    for rate in ("-1", "2", "nan", "inf", "abc", "1e-320"):
        b.add(f"run --fail-rate {rate}", *ex, "--fail-rate", rate)
    for seed in ("-1", HUGE_INT):
        b.add(f"run --fail-seed {seed}", *ex, "--fail-rate", "0.5", "--fail-seed", seed)
    for opt, value in (
        ("--on-fault", "foo"), ("--on-fault", ""), ("--planner", "foo"), ("--planner", ""),
        ("--generator", "foo"), ("--solver", "foo"), ("--example", "nosuch"),
        ("--example", ""),
    ):  # fmt: skip
        if opt == "--example":
            b.add(f"run {opt} {value!r}", "run", opt, value)
        else:
            b.add(f"run {opt} {value!r}", *ex, opt, value)
    for limit in ("-1", "0", "nan", "inf", "1e309"):
        b.add(f"run cpsat --time-limit {limit}", *ex, "--solver", "cpsat", "--time-limit", limit)
    sched = ("schedule", "--example", "polishing", "--solver", "cpsat")
    for limit in ("-1", "0", "nan", "inf", "-inf", "1e309", "abc"):
        b.add(f"schedule cpsat --time-limit {limit}", *sched, "--time-limit", limit)
    for workers in ("0", "-1", HUGE_INT, "2147483648", "100000"):
        b.add(f"schedule cpsat --workers {workers}", *sched, "--workers", workers)
    for ex_name in ("nosuch", ""):
        b.add(f"schedule --example {ex_name!r}", "schedule", "--example", ex_name)
    b.add("schedule --flexible cpsat nan", *sched, "--flexible", "--time-limit", "nan")
    graph = ("graph", "--example", "polishing")
    b.add("graph --format foo", *graph, "--format", "foo")
    b.add("graph --solve foo", *graph, "--solve", "foo")
    b.add("graph --solve cpsat --time-limit nan", *graph, "--solve", "cpsat", "--time-limit", "nan")
    b.add("graph --solve cpsat --time-limit -1", *graph, "--solve", "cpsat", "--time-limit", "-1")
    for limit in ("-1", "nan", "0"):
        b.add(f"jssp --time-limit {limit}", "jssp", fx.jssp, "--time-limit", limit)
    for workers in ("0", "-1", HUGE_INT, "100000"):
        b.add(f"jssp --workers {workers}", "jssp", fx.jssp, "--time-limit", "1", "--workers",
              workers)  # fmt: skip
    b.add("jssp --solver foo", "jssp", fx.jssp, "--solver", "foo")
    llm = ("program", "--example", "polishing", "--generator", "llm", *NO_MODEL, "--no-cache")
    for rounds in ("-1", HUGE_INT, "0"):
        b.add(f"program llm --rounds {rounds}", *llm, "--rounds", rounds)
    b.add("program --generator foo", "program", "--example", "polishing", "--generator", "foo")
    b.add("program --solver foo", "program", "--example", "polishing", "--solver", "foo")
    b.add("execute --solver foo", "execute", "--example", "polishing", "--solver", "foo")
    b.add("execute --example nosuch", "execute", "--example", "nosuch")
    for port in (*BAD_PORTS, "abc", ""):
        b.add(f"serve --port {port!r}", "serve", "--port", port)
    b.add("serve --jobs 0 (bad port)", "serve", "--port", "-1", "--jobs", "0")
    b.add("serve --jobs -1 (bad port)", "serve", "--port", "70000", "--jobs", "-1")
    b.add("serve --jobs huge (bad port)", "serve", "--port", "70000", "--jobs", HUGE_INT)
    b.add("serve --host 0.0.0.0 (bad port)", "serve", "--port", "-1", "--host", "0.0.0.0")
    b.add("serve --host garbage (bad port)", "serve", "--port", "70000", "--host", "not a host")
    b.add("serve --host '' (bad port)", "serve", "--port", "70000", "--host", "")
    nomodel = fx.root / "no-such-model.gguf"
    for port in BAD_PORTS:
        b.add(f"llm serve-local --port {port}", "llm", "serve-local", "--port", port, "--model",
              nomodel)  # fmt: skip
    b.add("llm serve-local --context -1", "llm", "serve-local", "--context", "-1", "--model",
          nomodel, "--port", "-1")  # fmt: skip
    b.add("llm serve-local binary model, port 70000", "llm", "serve-local", "--model",
          fx.bad["binary"], "--port", "70000")  # fmt: skip
    b.add("llm serve-local --model dir", "llm", "serve-local", "--model", fx.root, "--port", "-1")
    for which in ("foo", "", "SCENE"):
        b.add(f"schema {which!r}", "schema", which)
    b.add("examples extra arg", "examples", "extra")
    b.add(
        "no command",
    )
    b.add("unknown command plan", "plan")
    b.add("validate --strict --flexible", "validate", fx.scene, "--strict", "--flexible")
    b.add("tree validate extra args", "tree", "validate", fx.tree, "extra")
    return b.cases


PROGRAMS: dict[str, bytes | str | None] = {
    "binary": bytes(range(256)) * 8,
    "empty": "",
    "dir": None,
    "syntax-error": "def (:\n",
    "infinite-loop": "while True:\n    pass\n",
    "import-os": "import os\nos.system('echo pwned')\n",
    "open-file": "print(open('/etc/hostname').read())\n",
    "system-exit-0": "raise SystemExit(0)\n",
    "sys-exit-4": "import sys\nsys.exit(4)\n",
    "keyboard-interrupt": "raise KeyboardInterrupt\n",
    "base-exception": "raise BaseException('boom')\n",
    "memory-error": "raise MemoryError\n",
    "recursion": "def f():\n    return f()\n\n\nf()\n",
    "nul-byte": "x = 1\x00\n",
    "latin1": b"# caf\xe9\nx = 1\n",
    "deep-parens": "x = " + "(" * 1000 + "1" + ")" * 1000 + "\n",
    "long-sum": "x = " + "1 + " * 100_000 + "1\n",
    "os-exit": "__import__('os')._exit(0)\n",
    "no-op": "x = 1\n",
}


JSSP: dict[str, str] = {
    "huge-duration": f"1 1\n0 {10**30}\n",
    "int64-durations": "2 2\n0 9223372036854775807 1 9223372036854775807\n"
    "1 9223372036854775807 0 9223372036854775807\n",
    "sum-overflow": "3 2\n" + "0 4611686018427387904 1 4611686018427387904\n" * 3,
    "negative-duration": "1 1\n0 -5\n",
    "machine-out-of-range": "1 1\n5 3\n",
    "missing-jobs": "2 2\n0 1 1 1\n",
    "nan-duration": "1 1\n0 nan\n",
    "float-duration": "1 1\n0 1.5\n",
    "zero-size": "0 0\n",
    "huge-header": "1000000000 1000000000\n",
    "header-only": "3 3\n",
    "odd-pairs": "1 2\n0 1 1\n",
    "comment-lines": "# ft\n1 1\n0 3\n",
}


def file_cases(fx: Fixtures) -> list[Case]:
    b = Builder(fx, "files")
    s, p = fx.scene, fx.plan
    # every bad file as a scene; eight of them in the other JSON slots; four everywhere
    mid = ("binary", "empty", "null", "dir", "deep", "bigint", "latin1", "missing")
    main = ("binary", "dir", "deep", "latin1")
    for label, path in fx.bad.items():
        b.add(f"validate scene={label}", "validate", path)
        if label in mid:
            b.add(f"validate --plan {label}", "validate", s, "--plan", path)
            b.add(f"validate --goals {label}", "validate", s, "--goals", path)
            b.add(f"tree validate {label}", "tree", "validate", path)
            b.add(f"jssp {label}", "jssp", path, "--time-limit", "1")
            b.add(f"schedule plan={label}", "schedule", s, path)
        if label in main:
            b.add(f"schedule scene={label}", "schedule", path, p)
            b.add(f"graph scene={label}", "graph", path, p)
            b.add(f"program plan={label}", "program", s, path)
            b.add(f"tree show {label}", "tree", "show", path)
            b.add(f"run --tree {label}", "run", "--example", "polishing", "--tree", path)
            b.add(f"run --goals {label}", "run", s, "--goals", path)
            b.add(f"schema goals --scene {label}", "schema", "goals", "--scene", path)
            b.add(f"execute scene={label}", "execute", path, p, fx.program)
    for label, content in PROGRAMS.items():
        prog = _write(b.dir / "programs" / f"{label}.py", content)
        b.add(f"execute program={label}", "execute", s, p, prog)
    b.add("execute program=nonexistent", "execute", s, p, b.dir / "programs" / "nope.py")
    utf16 = fx.program.read_text(encoding="utf-8").encode("utf-16")
    b.add("execute program=utf16", "execute", s, p, _write(b.dir / "programs" / "u16.py", utf16))
    b.add("execute program=valid", "execute", s, p, fx.program)
    for label, text in JSSP.items():
        path = _write(b.dir / "jssp" / f"{label}.txt", text)
        b.add(f"jssp {label} cpsat", "jssp", path, "--time-limit", "2")
        if label in ("huge-duration", "int64-durations", "sum-overflow", "negative-duration"):
            b.add(f"jssp {label} fifo", "jssp", path, "--solver", "fifo")
    # report folders with a corrupt file
    corrupt: dict[str, Content] = {
        "binary": _bad_contents("")["binary"],
        "null": "null",
        "list": "[]",
        "missing": DELETE,
        "dir": None,
        "truncated": '{"nodes": [',
    }
    every = ("binary", "missing")
    files = ("graph.json", "plan.json", "schedule.json", "summary.json", "status.json",
             "trace.json", "scene.json", "goals.json", "tree.json")  # fmt: skip
    for fname in files:
        for label, new in corrupt.items():
            if fname not in ("graph.json", "plan.json") and label not in every:
                continue
            run = b.dir / "reports" / f"{fname}-{label}"
            if run.exists():
                shutil.rmtree(run)
            shutil.copytree(fx.done, run)
            if isinstance(new, _Delete):
                (run / fname).unlink(missing_ok=True)
            else:
                _write(run / fname, new)
            b.add(f"report {fname} {label}", "report", run)
    for label, rec in (("binary", _bad_contents("")["binary"]), ("empty", ""), ("null", "null\n"),
                       ("list", "[]\n"), ("half-line", '{"task": "single-01", ')):  # fmt: skip
        run = b.dir / "reports" / f"bench-records-{label}"
        if run.exists():
            shutil.rmtree(run)
        shutil.copytree(fx.bench, run)
        _write(run / "records.jsonl", rec)
        b.add(f"report bench records.jsonl {label}", "report", run)
    run = b.dir / "reports" / "bench-summary-binary"
    if run.exists():
        shutil.rmtree(run)
    shutil.copytree(fx.bench, run)
    _write(run / "summary.json", _bad_contents("")["binary"])
    b.add("report bench summary.json binary", "report", run)
    b.add("report stopped run", "report", fx.stopped)
    b.add("report empty folder", "report", _write(b.dir / "empty-report", None))
    # a corrupt or directory --cache
    caches: dict[str, Path] = {
        "binary": fx.bad["binary"],
        "empty": fx.bad["empty"],
        "dir": fx.bad["dir"],
        "text": _write(b.dir / "cache" / "text.sqlite", "not a database\n"),
        "deep-json": fx.bad["deep"],
        "devnull": fx.null,
    }
    wrong = b.dir / "cache" / "wrong-schema.sqlite"
    wrong.unlink(missing_ok=True)
    with sqlite3.connect(wrong) as db:
        db.execute("CREATE TABLE responses (x INTEGER)")
        db.execute("CREATE TABLE cache (key BLOB)")
    caches["wrong-schema"] = wrong
    for label, path in caches.items():
        b.add(f"program --cache {label}", "program", "--example", "polishing", "--generator",
              "llm", *NO_MODEL, "--cache", path)  # fmt: skip
    for label in ("binary", "wrong-schema"):
        b.add(f"run --cache {label}", "run", "--example", "polishing", "--generator", "llm",
              *NO_MODEL, "--cache", caches[label])  # fmt: skip
        b.add(f"tree synthesize --cache {label}", "tree", "synthesize", fx.examples_dir, "-o",
              b.dir / "tree-out.json", *NO_MODEL, "--cache", caches[label])  # fmt: skip
    # a bad examples folder for tree synthesize
    bad_examples = b.dir / "bad-examples"
    _write(bad_examples / "one" / "program.py", bytes(range(256)))
    _write(bad_examples / "one" / "scene.json", "null")
    for label, path in (("nonexistent", b.dir / "nope"), ("file", fx.scene),
                        ("empty dir", _write(b.dir / "empty-examples", None)),
                        ("binary files", bad_examples)):  # fmt: skip
        b.add(f"tree synthesize examples={label}", "tree", "synthesize", path, "-o",
              b.dir / "tree-out.json", *NO_MODEL, "--no-cache")  # fmt: skip
    return b.cases


def _scene_variants(fx: Fixtures) -> list[tuple[str, Any, dict[str, str]]]:
    """(name, scene data, id renames) of odd scenes; the renames apply to plan and goals."""
    scene = _load(fx.scene)
    timed = _load(fx.timed_scene)
    nan, inf = float("nan"), float("inf")
    wps = {"W1": "W1🔩", "W2": "W2🦄", "W3": "W3🚀"}
    everything = {
        **wps,
        "Robot 1": "🤖 1",
        "Robot 2": "🤖 2",
        "Robot 3": "🤖 3",
        "Pallet": "📦",
        "Polishing table 1": "✨ table",
        "Conveyor belt": "➡️ belt",
    }
    renames: list[tuple[str, dict[str, str]]] = [
        ("emoji workpieces", wps),
        ("emoji every id", everything),
        ("rich markup ids", {"W1": "[bold]W1", "W2": "[/]W2", "W3": "[link=x]W3[/link]"}),
        ("control chars", {"W1": "W1\nW4", "W2": "W\t2", "W3": "W\x1b[31m3"}),
        ("quotes backslashes", {"W1": 'W"1', "W2": "W\\2", "W3": "W'3 <b>&amp;"}),
        ("long ids", {"W1": "W" * 2000, "Robot 1": "R" * 2000}),
        ("zero-width rtl", {"W1": "W\u200b1", "W2": "W\u202e2", "W3": "\uff373"}),
        ("lone surrogate", {"W1": "W\ud8001"}),
        ("robot named like machine", {"Robot 2": "Pallet"}),
        ("percent braces", {"W1": "%s%n{0}", "W2": "{W2}"}),
    ]
    out = [(name, _renamed(scene, names), names) for name, names in renames]

    def edit(name: str, data: Any, edits: list[Edit]) -> None:
        out.append((name, _edited(data, edits), {}))

    r1, m1 = ("robots", 0), ("machines", 0)
    edit("nan robot position", scene, [((*r1, "position"), [nan, nan])])
    edit("inf machine position", scene, [((*m1, "position"), [inf, 0.0])])
    edit("-inf point", scene, [((*m1, "points", "Photo_Point"), [-inf, 0.0, 0.0])])
    edit("1e308 positions (timed)", timed, [((*r1, "position"), [1e308, 1e308]),
                                            ((*m1, "position"), [-1e308, -1e308])])  # fmt: skip
    edit("bigint position", scene, [((*r1, "position"), [10**400, 0])])
    edit("0 workpieces", scene, [(("workpieces",), []), ((*m1, "workpieces"), [])])
    edit("0 robots", scene, [(("robots",), [])])
    edit("0 machines", scene, [(("machines",), [])])
    edit("duplicate workpiece", scene, [(("workpieces", 1, "id"), "W1")])
    edit("whitespace id collision", scene, [(("workpieces", 1, "id"), " W1 ")])
    edit("capacity 0", scene, [(("machines", 1, "capacity"), 0)])
    edit("capacity 10**30", scene, [(("machines", 1, "capacity"), 10**30)])
    edit("huge name", scene, [(("name",), "N" * 1_000_000)])
    many = [{"id": f"W{i}", "type": "steel plate"} for i in range(1, 101)]
    edit("100 workpieces", scene, [(("workpieces",), many),
                                   ((*m1, "workpieces"), [w["id"] for w in many])])  # fmt: skip
    edit("timed polish 1e300 s", timed, [(("machines", 1, "process_times"), {"polish": 1e300})])
    edit("timed polish -5 s", timed, [(("machines", 1, "process_times"), {"polish": -5})])
    edit("timed polish 0 s", timed, [(("machines", 1, "process_times"), {"polish": 0})])
    edit("timed speed 1e-300", timed, [((*r1, "speed"), 1e-300)])
    edit("timed handling 1e308", timed, [((*r1, "handling_time"), 1e308)])
    edit("timed speed nan", timed, [((*r1, "speed"), nan)])
    return out


def scene_cases(fx: Fixtures) -> list[Case]:
    b = Builder(fx, "scenes")
    plan, goals = _load(fx.plan), _load(fx.goals)
    for i, (name, data, names) in enumerate(_scene_variants(fx)):
        folder = b.dir / f"{i:02d}"
        try:
            text = _dump(data)
        except ValueError:  # an int too long for str(): write it by hand
            text = json.dumps(data, default=str)
        sc = _write(folder / "scene.json", text.encode("utf-8", "surrogatepass"))
        b.add(f"validate {name}", "validate", sc)
        timed = "timed" in name
        if names:
            pl = _write(folder / "plan.json", _dump(_renamed(plan, names)).encode(
                "utf-8", "surrogatepass"))  # fmt: skip
            gl = _write(folder / "goals.json", _dump(_renamed(goals, names)).encode(
                "utf-8", "surrogatepass"))  # fmt: skip
            b.add(f"validate --plan {name}", "validate", sc, "--plan", pl)
            b.add(f"schedule {name}", "schedule", sc, pl)
            b.add(f"run --goals {name}", "run", sc, "--goals", gl)
            if name == "emoji workpieces":
                b.add(f"run {name}", "run", sc, fx.instruction)
                b.add(f"execute {name}", "execute", sc, pl, fx.program)
                b.add(f"graph dot {name}", "graph", sc, pl, "--format", "dot")
        elif timed:
            b.add(f"schedule fifo {name}", "schedule", sc, fx.timed_plan)
            b.add(f"schedule cpsat {name}", "schedule", sc, fx.timed_plan, "--solver", "cpsat",
                  "--time-limit", "2")  # fmt: skip
            b.add(f"run {name}", "run", sc, fx.instruction)
        else:
            b.add(f"run {name}", "run", sc, fx.instruction)
    # plans with huge or negative durations
    huge = _edited(plan, [(("operations", 0, "duration"), 10**30)])
    neg = _edited(plan, [(("operations", 0, "durations"), {"Robot 1": -5})])
    big = _edited(plan, [(("operations", i, "duration"), 2**62) for i in range(9)])
    for label, data in (("duration 10**30", huge), ("durations -5", neg), ("9 x 2**62", big)):
        pl = _write(b.dir / "plans" / f"{label.replace(' ', '_')}.json", _dump(data))
        b.add(f"validate --plan {label}", "validate", fx.scene, "--plan", pl)
        b.add(f"schedule fifo plan {label}", "schedule", fx.scene, pl)
        b.add(f"schedule cpsat plan {label}", "schedule", fx.scene, pl, "--solver", "cpsat",
              "--time-limit", "2")  # fmt: skip
        b.add(f"graph --solve cpsat plan {label}", "graph", fx.scene, pl, "--solve", "cpsat",
              "--time-limit", "2")  # fmt: skip
    return b.cases


BUILDERS: dict[str, Callable[[Fixtures], list[Case]]] = {
    "outputs": output_cases,
    "resume": resume_cases,
    "options": option_cases,
    "files": file_cases,
    "scenes": scene_cases,
}


def all_cases(fx: Fixtures, only: str | None = None) -> list[Case]:
    cases: list[Case] = []
    for kind, build in BUILDERS.items():
        if only is None or kind == only:
            cases.extend(build(fx))
    return cases


def interleave(cases: Sequence[Case], cap: int | None) -> list[Case]:
    """At most `cap` cases, taken round-robin over the kinds so each keeps its share."""
    if cap is None or cap >= len(cases):
        return list(cases)
    by_kind: dict[str, list[Case]] = {}
    for c in cases:
        by_kind.setdefault(c.kind, []).append(c)
    # spread each kind's pick over its whole list, not its first cases
    queues = [_spread(v, len(v)) for v in by_kind.values()]
    picked: list[Case] = []
    i = 0
    while len(picked) < cap:
        queue = queues[i % len(queues)]
        if queue:
            picked.append(queue.pop(0))
        i += 1
    return picked


def _spread(items: Sequence[Case], n: int) -> list[Case]:
    """`n` items evenly spread over `items`, in a stride order (first, middle, ...)."""
    if n >= len(items):
        order: list[int] = []
        step = len(items)
        while step >= 1 and len(order) < len(items):
            for j in range(0, len(items), step):
                if j not in order:
                    order.append(j)
            step //= 2
        return [items[j] for j in order]
    return [items[round(j * (len(items) - 1) / max(1, n - 1))] for j in range(n)]


def new_workspace() -> Path:
    return Path(tempfile.mkdtemp(prefix="imr-fuzz-"))


def remove_workspace(root: Path) -> None:
    for ro in (root / "targets").glob("*/readonly"):
        ro.chmod(0o700)
    shutil.rmtree(root, ignore_errors=True)


def quick_cases(fx: Fixtures | None = None, per_kind: int = 6) -> list[Case]:
    """About 30 cases, `per_kind` of each kind spread over its list, for a test to run with
    `run_case`. Without `fx`, a workspace is made under tempfile.mkdtemp() (it costs the
    three setup runs, a few seconds) and removed when the interpreter exits."""
    if fx is None:
        root = new_workspace()
        atexit.register(remove_workspace, root)
        fx = make_fixtures(root)
    picked: list[Case] = []
    for kind in KINDS:
        picked.extend(_spread(BUILDERS[kind](fx), per_kind))
    return picked


# ---------------------------------------------------------------------------- report


def table(results: Sequence[Result]) -> str:
    counts = Counter((r.case.kind, r.cls) for r in results)
    kinds = [k for k in KINDS if any(r.case.kind == k for r in results)]
    head = f"{'kind':<9}" + "".join(f"{c:>24}" for c in CLASSES) + f"{'total':>8}"
    lines = [head, "-" * len(head)]
    for k in [*kinds, "all"]:
        row = [sum(v for (kk, c), v in counts.items() if c == cls and k in (kk, "all"))
               for cls in CLASSES]  # fmt: skip
        lines.append(f"{k:<9}" + "".join(f"{n:>24}" for n in row) + f"{sum(row):>8}")
    return "\n".join(lines)


def _quote(argv: Sequence[str]) -> str:
    import shlex

    return " ".join(shlex.quote(a) if len(a) < 120 else shlex.quote(a[:117] + "...") for a in argv)


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    ap.add_argument("--cases", type=int, default=None, help="run at most N cases")
    ap.add_argument("--only", choices=KINDS, default=None, help="only cases of this kind")
    ap.add_argument("--out", type=Path, default=None, help="write every case here (JSON)")
    ap.add_argument("--jobs", type=int, default=2, help="cases run at once")
    ap.add_argument("--keep", action="store_true", help="keep the temporary folder")
    args = ap.parse_args(argv)
    root = new_workspace()
    started = time.monotonic()
    try:
        print(f"workspace {root}; setting up the run folders ...", flush=True)
        fx = make_fixtures(root)
        for note in fx.notes:
            print(f"warning: {note}", flush=True)
        cases = interleave(all_cases(fx, args.only), args.cases)
        print(f"{len(cases)} cases, {args.jobs} at a time", flush=True)

        def progress(n: int, r: Result) -> None:
            if r.cls != "clean":
                print(f"[{n}/{len(cases)}] {r.cls}: {r.case.kind}: {r.case.name}: "
                      f"{r.error_line}", flush=True)  # fmt: skip
            elif n % 50 == 0:
                print(f"[{n}/{len(cases)}] ...", flush=True)

        results = run_all(cases, args.jobs, progress)
        wall = time.monotonic() - started
        for problem in devices_intact():
            print(f"WARNING: {problem}", flush=True)
        bad = [r for r in results if r.cls != "clean"]
        print()
        print(table(results))
        noted = [r for r in results if r.note]
        if noted:
            print(f"\n{len(noted)} cases with a note (not counted as a class):")
        for r in noted:
            print(f"  [{r.cls}, exit {r.code}] {_quote(r.case.argv)}\n      {r.note}")
        print(f"\n{len(results)} cases in {wall:.0f} s; {len(bad)} not clean")
        for kind in KINDS:
            group = [r for r in bad if r.case.kind == kind]
            if group:
                print(f"\n{kind}:")
            for r in group:
                last = r.stderr_tail[-1] if r.stderr_tail else "(no stderr)"
                print(f"  [{r.cls}, exit {r.code}] {_quote(r.case.argv)}\n      {last}")
                if r.error_line and r.error_line != last:
                    print(f"      ({r.error_line})")
        if args.out is not None:
            doc = {
                "workspace": str(root),
                "setup_notes": fx.notes,
                "wall_s": round(wall, 1),
                "counts": dict(Counter(r.cls for r in results)),
                "cases": [r.to_json() for r in results],
            }
            args.out.write_text(json.dumps(doc, indent=2, ensure_ascii=False) + "\n")
            print(f"\nwrote {args.out}")
        return 1 if bad else 0
    finally:
        if args.keep:
            print(f"kept {root}")
        else:
            remove_workspace(root)


if __name__ == "__main__":
    raise SystemExit(main())
