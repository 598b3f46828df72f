"""Line search: the order in which workpieces go down a production line, improved by
local search, with each order turned into a schedule.

Why: on the generated lines every workpiece flows the same way, through one-place
stations that block (a part waits on a station until its next one has room), and the
makespan is set by how well the bottleneck station is fed and emptied. In a flow line
with blocking, good schedules are close to permutation schedules: the workpieces keep
one order everywhere. So the search is over that order, not over the ~1,000 operations.

How an order becomes a schedule. Where every predecessor of an operation is in its own
workpiece (the lines, and every plan without arcs between workpieces), by the
permutation decoder of `imr.solvers.permutation`: each workpiece whole, after the ones
before it, at the earliest times they leave free (2-3 ms on 1,000 operations, against
10-30 ms for a list schedule, and a change from place k on re-decodes only from k).
The order is improved by iterated greedy (Ruiz and Stützle), the search of choice for
flow shops with blocking: take two to four workpieces out, put each back at the place
that gives the best schedule, keep the result if it is no worse (now and then even if
it is). Orders are compared by makespan, then by the sum of the workpieces' ends,
which on the long plateaus of equal makespans still says which order leaves the line
free sooner. With several workers, each runs its own search (another seed) in a forked
process and the best order wins. The best order is decoded both ways (permutation and
list schedule, "earlier workpiece first") and the shorter schedule kept.

Elsewhere, each order is one list schedule (`imr.solvers.listing`, priority "earlier
workpiece first"), improved by moving one workpiece a few places (`search`).

The orders it starts from use the bottleneck (`imr.solvers.line_bound`): workpieces by
their earliest start on it (the ones that can feed it first go first), by the schedule
of the best dispatching rule (when each workpiece first starts) and by name. Every
result is a feasible schedule (`imr.solvers.solve` checks it again).
"""

from __future__ import annotations

import multiprocessing as mp
import random
import threading
import time
from collections.abc import Iterable
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool

from imr.graph.model import DisjunctiveGraph
from imr.graph.schedules import Schedule
from imr.solvers.line_bound import bottleneck
from imr.solvers.listing import Priority, list_schedule
from imr.solvers.permutation import Decoder

Order = list[str]


def by_order(order: Order) -> Priority:
    """The list-scheduling priority of a workpiece order: earlier workpieces first."""
    rank = {w: i for i, w in enumerate(order)}
    return lambda node, ready: (rank[node.workpiece], ready, node.index)


def evaluate(graph: DisjunctiveGraph, order: Order) -> Schedule | None:
    return list_schedule(graph, by_order(order), balance=True).schedule


def order_of(schedule: Schedule, graph: DisjunctiveGraph) -> Order:
    """Workpieces by when they first start in `schedule` (ties by name)."""
    first: dict[str, int] = {}
    for slot in schedule.slots:
        w = graph.by_id[slot.op].workpiece
        first[w] = min(first.get(w, slot.start), slot.start)
    return sorted(first, key=lambda w: (first[w], _natural(w)))


def _natural(name: str) -> tuple[int, str]:
    digits = "".join(c for c in name if c.isdigit())
    return (int(digits) if digits else 0, name)


def search(
    graph: DisjunctiveGraph,
    starts: Iterable[Order],
    until: float,
    seed: int = 0,
    best: Schedule | None = None,
) -> Schedule | None:
    """The shortest schedule found by insertion moves on the workpiece order until
    `until` (perf_counter), from the best of `starts`; `best`: a schedule to beat."""
    rng = random.Random(seed)
    order: Order | None = None
    current = 0
    for candidate in starts:
        found = evaluate(graph, candidate)
        if found is not None and (order is None or found.makespan < current):
            order, current = candidate, found.makespan
            if best is None or found.makespan <= best.makespan:
                best = found
        if time.perf_counter() >= until:
            break
    if order is None or best is None:
        return best
    n = len(order)
    while time.perf_counter() < until and n > 1:
        moved = _insertion(order, rng)
        found = evaluate(graph, moved)
        if found is None or found.makespan > current:
            continue
        order, current = moved, found.makespan
        if found.makespan <= best.makespan:
            best = found
    return best


def _insertion(order: Order, rng: random.Random) -> Order:
    """Move one workpiece elsewhere: mostly a few places, sometimes anywhere."""
    n = len(order)
    i = rng.randrange(n)
    reach = n if rng.random() < 0.2 else 4
    j = min(n - 1, max(0, i + rng.randint(-reach, reach)))
    while j == i:
        j = rng.randrange(n)
    moved = order[:]
    moved.insert(j, moved.pop(i))
    return moved


def starts_of(graph: DisjunctiveGraph, warm: Schedule | None) -> list[Order]:
    """The orders the search starts from: the best rule's schedule (`warm`), the
    workpieces by their earliest start on the bottleneck, and by name."""
    workpieces = sorted({n.workpiece for n in graph.nodes}, key=_natural)
    starts = [] if warm is None else [order_of(warm, graph)]
    found = bottleneck(graph)
    if found is not None:
        first = {w: found.heads.get(w, 0) for w in workpieces}
        starts.append(sorted(workpieces, key=lambda w: (first[w], _natural(w))))
    starts.append(workpieces)
    return starts


def line_search(
    graph: DisjunctiveGraph,
    warm: Schedule | None,
    until: float,
    seed: int = 0,
    workers: int = 1,
) -> Schedule | None:
    """The shortest schedule found from the orders of `starts_of` until `until`
    (perf_counter): by iterated greedy on permutation schedules where
    `imr.solvers.permutation` applies (one search per worker, each from its own
    seed, the best kept), else by insertion moves on list schedules (`search`)."""
    starts = starts_of(graph, warm)
    decoder = Decoder.of(graph)
    if decoder is None:
        return search(graph, starts, until, seed, warm)
    found = _parallel(graph, decoder, starts, until, seed, workers)
    if found is None:
        found = iterated_greedy(decoder, starts, until, seed)
    best = warm
    if found is not None:
        state = decoder.run(found, record=True)
        assert state is not None  # `iterated_greedy` only returns orders that decode
        for schedule in (decoder.schedule(state), evaluate(graph, found)):
            if schedule is not None and (best is None or schedule.makespan < best.makespan):
                best = schedule
    return best


def iterated_greedy(
    decoder: Decoder, starts: Iterable[Order], until: float, seed: int = 0
) -> Order | None:
    """The best order found by iterated greedy (Ruiz and Stützle's search for flow
    shops) on permutation schedules until `until` (perf_counter), from the best of
    `starts`: take a few workpieces out, put each back where the schedule is shortest
    (`Decoder.key`: the makespan, then the sum of ends), keep the result if no worse,
    sometimes even if worse, to leave a plateau."""
    rng = random.Random(seed)
    order: Order | None = None
    current = (0, 0)
    for candidate in starts:
        state = decoder.run(candidate)
        if state is not None and (order is None or decoder.key(state) < current):
            order, current = candidate, decoder.key(state)
    if order is None:
        return None
    best, shortest = order, current
    n = len(order)
    while n > 2 and time.perf_counter() < until:
        moved = order[:]
        removed = [moved.pop(rng.randrange(len(moved))) for _ in range(rng.randint(2, 4))]
        value: tuple[int, int] | None = None
        for w in removed:
            if time.perf_counter() >= until:
                value = None
                break
            placed = _best_insertion(decoder, moved, w, rng)
            if placed is None:
                value = None
                break
            value, place = placed
            moved.insert(place, w)
        if value is None:
            continue
        if value <= current or rng.random() < _accept(value[0] - current[0]):
            order, current = moved, value
            if value < shortest:
                best, shortest = moved, value
    return best


def _accept(longer: int) -> float:
    """The chance of moving to an order whose makespan is `longer` steps more (0: the
    same makespan, a longer sum of ends)."""
    return ACCEPT_SAME if longer <= 0 else ACCEPT_WORSE**longer


#: Chances that iterated greedy moves to a worse order (see `_accept`).
ACCEPT_SAME = 0.3
ACCEPT_WORSE = 0.1


def _best_insertion(
    decoder: Decoder, partial: Order, w: str, rng: random.Random
) -> tuple[tuple[int, int], int] | None:
    """(key, place) of the best schedule with `w` put into `partial` (ties drawn at
    random), or None if no place decodes. The states after each prefix of `partial`
    are kept, so each place costs only the workpieces from it on, and a place stops as
    soon as it is worse than the best so far (keys only grow)."""
    prefixes = [decoder.empty()]
    for x in partial:
        state = prefixes[-1].copy()
        if not decoder.add(state, x):
            break
        prefixes.append(state)
    best: tuple[tuple[int, int], int] | None = None
    ties = 0
    for place, prefix in enumerate(prefixes):
        limit = best[0] if best is not None else None
        if limit is not None and decoder.key(prefix) > limit:
            break  # so are the longer prefixes
        state = prefix.copy()
        ok = decoder.add(state, w)
        for x in partial[place:]:
            if not ok or (limit is not None and decoder.key(state) > limit):
                ok = False
                break
            ok = decoder.add(state, x)
        key = decoder.key(state)
        if not ok or (limit is not None and key > limit):
            continue
        if best is None or key < best[0]:
            best, ties = (key, place), 1
        else:
            ties += 1
            if rng.randrange(ties) == 0:
                best = (key, place)
    return best


def _remote(
    graph: DisjunctiveGraph, starts: list[Order], deadline: float, seed: int
) -> Order | None:
    """`iterated_greedy` in a worker process, until `deadline` (time.time)."""
    decoder = Decoder.of(graph)
    if decoder is None:
        return None
    return iterated_greedy(decoder, starts, time.perf_counter() + deadline - time.time(), seed)


def _parallel(
    graph: DisjunctiveGraph,
    decoder: Decoder,
    starts: list[Order],
    until: float,
    seed: int,
    workers: int,
) -> Order | None:
    """`iterated_greedy` here and in `workers - 1` forked processes (other seeds), the
        best order of all; None where processes cannot be forked or too little time is left
        (start-up costs a fraction of a second), or where other threads run, since a process
    forked from a threaded one (the web app, a progress display) can hang on a lock."""
    left = until - time.perf_counter()
    if workers <= 1 or left < MIN_PARALLEL_SECONDS or "fork" not in mp.get_all_start_methods():
        return None
    if threading.active_count() > 1:  # forking a threaded process (a server) can deadlock
        return None
    deadline = time.time() + left
    found: list[Order] = []
    try:
        pool = ProcessPoolExecutor(workers - 1, mp_context=mp.get_context("fork"))
        futures = [
            pool.submit(_remote, graph, starts, deadline, seed + k) for k in range(1, workers)
        ]
    except (OSError, BrokenProcessPool):
        return None  # no processes here: the caller searches in this one
    try:
        mine = iterated_greedy(decoder, starts, until, seed)
        if mine is not None:
            found.append(mine)
        for future in futures:
            try:
                theirs = future.result(timeout=max(0.0, deadline - time.time()) + 0.5)
            except Exception:  # a worker that fails or is late only adds nothing
                continue
            if theirs is not None:
                found.append(theirs)
    finally:
        pool.shutdown(wait=False, cancel_futures=True)  # workers end at the deadline anyway
    decoded = [(decoder.run(o), o) for o in found]
    valid = [(decoder.key(s), i) for i, (s, _) in enumerate(decoded) if s is not None]
    if not valid:
        return None
    return decoded[min(valid)[1]][1]


#: Below this many seconds left, the line search stays in one process.
MIN_PARALLEL_SECONDS = 1.5
