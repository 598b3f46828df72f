"""The symbolic planner: plain imperative English -> a task plan, with no model.

The offline default. It parses the instruction with a closed grammar (`parse`, over the
words of `lexicon` and the names and descriptions of the scene), resolves what each
phrase refers to (`refer`, `resolve`), and derives the operations and per-workpiece
sequences from the scene (the router of `imr.goals`, which goal specs compile through).
Robots are left to the solver (flexible allocation). What it cannot place it refuses,
naming the words; it never guesses. What it understood is returned as goals.
"""

from __future__ import annotations

import itertools

from imr.errors import CannotDoError, InstructionError, InternalError
from imr.goals.compile import describe_operation, plan_from_routes, unable
from imr.goals.intents import Intent
from imr.goals.route import Router
from imr.goals.understood import goals_from_plan
from imr.plan.validate import check_plan
from imr.planners.base import PlanResult
from imr.planners.symbolic.advice import advise, understood
from imr.planners.symbolic.lexicon import LLM_HINT
from imr.planners.symbolic.parse import parse
from imr.planners.symbolic.resolve import Resolver
from imr.planners.symbolic.scenewords import SceneWords
from imr.scene.models import Scene
from imr.scene.vocabulary import OperationType


class SymbolicPlanner:
    name = "symbolic"

    def plan(self, scene: Scene, instruction: str) -> PlanResult:
        # imported here: the readings use this package's lexicon, so they load after it
        from imr.planners.readings import doubts, propose
        from imr.planners.tolerant import TolerantReader

        try:
            result = self._plan(scene, instruction)
        except CannotDoError:
            raise  # understood, and beyond the cell: the reason is the answer
        except InstructionError as exc:
            exc.hints = advise(scene, instruction, exc, self._plan)
            exc.readings = tuple(
                propose(scene, instruction, sentences=lambda: understood(scene, instruction,
                                                                         self._plan))
            )  # fmt: skip
            raise
        doubt = doubts(scene, result.plan, TolerantReader(scene), instruction)
        if doubt and result.goals is not None:
            error = InstructionError(
                f"unsure of {instruction.strip()!r}: {'; '.join(doubt)}; confirm a reading"
            )
            error.readings = tuple(propose(scene, instruction, first=[result.goals]))
            raise error
        return result

    def _plan(self, scene: Scene, instruction: str) -> PlanResult:
        vocab = SceneWords(scene)
        parsed = parse(instruction, scene, vocab)
        resolver = Resolver(scene, vocab, parsed)
        intents = resolver.intents()
        _kept_out(intents, resolver.fixed, resolver.by_name, parsed.forbidden)
        _not_asked(intents, resolver.without)
        _no_bare_joins(scene, intents)
        _no_idle_stops(scene, intents)
        routes = Router(scene, fixed=frozenset(resolver.fixed)).run(intents)
        if not any(routes.steps.values()):
            done = "; ".join(routes.notes) or "every goal already holds"
            raise InstructionError(f"nothing to do for {instruction.strip()!r}: {done}")
        plan = plan_from_routes(scene, routes)
        for op, why in unable(scene, plan):
            raise CannotDoError(f"no robot can do {describe_operation(op)}: {why}; {LLM_HINT}")
        problems = check_plan(scene, plan, flexible=True)
        if problems:
            raise InternalError(
                "the symbolic planner made an invalid plan: " + "; ".join(map(str, problems))
            )
        pinned = {
            (i.op, m) for i in intents if i.op is not OperationType.TRANSPORT for m in i.machines
        }
        goals = goals_from_plan(scene, plan, pinned)
        notes = [*parsed.notes, *resolver.notes, *routes.notes]
        return PlanResult(
            self.name, plan, flexible=True, notes=tuple(dict.fromkeys(notes)), goals=goals
        )


def _kept_out(
    intents: list[Intent],
    fixed: dict[str, str],
    by_name: set[str],
    forbidden: list[OperationType],
) -> None:
    """Parts kept out of the job leave the descriptions that included them ("fit the
    hinges ... not HNG-3"); one kept out and asked for by its id, or a process forbidden
    and asked for anyway, is a contradiction, and refused."""
    for intent in intents:
        kept = [w for w in intent.workpieces if w in fixed and w not in by_name]
        if kept and len(kept) < len(intent.workpieces):
            intent.workpieces = [w for w in intent.workpieces if w not in kept]
        for w in intent.workpieces:
            if w in fixed:
                raise InstructionError(
                    f"{fixed[w]} keeps {w} out of the job, but {intent.where} asks to "
                    f"{intent.verb} it; say which holds"
                )
        if intent.op in forbidden:
            raise InstructionError(
                f"the instruction says no {intent.op.value}, but {intent.where} asks for it"
            )


def _not_asked(intents: list[Intent], without: dict[str, tuple[set[OperationType], str]]) -> None:
    """'skip the bevel on that one' and a clause that bevels it: which holds is the user's."""
    for intent in intents:
        for w in intent.workpieces:
            ops, where = without.get(w, (set(), ""))
            if intent.op in ops:
                raise InstructionError(
                    f"{where} says no {intent.op.value} for {w}, but {intent.where} asks for "
                    "it; say which holds"
                )


def _no_bare_joins(scene: Scene, intents: list[Intent]) -> None:
    """'both lids go on the box': parts put onto their base where it can be
    assembled or welded, and no join asked. Placed, or fixed? The user's to say."""
    T = OperationType.TRANSPORT
    joins = {OperationType.WELD, OperationType.ASSEMBLE}
    joined = {w for i in intents if i.op in joins for w in i.workpieces}
    for intent in intents:
        if intent.op is not T or not intent.partners:
            continue
        for wp in intent.workpieces:
            base = scene.workpieces_by_id[wp].assemble_onto
            where = scene.initial_location.get(base or "")
            does = (
                [o.value for o in scene.machines_by_id[where].operations if o in joins]
                if where
                else []
            )
            if base in intent.partners and does and wp not in joined:
                raise InstructionError(
                    f"{intent.where} puts {wp} on {base} without saying whether to "
                    f"{' or '.join(does)} it; say '{does[0]} {wp} onto {base}', or where it goes"
                )


def _no_idle_stops(scene: Scene, intents: list[Intent]) -> None:
    """'send it over to the grinder and then on to the tray': a part
    sent to a processing machine and on again, with nothing asked of it there. People mean
    the process more often than not; which one is theirs to say."""
    T = OperationType.TRANSPORT
    for wp in scene.workpieces_by_id:
        mine = [i for i in intents if wp in i.workpieces]
        for here, after in itertools.pairwise(mine):
            if here.op is not T or after.op is not T or len(here.machines) != 1:
                continue
            stop = here.machines[0]
            does = [o.value for o in scene.machines_by_id[stop].operations if o is not T]
            if does:
                raise InstructionError(
                    f"{wp} is sent to {stop!r}, which does {', '.join(does)}, and on again "
                    f"with nothing done there; say '{does[0]} it on {stop}' or leave the "
                    "stop out"
                )


__all__ = ["SymbolicPlanner"]
