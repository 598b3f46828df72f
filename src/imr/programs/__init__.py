"""Programs P = (P_C, P_W, P_E): the model, rendering and parsing, and the generators."""

from imr.programs.deterministic import generate_program
from imr.programs.model import ExecutionFunction, FunctionCall, Program, Segment, WrapperFunction
from imr.programs.render import parse_program, render_program

__all__ = [
    "ExecutionFunction",
    "FunctionCall",
    "Program",
    "Segment",
    "WrapperFunction",
    "generate_program",
    "parse_program",
    "render_program",
]
