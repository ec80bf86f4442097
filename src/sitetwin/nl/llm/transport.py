"""Conversations with a model through its vendor SDK, with structured outputs.

OpenAI (and OpenAI-compatible servers: Ollama, vLLM, llama.cpp) get the schema as
``response_format={"type": "json_schema", "json_schema": {..., "strict": true}}``; Anthropic
gets it as the ``input_schema`` of one tool the model must call (``tool_choice``). A retry
continues the same conversation: the model sees its answer and what was wrong with it.

SDK failures become ``LLMError``s with one-line messages; the SDKs are imported only here,
so the rest of sitetwin works without the ``llm`` extra.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any, Protocol

from sitetwin.nl.llm.errors import LLMConfigError, LLMError, LLMReplyError, LLMTimeoutError
from sitetwin.nl.llm.prompt import SYSTEM
from sitetwin.nl.llm.schema import SCHEMA_NAME
from sitetwin.nl.llm.settings import LLMSettings

if TYPE_CHECKING:
    from anthropic.types import MessageParam
    from openai.types.chat import ChatCompletionMessageParam

__all__ = ["TOOL_NAME", "Session", "open_session"]

TOOL_NAME = "report_changes"
_DETAIL = 200


class Session(Protocol):
    """One conversation about one text."""

    def ask(self, prompt: str) -> object:
        """The model's answer to the prompt: a decoded JSON object or the raw text."""

    def retry(self, feedback: str) -> object:
        """The model's next answer after being told what was wrong with the last."""

    def close(self) -> None: ...


def _short(text: object) -> str:
    line = " ".join(str(text).split())
    return line if len(line) <= _DETAIL else line[:_DETAIL] + "..."


def _where(settings: LLMSettings) -> str:
    url = settings.resolved_base_url()
    return f"{settings.provider} ({url})" if url else settings.provider


class _OpenAISession:
    def __init__(self, settings: LLMSettings, schema: dict[str, Any]) -> None:
        try:
            import openai
        except ImportError:
            raise LLMConfigError(
                "the openai package is not installed (pip install 'sitetwin[llm]')",
                field="backend",
            ) from None
        self._openai = openai
        self._settings = settings
        self._model = settings.resolved_model()
        self._client = openai.OpenAI(
            api_key=settings.resolved_key(),
            base_url=settings.resolved_base_url(),
            timeout=settings.timeout_s,
            max_retries=settings.network_retries,
        )
        self._messages: list[ChatCompletionMessageParam] = [{"role": "system", "content": SYSTEM}]
        self._schema = schema

    def ask(self, prompt: str) -> object:
        self._messages.append({"role": "user", "content": prompt})
        return self._send()

    def retry(self, feedback: str) -> object:
        self._messages.append({"role": "user", "content": feedback})
        return self._send()

    def _send(self) -> object:
        oa, s = self._openai, self._settings
        extra: dict[str, Any] = {}
        if s.temperature is not None:
            extra["temperature"] = s.temperature
        try:
            completion = self._client.chat.completions.create(
                model=self._model,
                messages=self._messages,
                response_format={
                    "type": "json_schema",
                    "json_schema": {"name": SCHEMA_NAME, "schema": self._schema, "strict": True},
                },
                **extra,
            )
        except oa.APITimeoutError:
            raise LLMTimeoutError(f"{_where(s)} did not answer within {s.timeout_s:g} s") from None
        except oa.APIStatusError as e:
            raise LLMError(
                f"{_where(s)} answered HTTP {e.status_code}: {_short(e.message)}"
            ) from None
        except oa.APIConnectionError as e:
            raise LLMError(f"cannot reach {_where(s)}: {_short(e)}") from None
        except ValueError as e:
            raise LLMReplyError(f"{_where(s)} sent a malformed reply: {_short(e)}") from None
        choices = getattr(completion, "choices", None)
        if not choices or getattr(choices[0], "message", None) is None:
            raise LLMReplyError(f"{_where(s)} sent a reply without a message")
        message = choices[0].message
        content = message.content or ""
        if not content and getattr(message, "refusal", None):
            content = f"(refused: {message.refusal})"
        self._messages.append({"role": "assistant", "content": content})
        return content

    def close(self) -> None:
        self._client.close()


class _AnthropicSession:
    def __init__(self, settings: LLMSettings, schema: dict[str, Any]) -> None:
        try:
            import anthropic
        except ImportError:
            raise LLMConfigError(
                "the anthropic package is not installed (pip install 'sitetwin[llm]')",
                field="backend",
            ) from None
        self._anthropic = anthropic
        self._settings = settings
        self._model = settings.resolved_model()
        self._client = anthropic.Anthropic(
            api_key=settings.resolved_key(),
            base_url=settings.resolved_base_url(),
            timeout=settings.timeout_s,
            max_retries=settings.network_retries,
        )
        self._messages: list[MessageParam] = []
        self._schema = schema
        self._last_tool_use: str | None = None

    def ask(self, prompt: str) -> object:
        self._messages.append({"role": "user", "content": prompt})
        return self._send()

    def retry(self, feedback: str) -> object:
        if self._last_tool_use is None:
            self._messages.append({"role": "user", "content": feedback})
        else:
            self._messages.append(
                {
                    "role": "user",
                    "content": [
                        {
                            "type": "tool_result",
                            "tool_use_id": self._last_tool_use,
                            "content": feedback,
                            "is_error": True,
                        }
                    ],
                }
            )
        return self._send()

    def _send(self) -> object:
        an, s = self._anthropic, self._settings
        extra: dict[str, Any] = {}
        if s.temperature is not None:
            extra["temperature"] = s.temperature
        try:
            message = self._client.messages.create(
                model=self._model,
                max_tokens=s.max_tokens,
                system=SYSTEM,
                messages=self._messages,
                tools=[
                    {
                        "name": TOOL_NAME,
                        "description": "Report the schedule changes and questions the "
                        "description states, in the project's ids.",
                        "input_schema": self._schema,
                    }
                ],
                tool_choice={"type": "tool", "name": TOOL_NAME},
                **extra,
            )
        except an.APITimeoutError:
            raise LLMTimeoutError(f"{_where(s)} did not answer within {s.timeout_s:g} s") from None
        except an.APIStatusError as e:
            raise LLMError(
                f"{_where(s)} answered HTTP {e.status_code}: {_short(e.message)}"
            ) from None
        except an.APIConnectionError as e:
            raise LLMError(f"cannot reach {_where(s)}: {_short(e)}") from None
        except ValueError as e:
            raise LLMReplyError(f"{_where(s)} sent a malformed reply: {_short(e)}") from None
        blocks = getattr(message, "content", None)
        if not isinstance(blocks, list):
            raise LLMReplyError(f"{_where(s)} sent a reply without content")
        for block in blocks:
            if getattr(block, "type", None) == "tool_use" and block.name == TOOL_NAME:
                self._last_tool_use = block.id
                self._messages.append(
                    {
                        "role": "assistant",
                        "content": [
                            {
                                "type": "tool_use",
                                "id": block.id,
                                "name": block.name,
                                "input": block.input,
                            }
                        ],
                    }
                )
                return block.input
        text = "".join(getattr(b, "text", "") for b in blocks if getattr(b, "type", None) == "text")
        self._last_tool_use = None
        self._messages.append({"role": "assistant", "content": text or "(no answer)"})
        return text

    def close(self) -> None:
        self._client.close()


@contextmanager
def open_session(settings: LLMSettings, schema: dict[str, Any]) -> Iterator[Session]:
    """A conversation with the configured model; the HTTP client is closed afterwards."""
    session: Session
    if settings.provider == "anthropic":
        session = _AnthropicSession(settings, schema)
    else:
        session = _OpenAISession(settings, schema)
    try:
        yield session
    finally:
        session.close()
