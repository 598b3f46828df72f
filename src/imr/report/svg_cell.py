"""The cell as inline SVG: machines as boxes, robots as discs with their reach (a shaded
hull over the machines of their workspace, and a dashed line to each), workpieces as
small discs on the machine they are on or beside the robot that holds them."""

from __future__ import annotations

import itertools
from collections import Counter, defaultdict
from dataclasses import dataclass
from functools import cached_property
from typing import Any

from imr.report.htmlkit import esc, slug
from imr.report.layout import (
    ROBOT_COLOURS,
    WORKPIECE_COLOURS,
    XY,
    CellLayout,
    Frame,
    cell_layout,
    colour,
    convex_hull,
    frame,
)
from imr.report.states import ROBOT, StepState
from imr.scene.models import Scene

WP_R, WP_GAP, PER_ROW = 8.0, 20.0, 5
ROW_GAP = 32.0  # a disc and its label below it
MAX_ROWS = 4  # rows of discs a machine's box shows; parts beyond are kept out of sight
HIDDEN = (-1000.0, -1000.0)  # where a disc out of sight goes
CHAR_W = 6.2  # px per character of a 10 px label


@dataclass
class CellDrawing:
    scene: Scene
    states: list[StepState]

    @cached_property
    def layout(self) -> CellLayout:
        return cell_layout(self.scene)

    @cached_property
    def frame(self) -> Frame:
        return frame(self.layout.points())

    @cached_property
    def box(self) -> dict[str, tuple[float, float]]:
        """Width and height of each machine's box: room for the most it ever holds."""
        most = self.most
        return {
            m: (
                max(104.0, min(most[m], PER_ROW) * self.gap + 24),
                42.0 + min((most[m] - 1) // PER_ROW + 1, MAX_ROWS) * ROW_GAP,
            )
            for m in most
        }

    @cached_property
    def most(self) -> dict[str, int]:
        """The most workpieces each machine holds at once, over all the states."""
        most = {m.id: max(len(m.workpieces), 1) for m in self.scene.machines}
        if self.states:  # counted once, then followed through each state's changes
            now = Counter(self.states[0].location.values())
            for m in most:
                most[m] = max(most[m], now[m])
            before = self.states[0].location
            for s in self.states[1:]:
                for wid in s.changed:
                    old, new = before.get(wid, ""), s.location.get(wid, "")
                    if old != new:
                        now[old] -= 1
                        now[new] += 1
                        if new in most:
                            most[new] = max(most[new], now[new])
                before = s.location
        return most

    @cached_property
    def gap(self) -> float:
        """Room between two workpiece discs side by side: enough for their labels."""
        longest = max((len(w.id) for w in self.scene.workpieces), default=1)
        return max(WP_GAP, CHAR_W * longest + 8)

    def robot_colour(self, rid: str) -> str:
        return colour(ROBOT_COLOURS, [r.id for r in self.scene.robots].index(rid))

    @cached_property
    def _wp_index(self) -> dict[str, int]:
        return {w.id: i for i, w in enumerate(self.scene.workpieces)}

    def wp_colour(self, wid: str) -> str:
        return colour(WORKPIECE_COLOURS, self._wp_index[wid])

    def machine_px(self, mid: str) -> XY:
        return self.frame.px(self.layout.machines[mid])

    def robot_px(self, rid: str) -> XY:
        return self.frame.px(self.layout.robots[rid])

    def markers(self, state: StepState) -> dict[str, XY]:
        """Where each workpiece's disc goes in this state (in the scene's order)."""
        out: dict[str, XY] = {}
        groups: dict[str, list[str]] = {}
        for w in self.scene.workpieces:
            groups.setdefault(state.location.get(w.id, ""), []).append(w.id)
        for where, members in groups.items():
            for i, wid in enumerate(members):
                out[wid] = self._disc_xy(where, i, len(members))
        return out

    @cached_property
    def moves(self) -> list[dict[str, list[Any]]]:
        """For each state, the discs it moves or fills: [x, y, fill] by workpiece (the
        first state places them all). A workpiece keeps its place on a machine while it
        stays there, taking the first free one when it arrives, so one part leaving a
        full pallet moves one disc, not all the others."""
        out: list[dict[str, list[Any]]] = []
        place: dict[str, tuple[str, int]] = {}
        taken: dict[str, set[int]] = defaultdict(set)
        for k, s in enumerate(self.states):
            wids = [w.id for w in self.scene.workpieces] if k == 0 else sorted(s.changed)
            delta: dict[str, list[Any]] = {}
            for wid in wids:
                where = s.location.get(wid, "")
                if wid in place and place[wid][0] != where:
                    taken[place[wid][0]].discard(place[wid][1])
                    del place[wid]
                if wid not in place:
                    slot = next(i for i in itertools.count() if i not in taken[where])
                    taken[where].add(slot)
                    place[wid] = (where, slot)
                x, y = self._slot_xy(where, place[wid][1])
                delta[wid] = [round(x, 1), round(y, 1), self.fill(s, wid)]
            out.append(delta)
        return out

    def _slot_xy(self, where: str, i: int) -> XY:
        return self._disc_xy(where, i, self.most.get(where, 1))

    def _disc_xy(self, where: str, i: int, n: int) -> XY:
        """Disc `i` of `n` at `where`: in a machine's box, rows of PER_ROW from under its
        name, at most MAX_ROWS of them (a part in a later place is kept out of sight:
        a box of a hundred parts would not fit the drawing, and its caption says so);
        in a row beside a robot; top left if nowhere."""
        if where in self.layout.machines:
            if i >= PER_ROW * MAX_ROWS:
                return HIDDEN
            x, y = self.machine_px(where)
            top = y - self.box[where][1] / 2
            across = min(n, PER_ROW)
            return (x - (across - 1) * self.gap / 2 + (i % PER_ROW) * self.gap,
                    top + 40 + (i // PER_ROW) * ROW_GAP)  # fmt: skip
        if where.startswith(ROBOT) and where[len(ROBOT) :] in self.layout.robots:
            x, y = self.robot_px(where[len(ROBOT) :])
            return (x + 24 + i * self.gap, y - 18)
        return (14 + i * self.gap, 14.0)

    def fill(self, state: StepState, wid: str) -> str:
        return self._colours[wid] if state.states.get(wid) else "#ffffff"

    @cached_property
    def _colours(self) -> dict[str, str]:
        return {w.id: self.wp_colour(w.id) for w in self.scene.workpieces}

    def svg(self, state: StepState | None, element_id: str) -> str:
        f = self.frame
        parts = [
            f'<svg id="{element_id}" class="cell" xmlns="http://www.w3.org/2000/svg" '
            f'viewBox="0 0 {f.width:.0f} {f.height:.0f}" width="{f.width:.0f}" '
            f'height="{f.height:.0f}" role="img" aria-label="cell layout">',
            CELL_STYLE,
        ]
        parts += [self._reach(r.id, r.workspace) for r in self.scene.robots]
        parts += [self._zone(z.id, z.machines) for z in self.scene.zones]
        parts.append('<g class="activity"></g>')
        parts += [self._machine(m.id, m.kind.value) for m in self.scene.machines]
        parts += [self._robot(r.id) for r in self.scene.robots]
        if state is not None:
            at = self.markers(state)
            if self.states and state is self.states[0]:  # where the slider's frames start
                at = {w: (m[0], m[1]) for w, m in self.moves[0].items()}
            for w in self.scene.workpieces:
                x, y = at[w.id]
                parts.append(
                    f'<g class="wp" data-wp="{esc(w.id)}" transform="translate({x:.1f},{y:.1f})">'
                    f"<title>{esc(w.id)} ({esc(w.type)})</title>"
                    f'<circle r="{WP_R}" fill="{self.fill(state, w.id)}" '
                    f'stroke="{self.wp_colour(w.id)}" stroke-width="2.5"/>'
                    f'<text y="{WP_R + 11}" class="wp-label">{esc(w.id)}</text></g>'
                )
        parts.append("</svg>")
        return "\n".join(parts)

    def _reach(self, rid: str, workspace: list[str]) -> str:
        c = self.robot_colour(rid)
        robot = self.robot_px(rid)
        reach = [self.machine_px(m) for m in workspace if m in self.layout.machines]
        hull = convex_hull([robot, *reach])
        out = [f'<g class="reach" data-robot="{esc(rid)}">']
        if len(hull) >= 2:
            pts = " ".join(f"{x:.1f},{y:.1f}" for x, y in hull)
            out.append(
                f'<polygon points="{pts}" fill="{c}" fill-opacity="0.10" stroke="{c}" '
                'stroke-opacity="0.10" stroke-linejoin="round" stroke-width="30"/>'
            )
        for x, y in reach:
            out.append(
                f'<line x1="{robot[0]:.1f}" y1="{robot[1]:.1f}" x2="{x:.1f}" y2="{y:.1f}" '
                f'stroke="{c}" stroke-width="2" stroke-dasharray="6 4"/>'
            )
        return "".join(out) + "</g>"

    def _zone(self, zid: str, machines: list[str]) -> str:
        """An interference zone: a dashed red frame around its machines, named above."""
        boxes = [(self.machine_px(m), self.box[m]) for m in machines if m in self.layout.machines]
        if not boxes:
            return ""
        pad = 12
        left = min(x - w / 2 for (x, _), (w, _) in boxes) - pad
        right = max(x + w / 2 for (x, _), (w, _) in boxes) + pad
        top = min(y - h / 2 for (_, y), (_, h) in boxes) - pad - 6
        bottom = max(y + h / 2 for (_, y), (_, h) in boxes) + pad + 10
        return (
            f'<g class="zone" data-zone="{esc(zid)}"><title>interference zone {esc(zid)}: '
            f"one robot at a time in {esc(', '.join(machines))}</title>"
            f'<rect x="{left:.1f}" y="{top:.1f}" width="{right - left:.1f}" '
            f'height="{bottom - top:.1f}" rx="10" fill="#e53935" fill-opacity="0.06" '
            'stroke="#e53935" stroke-width="2" stroke-dasharray="8 5"/>'
            f'<text x="{(left + right) / 2:.1f}" y="{top - 4:.1f}" class="z-label" '
            f'fill="#c62828" text-anchor="middle" font-size="11">zone: {esc(zid)}</text></g>'
        )

    def _machine(self, mid: str, kind: str) -> str:
        (x, y), (w, h) = self.machine_px(mid), self.box[mid]
        m = self.scene.machines_by_id[mid]
        cap = "∞" if m.capacity is None else str(m.capacity)
        name = mid if len(mid) <= 22 else mid[:21] + "…"
        return (
            f'<g class="machine" data-machine="{esc(mid)}"><title>{esc(mid)}: {esc(kind)}, '
            f"hosts {esc(', '.join(o.value for o in m.operations))}, capacity {cap}</title>"
            f'<rect x="{x - w / 2:.1f}" y="{y - h / 2:.1f}" width="{w:.0f}" height="{h:.0f}" '
            'rx="7" fill="#f5f5f5" stroke="#616161" stroke-width="1.5"/>'
            f'<text x="{x:.1f}" y="{y - h / 2 + 14:.1f}" class="m-label">{esc(name)}</text>'
            f'<text x="{x:.1f}" y="{y + h / 2 + 13:.1f}" class="m-kind">{esc(kind)} · cap {cap}'
            f"{esc(self.crowded(mid))}</text></g>"
        )

    def crowded(self, mid: str) -> str:
        """Said under a box that holds more parts than it draws."""
        shown = PER_ROW * MAX_ROWS
        most = self.most.get(mid, 1)
        return f" · up to {most} parts, {shown} drawn" if most > shown else ""

    def _robot(self, rid: str) -> str:
        x, y = self.robot_px(rid)
        c = self.robot_colour(rid)
        r = self.scene.robots_by_id[rid]
        devices = ", ".join(d.value for d in r.devices) or "no devices"
        return (
            f'<g class="robot" data-robot="{esc(rid)}"><title>{esc(rid)}: {esc(devices)}</title>'
            f'<circle cx="{x:.1f}" cy="{y:.1f}" r="17" fill="{c}" stroke="#212121"/>'
            f'<text x="{x:.1f}" y="{y + 4:.1f}" class="r-short">{esc(short(rid))}</text>'
            f'<text x="{x:.1f}" y="{y - 23:.1f}" class="r-label">{esc(rid)}</text>'
            f'<text x="{x:.1f}" y="{y + 31:.1f}" class="r-hold" data-key="{slug(rid)}"></text>'
            "</g>"
        )

    def activity(
        self, state: StepState, ops: dict[str, dict[str, Any]], allocation: dict[str, str]
    ) -> list[list[Any]]:
        """Lines from each robot at work in this step to the machines its operation uses."""
        lines: list[list[Any]] = []
        for op in state.running:
            robot, info = allocation.get(op), ops.get(op) or {}
            if robot not in self.layout.robots:
                continue
            rx, ry = self.robot_px(robot)
            for m in (info.get("machine_1"), info.get("machine_2")):
                if m in self.layout.machines:
                    x, y = self.machine_px(m)
                    lines.append(
                        [
                            round(rx, 1),
                            round(ry, 1),
                            round(x, 1),
                            round(y, 1),
                            self.robot_colour(robot),
                        ]
                    )
        return lines


def short(name: str) -> str:
    """'Robot 2' -> 'R2': a label that fits in a disc."""
    words = name.split()
    if len(words) > 1 and words[-1].isdigit():
        return words[0][0].upper() + words[-1]
    return name[:3]


#: The drawing's own text styles, so that it reads the same in the report, the web app and
#: on its own (labels centred under their boxes, not starting at the centre).
CELL_STYLE = (
    "<style>"
    ".cell text{font-family:system-ui,'DejaVu Sans',sans-serif}"
    ".cell .m-label{font-size:11px;font-weight:600;text-anchor:middle}"
    ".cell .m-kind,.cell .r-label,.cell .wp-label{font-size:10px;text-anchor:middle;fill:#424242}"
    ".cell .r-short{font-size:11px;font-weight:700;text-anchor:middle;fill:#fff}"
    ".cell .r-hold{font-size:10.5px;text-anchor:middle;fill:#c62828;font-weight:600}"
    "</style>"
)


def scene_svg(scene: Scene, element_id: str = "cell-svg") -> str:
    """The cell as it starts, without a run: for pages that show a scene before planning."""
    start = StepState(
        0,
        {w.id: scene.initial_location.get(w.id, "") for w in scene.workpieces},
        {w.id: [s.value for s in w.states] for w in scene.workpieces},
        {r.id: None for r in scene.robots},
    )
    return CellDrawing(scene, [start]).svg(start, element_id)
