"""LLM backends (OpenAI, Anthropic, OpenAI-compatible servers) behind ``sitetwin.nl``.

Settings come from keyword arguments and ``SITETWIN_LLM_*`` (``settings``); the prompt is
the paper's, filled in from the project (``prompt``); the answer's schema is built from the
project's ids (``schema``); answers are checked and sent back at most twice (``backend``).
"""

from sitetwin.nl.llm.backend import LLMReader
from sitetwin.nl.llm.errors import LLMConfigError, LLMError, LLMReplyError, LLMTimeoutError
from sitetwin.nl.llm.prompt import load_template, render
from sitetwin.nl.llm.schema import answer_schema
from sitetwin.nl.llm.settings import LLMSettings

__all__ = [
    "LLMConfigError",
    "LLMError",
    "LLMReader",
    "LLMReplyError",
    "LLMSettings",
    "LLMTimeoutError",
    "answer_schema",
    "load_template",
    "render",
]
