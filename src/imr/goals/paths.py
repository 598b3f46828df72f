"""The machine graph of a scene: machine a links to machine b when one robot can move a
part from a to b (both take transports; it reaches both, carries a gripper and can
locate parts on a); a move follows a shortest path in it. Also which
robots can do an operation at a machine, and why not, in words."""

from __future__ import annotations

from collections import deque

from imr.errors import InstructionError
from imr.plan.capability import why_robot_cannot
from imr.plan.models import Operation
from imr.scene.models import Scene
from imr.scene.vocabulary import REQUIRED_DEVICES, OperationType

T = OperationType.TRANSPORT


class MachineGraph:
    def __init__(self, scene: Scene) -> None:
        self.scene = scene
        self.index = {m.id: i for i, m in enumerate(scene.machines)}
        takes = {m.id for m in scene.machines if m.hosts(T)}
        self.links: dict[str, list[str]] = {m: [] for m in self.index if m in takes}
        for a in self.links:
            for b in (b for b in self.links if b != a):
                move = probe(T, "a workpiece", a, b)
                if any(why_robot_cannot(r, move, scene) is None for r in scene.robots):
                    self.links[a].append(b)  # one way: a robot must locate parts on a
        self._cache: dict[tuple[str, str], list[str] | None] = {}

    def path(self, a: str, b: str) -> list[str] | None:
        """Machines from a to b (both included) with the fewest moves; None if none.

        Among shortest paths, intermediate machines of unlimited capacity come first,
        then scene order, so the choice is deterministic."""
        if (a, b) in self._cache:
            return self._cache[(a, b)]
        found = self._search(a, b)
        self._cache[(a, b)] = found
        return found

    def _search(self, a: str, b: str) -> list[str] | None:
        if a == b:
            return [a]
        if a not in self.links or b not in self.links:
            return None
        machines = self.scene.machines_by_id
        dist = {a: 0}
        queue = deque([a])
        while queue:
            here = queue.popleft()
            for nxt in self.links[here]:
                if nxt not in dist:
                    dist[nxt] = dist[here] + 1
                    queue.append(nxt)
        if b not in dist:
            return None
        path = [b]
        while path[-1] != a:
            here = path[-1]
            before = [
                m for m, nxt in self.links.items() if here in nxt and dist.get(m) == dist[here] - 1
            ]
            before.sort(key=lambda m: (_room(machines[m].capacity), self.index[m]))
            path.append(before[0])
        return path[::-1]

    def unreachable(self, wp: str, a: str, b: str) -> InstructionError:
        machines = self.scene.machines_by_id
        if not machines[a].hosts(T):
            why = f"'{wp}' is on '{a}', which takes no transports, so it cannot be moved"
        elif not machines[b].hosts(T):
            why = f"'{b}' takes no transports, so '{wp}' cannot be put there"
        else:
            why = (
                f"no robot can bring '{wp}' from '{a}' to '{b}': {self._direct(wp, a, b)}, and "
                "no chain of machines linked by such robots connects them"
            )
        return InstructionError(why)

    def _direct(self, wp: str, a: str, b: str) -> str:
        """Why no robot moves `wp` from a to b in one go: reach and gripper, or sight."""
        move = probe(T, wp, a, b)
        grip = REQUIRED_DEVICES[T]
        able = [r for r in self.scene.robots if r.reaches(a) and r.reaches(b)]
        able = [r for r in able if grip.intersection(r.devices)]
        blind = [why for r in able if (why := why_robot_cannot(r, move, self.scene))]
        return blind[0] if blind else "no robot with a gripper reaches both"


def probe(op: OperationType, wp: str, m1: str, m2: str | None = None) -> Operation:
    return Operation(id="probe", type=op, workpiece=wp, machine_1=m1, machine_2=m2)


def able(scene: Scene, op: OperationType, wp: str, machine: str) -> bool:
    operation = probe(op, wp, machine)
    return any(why_robot_cannot(r, operation, scene) is None for r in scene.robots)


def why_nobody(scene: Scene, operation: Operation) -> str:
    """Why no robot of the scene can do `operation`, robot by robot."""
    return "; ".join(
        why for r in scene.robots if (why := why_robot_cannot(r, operation, scene)) is not None
    )


def _room(capacity: int | None) -> int:
    """Sort key: unlimited machines first, then the roomiest."""
    return -(10**9) if capacity is None else -capacity
