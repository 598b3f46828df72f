"""`imr serve`: the HTTP API through the framework's test client, and the page in a real
headless Chromium (tests/conftest.py's `browser`) against a real server on 127.0.0.1:
load the polishing example, edit a goal row, run it, see the goal reached."""

from __future__ import annotations

import io
import json
import os
import socket
import threading
import time
import zipfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from starlette.testclient import TestClient
from typer.testing import CliRunner

from imr.cli import app as cli
from imr.serve import JobManager, create_app
from imr.serve.app import MAX_BODY
from tests.conftest import ROOT


@pytest.fixture(scope="module")
def client() -> Iterator[TestClient]:
    with TestClient(create_app(JobManager(workers=2))) as test_client:
        yield test_client


@pytest.fixture(scope="module")
def polishing(client: TestClient) -> dict[str, Any]:
    answer = client.get("/api/examples/polishing")
    assert answer.status_code == 200
    data: dict[str, Any] = answer.json()
    return data


def finished(client: TestClient, job: str) -> dict[str, Any]:
    states = []
    with client.stream("GET", f"/api/jobs/{job}/events") as stream:
        for line in stream.iter_lines():
            if line.startswith("data: "):
                states.append(json.loads(line.removeprefix("data: ")))
    assert states and states[-1]["state"] in ("done", "failed")
    last: dict[str, Any] = states[-1]
    return last | {"_seen": states}


def test_the_page_and_its_files_are_served_and_nothing_else(client: TestClient) -> None:
    page = client.get("/")
    assert page.status_code == 200 and 'id="run"' in page.text
    assert "Content-Security-Policy" in page.headers
    assert client.get("/static/app.js").headers["content-type"].startswith("text/javascript")
    assert client.get("/static/index.html").status_code == 404  # only the listed files
    assert client.get("/static/..%2F..%2Fpyproject.toml").status_code == 404
    assert client.get("/api/examples/..%2Fexamples").status_code == 404


def test_a_scene_is_checked_and_drawn(client: TestClient, polishing: dict[str, Any]) -> None:
    good = client.post("/api/scene", json={"scene": polishing["scene"]}).json()
    assert good["ok"] and good["svg"].startswith("<svg") and good["processes"] == ["polish"]
    bad_scene = {**polishing["scene"], "machines": polishing["scene"]["machines"] * 2}
    bad = client.post("/api/scene", json={"scene": bad_scene}).json()
    assert not bad["ok"] and any("duplicate" in p["message"] for p in bad["problems"])
    assert all(p["path"] for p in bad["problems"])


def test_names_from_a_scene_are_escaped_in_the_drawing(
    client: TestClient, polishing: dict[str, Any]
) -> None:
    scene = json.loads(json.dumps(polishing["scene"]))
    scene["name"] = "<script>alert(1)</script>"
    scene["robots"][0]["id"] = "R<img src=x onerror=alert(1)>"
    answer = client.post("/api/scene", json={"scene": scene}).json()
    assert answer["ok"]
    assert "<img" not in answer["svg"] and "<script" not in answer["svg"]
    assert "&lt;img" in answer["svg"]  # the name is there, as text


def test_bad_requests_get_one_line(client: TestClient, polishing: dict[str, Any]) -> None:
    as_json = {"content-type": "application/json"}
    nope = client.post("/api/scene", content=b"{nope", headers=as_json).json()
    assert nope["error"].startswith("the request is not JSON")
    plain = client.post(
        "/api/scene", content=b'{"scene": {}}', headers={"content-type": "text/plain"}
    )
    assert plain.status_code == 415  # no simple cross-site request reaches the API
    assert client.post("/api/scene", json=[1, 2]).status_code == 400
    deep = client.post("/api/scene", content=b"[" * 100_000 + b"]" * 100_000, headers=as_json)
    assert deep.status_code == 400
    nan = client.post("/api/scene", content=b'{"scene": {"x": NaN}}', headers=as_json)
    assert nan.status_code == 400 and "NaN" in nan.json()["error"]
    big = client.post("/api/scene", content=b" " * (MAX_BODY + 1), headers=as_json)
    assert big.status_code == 413 and "larger" in big.json()["error"]
    many = {**polishing["scene"], "workpieces": [{"id": f"P{i}", "type": "x"} for i in range(501)]}
    assert client.post("/api/scene", json={"scene": many}).status_code == 413
    long = client.post(
        "/api/understand", json={"scene": polishing["scene"], "instruction": "x" * 5000}
    )
    assert long.status_code == 413
    rows = client.post("/api/jobs", json={"scene": polishing["scene"], "goals": []})
    assert rows.status_code == 400 and "goal row" in rows.json()["error"]
    wrong = client.post(
        "/api/jobs",
        json={"scene": polishing["scene"], "goals": [{"workpiece": "W9", "processes": []}]},
    )
    assert wrong.status_code == 400 and "W9" in wrong.json()["error"]
    assert client.get("/api/jobs/0123456789abcdef").status_code == 404


def test_an_unsure_instruction_comes_back_with_readings_that_run(
    client: TestClient, polishing: dict[str, Any]
) -> None:
    scene = polishing["scene"]
    unsure = client.post(
        "/api/understand",
        json={"scene": scene, "instruction": "W2 wants a polish, then the conveyor belt pls"},
    ).json()
    assert unsure["ok"] is False and unsure["readings"], unsure
    first = unsure["readings"][0]
    assert first["wording"] and first["lines"]
    assert [g["workpiece"] for g in first["goals"]] == ["W2"]
    job = client.post("/api/jobs", json={"scene": scene, "goals": first["goals"]})
    assert job.status_code == 202
    state = finished(client, job.json()["job"])
    assert state["state"] == "done" and state["summary"]["ok"], state


def test_understanding_then_a_job_with_an_edited_row(
    client: TestClient, polishing: dict[str, Any]
) -> None:
    scene = polishing["scene"]
    understood = client.post(
        "/api/understand", json={"scene": scene, "instruction": polishing["instruction"]}
    ).json()
    assert understood["ok"] and [g["workpiece"] for g in understood["goals"]] == ["W1", "W2", "W3"]
    rows = understood["goals"]
    rows[2] = {**rows[2], "processes": [], "destination": None, "stays": True}  # W3 stays
    job = client.post("/api/jobs", json={"scene": scene, "goals": rows, "solver": "cpsat"})
    assert job.status_code == 202
    state = finished(client, job.json()["job"])
    assert state["state"] == "done", state["error"]
    assert state["summary"]["ok"] and all("W3" not in g for g in state["summary"]["goal"])
    assert set(state["stages"].values()) == {"done"}
    # every stage's start and end was published; which of them a stream sees depends on
    # when it connects, so the count is read from the job itself
    job_record = client.app.state.jobs.get(state["job"])  # type: ignore[attr-defined]
    assert job_record.version >= 2 * len(state["stages"])
    report = client.get(state["report"])
    assert report.status_code == 200 and "imr run report" in report.text
    archive = zipfile.ZipFile(io.BytesIO(client.get(state["download"]).content))
    assert any(name.endswith("/plan.json") for name in archive.namelist())


def test_a_refused_instruction_says_why_in_one_line(
    client: TestClient, polishing: dict[str, Any]
) -> None:
    answer = client.post(
        "/api/understand", json={"scene": polishing["scene"], "instruction": "frobnicate W1"}
    ).json()
    assert not answer["ok"] and "\n" not in answer["error"] and answer["error"]


def test_several_jobs_run_at_once(client: TestClient, polishing: dict[str, Any]) -> None:
    rows = client.post(
        "/api/understand",
        json={"scene": polishing["scene"], "instruction": polishing["instruction"]},
    ).json()["goals"]
    jobs = [
        client.post("/api/jobs", json={"scene": polishing["scene"], "goals": rows}).json()["job"]
        for _ in range(3)
    ]
    assert len(set(jobs)) == 3
    assert all(finished(client, job)["state"] == "done" for job in jobs)


def test_only_loopback_names_reach_the_app_it_serves() -> None:
    """`imr serve` lets only loopback Host names in (a page on a rebound DNS name cannot)."""
    guarded = create_app(JobManager(workers=1), allowed_hosts=["127.0.0.1", "localhost"])
    with TestClient(guarded, base_url="http://127.0.0.1:8300") as local:
        assert local.get("/api/examples").status_code == 200
    with TestClient(guarded, base_url="http://evil.example:8300") as rebound:
        assert rebound.get("/api/examples").status_code == 400


def test_a_full_backlog_is_refused_and_names_with_dollars_run(
    polishing: dict[str, Any],
) -> None:
    manager = JobManager(workers=1)
    manager.backlog = 0
    with TestClient(create_app(manager)) as busy:
        rows = [{"workpiece": "W1", "processes": ["polish"], "destination": "Conveyor belt"}]
        refused = busy.post("/api/jobs", json={"scene": polishing["scene"], "goals": rows})
        assert refused.status_code == 503 and "busy" in refused.json()["error"]
    scene = json.loads(json.dumps(polishing["scene"]).replace('"W1"', '"W$\\\\frac{1$"'))
    with TestClient(create_app(JobManager(workers=1))) as client:
        rows = [
            {"workpiece": "W$\\frac{1$", "processes": ["polish"], "destination": "Conveyor belt"}
        ]
        job = client.post("/api/jobs", json={"scene": scene, "goals": rows})
        assert job.status_code == 202, job.json()
        state = finished(client, job.json()["job"])
        assert state["state"] == "done", state["error"]


def test_serve_refuses_a_remote_address_unless_asked() -> None:
    answer = CliRunner().invoke(cli, ["serve", "--host", "0.0.0.0"])
    assert answer.exit_code == 1 and "--allow-remote" in answer.output


# -- the page in a real browser ------------------------------------------------------------

# The README's screenshot: taken by the browser test below. Refresh it with
# `IMR_REFRESH_SCREENSHOT=1 .venv/bin/pytest tests/serve/test_serve.py -k page_runs`; otherwise
# the test writes its screenshot to a temporary directory and checks that one.
SCREENSHOT = ROOT / "docs" / "serve.png"


@pytest.fixture(scope="module")
def server() -> Iterator[str]:
    """The app under uvicorn on a free port of 127.0.0.1, in a thread."""
    import uvicorn

    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    config = uvicorn.Config(create_app(JobManager(workers=2)), host="127.0.0.1", port=port,
                            log_level="warning", lifespan="on")  # fmt: skip
    running = uvicorn.Server(config)
    thread = threading.Thread(target=running.run, daemon=True)
    thread.start()
    deadline = time.monotonic() + 20
    while not running.started:
        assert time.monotonic() < deadline, "the server did not start"
        time.sleep(0.05)
    yield f"http://127.0.0.1:{port}"
    running.should_exit = True
    thread.join(timeout=10)


def test_the_page_runs_the_polishing_example_with_an_edited_goal_row(
    browser: Any, server: str, tmp_path: Path
) -> None:
    page = browser.new_page(viewport={"width": 1280, "height": 900})
    errors: list[str] = []
    elsewhere: list[str] = []
    page.on("pageerror", lambda exc: errors.append(str(exc)))
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("request", lambda r: None if r.url.startswith(server) else elsewhere.append(r.url))
    page.on("response", lambda r: errors.append(f"{r.status} {r.url}") if r.status >= 400 else None)
    page.goto(server + "/")
    page.wait_for_selector("#example-select option[value='polishing']", state="attached")
    page.select_option("#example-select", "polishing")
    page.click("#load-example")
    page.wait_for_selector("#cell svg")
    assert "polish" in page.input_value("#instruction").lower()
    page.click("#understand")
    page.wait_for_selector(".goal-row[data-workpiece='W3']")
    assert page.locator(".goal-row").count() == 3
    row = page.locator(".goal-row[data-workpiece='W3']")
    row.locator(".process[data-process='polish']").uncheck()
    row.locator(".destination").select_option("")
    row.locator(".stays").check()  # W3 now stays on the pallet
    page.click("#run")
    page.wait_for_function(
        "() => /goal reached|error|failed/.test(document.querySelector('#outcome').textContent"
        " + document.querySelector('#run-error').textContent)",
        timeout=90_000,
    )
    outcome = page.text_content("#outcome") or ""
    assert "goal reached 4/4" in outcome, (outcome, page.text_content("#run-error"))
    assert page.locator("#stages li.done").count() == 6
    assert page.get_attribute("#download", "href", timeout=5_000)
    page.wait_for_function("() => document.querySelector('#report').contentDocument"
                           " && document.querySelector('#report').contentDocument"
                           ".querySelector('#verdict')", timeout=30_000)  # fmt: skip
    verdict = page.frame_locator("#report").locator("#verdict").text_content() or ""
    assert "goal reached 4/4" in verdict
    shot = SCREENSHOT if os.environ.get("IMR_REFRESH_SCREENSHOT") else tmp_path / "serve.png"
    page.screenshot(path=str(shot), full_page=False)
    assert errors == [] and elsewhere == [], (errors, elsewhere)
    page.close()
    _check_not_blank(shot)


def _check_not_blank(path: Path) -> None:
    from PIL import Image

    with Image.open(path) as image:
        colours = image.convert("RGB").getcolors(maxcolors=1 << 20) or []
    assert len(colours) > 50, f"the screenshot {path} is (nearly) blank"
    biggest = max(count for count, _ in colours)
    assert biggest < 0.95 * sum(count for count, _ in colours), "one colour fills the page"


def _example_page(browser: Any, server: str, name: str) -> tuple[Any, list[str]]:
    """The page with the bundled example `name` loaded, and the list its errors go to."""
    page = browser.new_page(viewport={"width": 1280, "height": 900})
    errors: list[str] = []
    page.on("pageerror", lambda exc: errors.append(str(exc)))
    page.goto(server + "/")
    page.wait_for_selector(f"#example-select option[value='{name}']", state="attached")
    page.select_option("#example-select", name)
    page.click("#load-example")
    page.wait_for_selector("#cell svg")
    return page, errors


def test_the_page_prefills_reading_1_of_an_unsure_instruction_and_switches_readings(
    browser: Any, server: str, tmp_path: Path
) -> None:
    page, errors = _example_page(browser, server, "polishing")
    page.fill("#instruction", "W2 wants a polish, then the conveyor belt pls")
    page.click("#understand")
    page.wait_for_selector("#readings button.reading")
    assert "needs checking" in page.inner_text("#readings")
    rows = page.locator("#goal-rows .goal-row")
    assert [rows.nth(i).get_attribute("data-workpiece") for i in range(rows.count())] == ["W2"]
    assert page.inner_text("#understand-error").strip() == ""
    shot = tmp_path / "readings.png"
    page.screenshot(path=str(shot), full_page=False)
    if os.environ.get("IMR_SCREENSHOT_DIR"):
        page.screenshot(path=os.path.join(os.environ["IMR_SCREENSHOT_DIR"], "readings.png"))
    assert shot.stat().st_size > 10_000
    assert errors == []


def test_the_page_speaks_seconds_for_a_timed_cell_and_describes_an_uploaded_scene(
    browser: Any, server: str, tmp_path: Path
) -> None:
    page, errors = _example_page(browser, server, "timed-cell")
    page.click("#understand")
    page.wait_for_selector(".goal-row[data-workpiece='W2']")
    page.click("#run")
    page.wait_for_function(
        "() => /goal reached|error|failed/.test(document.querySelector('#outcome').textContent"
        " + document.querySelector('#run-error').textContent)",
        timeout=90_000,
    )
    outcome = page.text_content("#outcome") or ""
    assert "cycle time 67 s" in outcome and "steps" not in outcome, outcome
    # the drawing's labels are centred under their boxes, as in the report
    anchors = page.eval_on_selector_all(
        "#cell svg text.m-label", "els => els.map(e => getComputedStyle(e).textAnchor)"
    )
    assert anchors and set(anchors) == {"middle"}
    own = tmp_path / "own.json"
    scene = json.loads((ROOT / "tests" / "data" / "planner" / "bracket_cell.json").read_text())
    own.write_text(json.dumps(scene))
    page.set_input_files("#scene-file", str(own))
    page.wait_for_function(
        "() => document.querySelector('#example-description').textContent.includes('Brackets')"
    )
    assert errors == []


def test_the_web_app_bounds_work_not_only_bytes(client: TestClient) -> None:
    """A scene under the byte and entity caps can still be too much to draw or run."""
    machines: list[dict[str, Any]] = [{"id": f"M{i}", "kind": "pallet"} for i in range(120)]
    machines[0]["workpieces"] = [f"P{i}" for i in range(400)]
    robots = [
        {"id": f"R{i}", "devices": ["vacuum_gripper", "handheld_camera"],
         "workspace": [m["id"] for m in machines]}
        for i in range(60)
    ]  # fmt: skip
    wide = {"robots": robots, "machines": machines,
            "workpieces": [{"id": f"P{i}", "type": "x"} for i in range(400)]}  # fmt: skip
    drawn = client.post("/api/scene", json={"scene": wide})
    assert drawn.status_code == 413 and "robot-machine reaches" in drawn.json()["error"]
    small = {**wide, "robots": [{**robots[0], "workspace": ["M0", "M1"]}]}
    rows = [{"workpiece": f"P{i}", "destination": "M1"} for i in range(400)]
    job = client.post("/api/jobs", json={"scene": small, "goals": rows})
    assert job.status_code == 413 and "the web app runs up to" in job.json()["error"]
