"""`imr serve`: the web app. One page (static files of this package, no build step) over
a small JSON API, each endpoint a thin wrapper over the library:

- `GET /api/examples`, `GET /api/examples/{name}`: the bundled cells;
- `POST /api/scene`: the scene checked as `imr validate` checks it, and drawn;
- `POST /api/understand`: what the planner understood of an instruction, as goal rows;
- `POST /api/jobs`: plan, schedule, generate and run from goal rows, in a worker;
  `GET /api/jobs/{id}` and `/events` (server-sent events): its progress per stage;
  `/report` and `/files.zip`: the run's report and files.

Safe by default: bodies are capped (`MAX_BODY`), nothing from a request becomes a path
(examples are looked up by name in the bundled list, jobs by their random id in the
manager), programs run only in the sandbox, errors go back as one line (`{"error": ...}`).
"""

from __future__ import annotations

import asyncio
import contextlib
import io
import json
import zipfile
from collections.abc import AsyncIterator
from importlib import resources
from pathlib import Path
from typing import Any

from starlette.applications import Starlette
from starlette.middleware import Middleware
from starlette.middleware.trustedhost import TrustedHostMiddleware
from starlette.requests import Request
from starlette.responses import HTMLResponse, JSONResponse, Response, StreamingResponse
from starlette.routing import Route

from imr import examples
from imr.errors import ImrError, InputError
from imr.goals import describe, parse_goals
from imr.goals.check import goal_problems
from imr.goals.compile import compile_goals
from imr.goals.models import GoalSpec
from imr.llm import LLM
from imr.pipeline import RunOptions
from imr.planners import get_planner
from imr.scene import parse_scene
from imr.scene.models import Scene
from imr.serve.jobs import JobManager
from imr.solvers import SOLVERS

MAX_BODY = 2_000_000  # bytes: a scene of a few hundred machines fits many times over
MAX_ENTITIES = 500  # robots, machines or workpieces in one scene: drawing grows with the square
MAX_INSTRUCTION = 4_000  # characters: reading grows faster than the length
MAX_LINKS = 5_000  # robot-machine reaches: the drawing has a line and a hull edge for each
MAX_OPERATIONS = 300  # a job's plan: its report grows with the square of its operations
STATIC = {"app.js": "text/javascript", "style.css": "text/css"}
SECURITY_HEADERS = {
    "Content-Security-Policy": "default-src 'self'; img-src 'self' data:; "
    "style-src 'self' 'unsafe-inline'; script-src 'self'; frame-ancestors 'self'",
    "X-Content-Type-Options": "nosniff",
    "Referrer-Policy": "no-referrer",
}


class BadRequest(Exception):
    def __init__(self, message: str, status: int = 400) -> None:
        super().__init__(message)
        self.status = status


def goal_rows(spec: GoalSpec) -> list[dict[str, Any]]:
    """A goal spec as the page's editable rows."""
    return [
        {
            "workpiece": g.workpiece,
            "processes": [p.type.value for p in g.processes],
            "destination": g.destination,
            "stays": g.stays,
            "onto": g.onto,
        }
        for g in spec.goals
    ]


def error(message: str, status: int = 400) -> JSONResponse:
    return JSONResponse({"error": " ".join(message.split())}, status, headers=SECURITY_HEADERS)


def ok(data: dict[str, Any], status: int = 200) -> JSONResponse:
    return JSONResponse(data, status, headers=SECURITY_HEADERS)


async def body_json(request: Request) -> dict[str, Any]:
    """The request's JSON object, read up to MAX_BODY bytes. Only `application/json`: a
    page on another site cannot send that without the browser asking this server first
    (and being refused), so it cannot drive the API from a visitor's browser."""
    kind = request.headers.get("content-type", "").split(";")[0].strip().lower()
    if kind != "application/json":
        raise BadRequest("send JSON with Content-Type: application/json", 415)
    declared = request.headers.get("content-length")
    if declared is not None and declared.isdigit() and int(declared) > MAX_BODY:
        raise BadRequest(f"the request is larger than {MAX_BODY} bytes", 413)
    chunks, size = [], 0
    async for chunk in request.stream():
        size += len(chunk)
        if size > MAX_BODY:
            raise BadRequest(f"the request is larger than {MAX_BODY} bytes", 413)
        chunks.append(chunk)
    try:
        data = json.loads(b"".join(chunks) or b"null", parse_constant=_no_constant)
    except (ValueError, RecursionError) as exc:
        raise BadRequest(f"the request is not JSON: {exc}") from None
    if not isinstance(data, dict):
        raise BadRequest("the request must be a JSON object")
    return data


def _no_constant(name: str) -> Any:
    raise ValueError(f"{name} is not a number JSON allows")


def scene_of(data: dict[str, Any]) -> Scene:
    if "scene" not in data:
        raise BadRequest("the request has no 'scene'")
    raw = data["scene"]
    for section in ("robots", "machines", "workpieces"):
        items = raw.get(section) if isinstance(raw, dict) else None
        if isinstance(items, list) and len(items) > MAX_ENTITIES:
            raise BadRequest(f"the scene has more than {MAX_ENTITIES} {section}", 413)
    scene = parse_scene(raw, "scene")
    links = sum(len(r.workspace) for r in scene.robots)
    if links > MAX_LINKS:
        raise BadRequest(
            f"the scene has {links} robot-machine reaches; the web app takes up to {MAX_LINKS} "
            "(imr run takes any size)",
            413,
        )
    return scene


def operations_of(scene: Scene, goals: GoalSpec) -> int:
    """How many operations the goals compile to (a job's size, known before it runs)."""
    try:
        return len(compile_goals(scene, goals, "goal rows").plan.operations)
    except InputError as exc:
        raise BadRequest("; ".join(exc.lines())) from None


def static_text(name: str) -> str:
    return (resources.files("imr.serve") / "static" / name).read_text(encoding="utf-8")


def create_app(
    manager: JobManager | None = None,
    llm: LLM | None = None,
    allowed_hosts: list[str] | None = None,
) -> Starlette:
    """The app; `manager` runs the jobs (one is made if not given), `llm` is the model the
    planner may ask (None: the offline paths, as everywhere), `allowed_hosts` the names a
    request's Host may carry (`imr serve` gives the loopback names, against DNS
    rebinding; None: any, as for the test client)."""
    jobs = manager or JobManager()

    def guarded(handler: Any) -> Any:
        async def endpoint(request: Request) -> Response:
            try:
                response: Response = await handler(request)
                return response
            except BadRequest as exc:
                return error(str(exc), exc.status)
            except InputError as exc:
                return error("; ".join(exc.lines()))
            except ImrError as exc:
                return error(str(exc))

        return endpoint

    async def index(request: Request) -> Response:
        return HTMLResponse(static_text("index.html"), headers=SECURITY_HEADERS)

    async def static(request: Request) -> Response:
        name = request.path_params["name"]
        if name not in STATIC:  # a fixed list: no path is ever built from the request
            return error(f"no such file: {name}", 404)
        return Response(static_text(name), media_type=STATIC[name], headers=SECURITY_HEADERS)

    async def example_list(request: Request) -> Response:
        found = []
        for name in examples.names():
            scene = parse_scene(_read_example(name, "scene.json"), name)
            found.append({"name": name, "description": scene.description or scene.name})
        return ok({"examples": found})

    async def example(request: Request) -> Response:
        name = request.path_params["name"]
        if name not in examples.names():
            return error(f"no example {name!r} (examples: {', '.join(examples.names())})", 404)
        instruction = examples.example_file(name, "instruction.txt").read_text(encoding="utf-8")
        scene = _read_example(name, "scene.json")
        return ok({"name": name, "scene": scene, "instruction": instruction.strip()})

    async def scene_check(request: Request) -> Response:
        from imr.report.svg_cell import scene_svg

        data = await body_json(request)
        try:
            scene = await asyncio.to_thread(scene_of, data)
        except InputError as exc:
            problems = [{"path": p.path, "message": p.message} for p in exc.problems]
            return ok({"ok": False, "problems": problems})
        processes = sorted(
            {o.value for m in scene.machines for o in m.operations if o.value != "transport"}
        )
        return ok(
            {
                "ok": True,
                "svg": await asyncio.to_thread(scene_svg, scene),
                "description": scene.description or scene.name or "",
                "workpieces": [w.id for w in scene.workpieces],
                "machines": [{"id": m.id, "kind": m.kind.value} for m in scene.machines],
                "processes": processes,
            }
        )

    async def understand(request: Request) -> Response:
        data = await body_json(request)
        instruction = str(data.get("instruction") or "").strip()
        if not instruction:
            raise BadRequest("write an instruction first")
        if len(instruction) > MAX_INSTRUCTION:
            raise BadRequest(f"the instruction is longer than {MAX_INSTRUCTION} characters", 413)
        scene = await asyncio.to_thread(scene_of, data)
        planner = get_planner("auto", llm, 2)
        try:
            planned = await asyncio.to_thread(planner.plan, scene, instruction)
        except ImrError as exc:
            hints = list(getattr(exc, "hints", ()))
            lines = exc.lines() if isinstance(exc, InputError) else [str(exc)]
            readings = [
                {
                    "wording": r.wording,
                    "unused": list(r.unused),
                    "goals": goal_rows(r.goals),
                    "lines": describe(scene, r.goals),
                }
                for r in getattr(exc, "readings", ())
            ]
            error = " ".join("; ".join(lines).split())
            return ok({"ok": False, "error": error, "hints": hints, "readings": readings})
        if planned.goals is None:
            return ok({"ok": False, "error": "the planner stated no goals", "hints": []})
        return ok(
            {"ok": True, "goals": goal_rows(planned.goals), "lines": describe(scene, planned.goals)}
        )

    async def submit(request: Request) -> Response:
        data = await body_json(request)
        scene = await asyncio.to_thread(scene_of, data)
        rows = data.get("goals")
        if not isinstance(rows, list) or not rows:
            raise BadRequest("give at least one goal row")
        goals = parse_goals([_goal(row, i) for i, row in enumerate(rows)], "goal rows")
        wrong = goal_problems(scene, goals)
        if wrong:  # said now, before a worker is taken
            raise BadRequest("; ".join(str(p) for p in wrong))
        size = await asyncio.to_thread(operations_of, scene, goals)
        if size > MAX_OPERATIONS:
            raise BadRequest(
                f"the plan has {size} operations; the web app runs up to {MAX_OPERATIONS} "
                "(imr run takes any size)",
                413,
            )
        solver = str(data.get("solver") or "fifo")
        if solver not in SOLVERS:
            raise BadRequest(f"no solver {solver!r} (solvers: {', '.join(SOLVERS)})")
        job = jobs.submit(scene, goals, RunOptions(solver=solver, llm=llm))
        if job is None:
            raise BadRequest("the server is busy with other runs: try again in a moment", 503)
        return ok({"job": job.id}, 202)

    def job_of(request: Request) -> Any:
        job = jobs.get(request.path_params["job"])
        if job is None:
            raise BadRequest("no such job (it may have been cleared)", 404)
        return job

    async def job_state(request: Request) -> Response:
        return ok(job_of(request).to_json())

    async def job_events(request: Request) -> Response:
        job = job_of(request)

        async def stream() -> Any:
            """Each change, as it happens; a heartbeat every 15 s. It waits on the event
            loop, so open streams hold no thread."""
            seen, quiet = -1, 0.0
            while True:
                if job.version != seen or quiet >= 15.0:
                    seen, quiet = job.version, 0.0
                    state = job.to_json()
                    yield f"data: {json.dumps(state)}\n\n"
                    if state["state"] in ("done", "failed"):
                        return
                await asyncio.sleep(0.2)
                quiet += 0.2

        headers = {"Cache-Control": "no-cache", **SECURITY_HEADERS}
        return StreamingResponse(stream(), media_type="text/event-stream", headers=headers)

    async def job_report(request: Request) -> Response:
        job = job_of(request)
        if not job.finished:
            return error("the report is not written yet", 404)
        try:
            text = (job.directory / "report.html").read_text(encoding="utf-8")
        except OSError:
            return error("the report is not there (the run may have been cleared)", 404)
        headers = {k: v for k, v in SECURITY_HEADERS.items() if k != "Content-Security-Policy"}
        return HTMLResponse(text, headers=headers)

    async def job_files(request: Request) -> Response:
        job = job_of(request)
        if not job.finished:
            return error("the run's files are not written yet", 404)
        try:
            content = await asyncio.to_thread(_zip, job.directory, job.id)
        except OSError:
            return error("the run's files are not there (the run may have been cleared)", 404)
        headers = {
            "Content-Disposition": f'attachment; filename="imr-run-{job.id}.zip"',
            **SECURITY_HEADERS,
        }
        return Response(content, media_type="application/zip", headers=headers)

    routes = [
        Route("/", index),
        Route("/static/{name}", static),
        Route("/api/examples", guarded(example_list)),
        Route("/api/examples/{name}", guarded(example)),
        Route("/api/scene", guarded(scene_check), methods=["POST"]),
        Route("/api/understand", guarded(understand), methods=["POST"]),
        Route("/api/jobs", guarded(submit), methods=["POST"]),
        Route("/api/jobs/{job}", guarded(job_state)),
        Route("/api/jobs/{job}/events", guarded(job_events)),
        Route("/api/jobs/{job}/report", guarded(job_report)),
        Route("/api/jobs/{job}/files.zip", guarded(job_files)),
    ]

    @contextlib.asynccontextmanager
    async def lifespan(app: Starlette) -> AsyncIterator[None]:
        yield
        await asyncio.to_thread(jobs.close)

    middleware = []
    if allowed_hosts is not None:
        middleware.append(Middleware(TrustedHostMiddleware, allowed_hosts=allowed_hosts))
    app = Starlette(routes=routes, lifespan=lifespan, middleware=middleware)
    app.state.jobs = jobs
    return app


def _zip(directory: Path, job_id: str) -> bytes:
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as archive:
        for path in sorted(directory.iterdir()):
            if path.is_file():
                archive.write(path, f"imr-run-{job_id}/{path.name}")
    return buffer.getvalue()


def _read_example(name: str, filename: str) -> Any:
    return json.loads(examples.example_file(name, filename).read_text(encoding="utf-8"))


def _goal(row: Any, i: int) -> dict[str, Any]:
    """A page's goal row as a goal: processes by name, machines left to the router."""
    if not isinstance(row, dict):
        raise BadRequest(f"goal row {i + 1} is not an object")
    processes = row.get("processes") or []
    if not isinstance(processes, list):
        raise BadRequest(f"goal row {i + 1}: 'processes' must be a list")
    return {
        "workpiece": row.get("workpiece"),
        "processes": [{"type": p, "machine": None} for p in processes],
        "destination": row.get("destination") or None,
        "stays": bool(row.get("stays")),
        "onto": row.get("onto") or None,
    }
