"""Speech to text through an OpenAI-compatible transcription endpoint (the paper used
OpenAI's): the browser records, the service forwards the audio, the text comes back into
the command box to be previewed like a typed update.

Configured from the environment; without ``SITETWIN_TRANSCRIBE_URL`` the browser's own
speech recognition is used where it has one.

``SITETWIN_TRANSCRIBE_URL``      base URL of the API, e.g. ``https://api.openai.com/v1`` or a
                                 local ``http://127.0.0.1:8080/v1``; ``/audio/transcriptions``
                                 is appended.
``SITETWIN_TRANSCRIBE_MODEL``    model name (default ``whisper-1``).
``SITETWIN_TRANSCRIBE_API_KEY``  bearer key, if the endpoint needs one (else ``OPENAI_API_KEY``).
"""

from __future__ import annotations

import asyncio
import json
import os
import secrets
import urllib.error
import urllib.request
from collections.abc import Mapping
from dataclasses import dataclass

from fastapi import APIRouter, Request

from sitetwin.api.deps import OperatorSiteDep
from sitetwin.api.errors import ApiError
from sitetwin.api.schemas.common import ERRORS, Public

__all__ = ["TranscribeSettings", "Transcript", "router", "transcribe_audio"]

TIMEOUT_S = 60.0
MAX_AUDIO_BYTES = 900_000
AUDIO_TYPES = {
    "audio/webm": "webm",
    "audio/ogg": "ogg",
    "audio/wav": "wav",
    "audio/x-wav": "wav",
    "audio/mpeg": "mp3",
    "audio/mp4": "mp4",
}


@dataclass(frozen=True)
class TranscribeSettings:
    url: str | None
    model: str = "whisper-1"
    api_key: str | None = None

    @classmethod
    def from_env(cls, env: Mapping[str, str] | None = None) -> TranscribeSettings:
        env = os.environ if env is None else env
        url = env.get("SITETWIN_TRANSCRIBE_URL", "").strip().rstrip("/") or None
        return cls(
            url=url,
            model=env.get("SITETWIN_TRANSCRIBE_MODEL", "").strip() or "whisper-1",
            api_key=env.get("SITETWIN_TRANSCRIBE_API_KEY") or env.get("OPENAI_API_KEY") or None,
        )

    @property
    def speech_mode(self) -> str:
        """``server`` when audio goes to the endpoint, else ``browser``."""
        return "server" if self.url else "browser"


class Transcript(Public):
    text: str


def _multipart(
    fields: Mapping[str, str], audio: bytes, filename: str, media: str
) -> tuple[bytes, str]:
    boundary = "sitetwin" + secrets.token_hex(12)
    parts = []
    for name, value in fields.items():
        head = f'--{boundary}\r\nContent-Disposition: form-data; name="{name}"\r\n\r\n'
        parts.append(f"{head}{value}\r\n".encode())
    parts.append(
        (
            f'--{boundary}\r\nContent-Disposition: form-data; name="file"; '
            f'filename="{filename}"\r\nContent-Type: {media}\r\n\r\n'
        ).encode()
        + audio
        + b"\r\n"
    )
    parts.append(f"--{boundary}--\r\n".encode())
    return b"".join(parts), f"multipart/form-data; boundary={boundary}"


def transcribe_audio(settings: TranscribeSettings, audio: bytes, media: str) -> str:
    """POST the audio to ``URL/audio/transcriptions``; the text it heard (blocking)."""
    assert settings.url is not None
    ext = AUDIO_TYPES.get(media, "webm")
    body, content_type = _multipart(
        {"model": settings.model, "response_format": "json"}, audio, f"speech.{ext}", media
    )
    headers = {"Content-Type": content_type, "Accept": "application/json"}
    if settings.api_key:
        headers["Authorization"] = f"Bearer {settings.api_key}"
    request = urllib.request.Request(
        f"{settings.url}/audio/transcriptions", data=body, headers=headers, method="POST"
    )
    try:
        with urllib.request.urlopen(request, timeout=TIMEOUT_S) as response:
            payload = json.loads(response.read().decode("utf-8"))
    except urllib.error.HTTPError as e:
        raise ApiError(502, f"the transcription service answered {e.code}") from None
    except (urllib.error.URLError, TimeoutError, OSError) as e:
        raise ApiError(502, f"the transcription service is unreachable ({e})") from None
    except (ValueError, UnicodeDecodeError):
        raise ApiError(502, "the transcription service sent no JSON") from None
    text = payload.get("text") if isinstance(payload, dict) else None
    if not isinstance(text, str):
        raise ApiError(502, "the transcription service sent no text")
    return text.strip()


router = APIRouter(include_in_schema=False, responses=ERRORS)


@router.post("/ui/sites/{site}/transcribe")
async def transcribe(handle: OperatorSiteDep, request: Request) -> Transcript:
    """Audio in the body (``Content-Type: audio/webm`` …), the text out."""
    del handle  # authorises the caller for the site
    settings = TranscribeSettings.from_env()
    if settings.url is None:
        raise ApiError(404, "no transcription endpoint is configured (SITETWIN_TRANSCRIBE_URL)")
    media = request.headers.get("content-type", "").split(";")[0].strip().lower()
    if media not in AUDIO_TYPES:
        raise ApiError(415, f"send audio ({', '.join(sorted(AUDIO_TYPES))})", field="Content-Type")
    audio = await request.body()
    if not audio:
        raise ApiError(422, "no audio in the request", field="body")
    if len(audio) > MAX_AUDIO_BYTES:
        raise ApiError(413, f"at most {MAX_AUDIO_BYTES} bytes of audio", field="body")
    text = await asyncio.to_thread(transcribe_audio, settings, audio, media)
    return Transcript(text=text)
