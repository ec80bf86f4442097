"""A local HTTP server that answers like OpenAI's chat completions and Anthropic's messages.

The real SDKs are pointed at it with ``base_url``; it plays back scripted replies (an answer,
a slow one, a malformed body, an HTTP error) and records every request as the SDK sent it.
"""

from __future__ import annotations

import json
import threading
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from types import TracebackType
from typing import Any

__all__ = ["FakeLLM", "Reply", "Request", "anthropic_text", "anthropic_tool", "openai_answer"]


@dataclass(frozen=True)
class Reply:
    """One scripted HTTP response."""

    body: bytes | dict[str, Any]
    status: int = 200
    delay_s: float = 0.0


@dataclass(frozen=True)
class Request:
    path: str
    headers: dict[str, str]
    body: dict[str, Any]


def openai_answer(content: str | dict[str, Any], model: str = "gpt-test") -> Reply:
    """A chat completion whose message content is ``content`` (JSON-encoded if a dict)."""
    text = content if isinstance(content, str) else json.dumps(content)
    return Reply(
        {
            "id": "chatcmpl-1",
            "object": "chat.completion",
            "created": 1,
            "model": model,
            "choices": [
                {
                    "index": 0,
                    "finish_reason": "stop",
                    "message": {"role": "assistant", "content": text, "refusal": None},
                }
            ],
            "usage": {"prompt_tokens": 10, "completion_tokens": 5, "total_tokens": 15},
        }
    )


def _message(content: list[dict[str, Any]], stop: str) -> Reply:
    return Reply(
        {
            "id": "msg_1",
            "type": "message",
            "role": "assistant",
            "model": "claude-test",
            "content": content,
            "stop_reason": stop,
            "stop_sequence": None,
            "usage": {"input_tokens": 10, "output_tokens": 5},
        }
    )


def anthropic_tool(answer: dict[str, Any], tool_id: str = "toolu_1") -> Reply:
    """A message in which the model calls the report tool with ``answer``."""
    block = {"type": "tool_use", "id": tool_id, "name": "report_changes", "input": answer}
    return _message([block], "tool_use")


def anthropic_text(text: str) -> Reply:
    """A message in which the model writes text instead of calling the tool."""
    return _message([{"type": "text", "text": text}], "end_turn")


@dataclass
class _State:
    replies: list[Reply]
    requests: list[Request] = field(default_factory=list)
    stop: threading.Event = field(default_factory=threading.Event)
    lock: threading.Lock = field(default_factory=threading.Lock)


class _Server(ThreadingHTTPServer):
    daemon_threads = True
    state: _State

    def handle_error(self, request: Any, client_address: Any) -> None:
        """A client that gave up (timeout) leaves a broken pipe: not worth a traceback."""


class _Handler(BaseHTTPRequestHandler):
    server: _Server

    def do_POST(self) -> None:
        state = self.server.state
        length = int(self.headers.get("content-length", "0"))
        raw = self.rfile.read(length)
        with state.lock:
            state.requests.append(
                Request(
                    self.path,
                    {k.lower(): v for k, v in self.headers.items()},
                    json.loads(raw or b"{}"),
                )
            )
            reply = state.replies.pop(0) if state.replies else None
        if self.path not in ("/v1/chat/completions", "/v1/messages"):
            reply = Reply({"error": {"message": f"no route {self.path}"}}, status=404)
        if reply is None:
            reply = Reply({"error": {"message": "no scripted reply left"}}, status=500)
        if reply.delay_s:
            state.stop.wait(reply.delay_s)
        data = reply.body if isinstance(reply.body, bytes) else json.dumps(reply.body).encode()
        self.send_response(reply.status)
        self.send_header("content-type", "application/json")
        self.send_header("content-length", str(len(data)))
        self.end_headers()
        self.wfile.write(data)

    def log_message(self, format: str, *args: Any) -> None:
        """Quiet."""


class FakeLLM:
    """``with FakeLLM(reply, ...) as llm:`` a server on a free local port."""

    def __init__(self, *replies: Reply) -> None:
        self._state = _State(list(replies))
        self._server = _Server(("127.0.0.1", 0), _Handler)
        self._server.state = self._state
        self._thread = threading.Thread(
            target=self._server.serve_forever, kwargs={"poll_interval": 0.02}, daemon=True
        )

    @property
    def port(self) -> int:
        return int(self._server.server_address[1])

    @property
    def openai_url(self) -> str:
        return f"http://127.0.0.1:{self.port}/v1"

    @property
    def anthropic_url(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    @property
    def requests(self) -> list[Request]:
        with self._state.lock:
            return list(self._state.requests)

    def __enter__(self) -> FakeLLM:
        self._thread.start()
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        value: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self._state.stop.set()
        self._server.shutdown()
        self._server.server_close()
        self._thread.join(timeout=5)
