"""The LLM layer: one small interface (messages in, text out), an OpenAI-compatible
backend on the official client, structured output with fallbacks, retries, a disk cache,
and parsers for what models actually write."""

from imr.llm.backend import (
    LLM,
    Completion,
    LLMConfigError,
    LLMUnavailableError,
    Message,
    OpenAIBackend,
    Usage,
)
from imr.llm.config import LLMConfig
from imr.llm.parse import ParseError, extract_json, extract_python, strip_thinking

__all__ = [
    "LLM",
    "Completion",
    "LLMConfig",
    "LLMConfigError",
    "LLMUnavailableError",
    "Message",
    "OpenAIBackend",
    "ParseError",
    "Usage",
    "extract_json",
    "extract_python",
    "strip_thinking",
]
