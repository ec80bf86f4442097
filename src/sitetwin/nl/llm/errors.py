"""What can go wrong when a model reads the text, as typed errors with one-line messages.

    SiteTwinError
    ├── InputError
    │   └── LLMConfigError     no API key, no model, a bad setting, an unreadable prompt file
    └── LLMError               the model service failed us
        ├── LLMTimeoutError    no answer within the timeout
        └── LLMReplyError      an answer that is not a chat completion / message at all

An answer that *is* a reply but whose content is wrong (bad JSON, unknown ids, changes that
do not apply) is not an error: it goes back to the model, then becomes questions.
"""

from __future__ import annotations

from sitetwin.errors import InputError, SiteTwinError

__all__ = ["LLMConfigError", "LLMError", "LLMReplyError", "LLMTimeoutError"]


class LLMConfigError(InputError):
    """The backend cannot be set up as configured; the message says which setting to fix."""


class LLMError(SiteTwinError):
    """The model service failed (connection, HTTP status, timeout, malformed reply)."""


class LLMTimeoutError(LLMError):
    """The service did not answer within the timeout."""


class LLMReplyError(LLMError):
    """The service answered with something that is not a usable reply."""
