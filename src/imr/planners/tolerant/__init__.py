"""The tolerant reader: the goals an instruction most likely means, read from what it
mentions rather than from its grammar.

The symbolic planner's parser reads a closed grammar and refuses what falls outside it.
This reader is built apart from it, on purpose: it looks only for the things a goal is
made of, sentence by sentence: which workpieces (by id, range, type, position, "all",
"the rest", a pronoun), which processes (verbs and process nouns, unless negated or a
state: "already polished"), where to (a machine after "to", "onto", or after "on" with a
verb of putting), and which parts are kept out ("except", "leave", "not", "stays").
It never plans by itself: what it reads becomes readings for the user to confirm
(`imr.planners.readings`), and a cross-check of the strict reading before that runs
alone. An ambiguous description ("the rack" in a cell with two racks) gives one variant
per machine it may mean, never the first match.
"""

from imr.planners.tolerant.pieces import Evidence
from imr.planners.tolerant.reader import TolerantReader

__all__ = ["Evidence", "TolerantReader"]
