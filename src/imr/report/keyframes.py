"""The report's 3D section: what `imr check3d` (or `imr run --sim3d`) found, read from the
run's check3d.json, and its keyframes (keyframes/*.png) inlined, each with its time and
what every robot was doing. Only shown when the run was checked in 3D."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from imr.report.htmlkit import data_uri, esc, missing, section, table

RESULT = "check3d.json"  # as imr.sim3d.check writes it (the report reads files only)
FOLDER = "keyframes"


def has_check3d(run_dir: Path) -> bool:
    return (run_dir / RESULT).is_file()


def _read(run_dir: Path) -> dict[str, Any] | None:
    try:
        data = json.loads((run_dir / RESULT).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) else None


def _verdict(data: dict[str, Any]) -> str:
    contacts = data.get("contact_lines") or []
    unreached = [p for r in data.get("reach") or [] for p in r.get("unreachable") or []]
    head = (
        '<p class="ok">Passed: every point is within reach and no two arms, nor an arm and a '
        "machine, come closer than the margin.</p>"
        if data.get("ok")
        else f'<p class="bad">Failed: {len(unreached)} unreachable point(s), '
        f"{len(contacts)} contact(s).</p>"
    )
    fixes = [r.get("fix") for r in data.get("reach") or [] if r.get("fix")]
    written = [
        *contacts,
        *(data.get("zone_lines") or []),
        *(p.get("line") for p in unreached),
        *fixes,
    ]
    lines = [esc(line) for line in written]
    listing = "<ul>" + "".join(f"<li>{line}</li>" for line in lines) + "</ul>" if lines else ""
    margin = float(data.get("margin_m") or 0) * 100
    note = (
        f'<p class="note">Margin {margin:.0f} cm, {data.get("samples")} sampled instants, '
        f"{float(data.get('wall_time') or 0):.1f} s. Kinematics only: no dynamics, no gripper "
        "fingers, no cables (docs/sim3d.md).</p>"
    )
    return head + listing + note


def _reach(data: dict[str, Any]) -> str:
    rows = [
        (
            r.get("robot"),
            r.get("model"),
            ", ".join(r.get("workspace") or []),
            ", ".join(r.get("reaches") or []) or "none",
        )
        for r in data.get("reach") or []
    ]
    return table(("robot", "arm", "workspace lists", "really reaches"), rows)


def _frames(run_dir: Path, data: dict[str, Any]) -> str:
    unit = "s" if data.get("seconds") else "step"
    figures = []
    for frame in data.get("keyframes") or []:
        path = run_dir / FOLDER / str(frame.get("file", ""))
        if not path.is_file() or path.parent != run_dir / FOLDER:
            continue
        t = float(frame.get("time") or 0)
        when = f"t = {t:.1f} s" if unit == "s" else f"step {t:.2f}"
        doing = "; ".join(f"{r}: {what}" for r, what in (frame.get("doing") or {}).items())
        if frame.get("contact"):
            doing = f"{frame['contact']} (in red). {doing}"
        figures.append(
            f'<figure class="keyframe"><img src="{data_uri(path)}" alt="{esc(when)}: '
            f'{esc(doing)}"><figcaption><b>{esc(when)}</b> '
            f"{esc(doing)}</figcaption></figure>"
        )
    if not figures:
        return missing("No keyframes were drawn (imr check3d RUN_DIR draws them).")
    return '<div class="keyframes">' + "".join(figures) + "</div>"


def check3d_section(run_dir: Path) -> str:
    data = _read(run_dir)
    if data is None:
        return section("check3d", "3D check", missing(f"{RESULT} is unreadable."))
    return section("check3d", "3D check", _verdict(data) + _reach(data) + _frames(run_dir, data))
