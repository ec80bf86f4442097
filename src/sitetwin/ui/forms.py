"""Reading the small forms htmx posts (``application/x-www-form-urlencoded``) without a
multipart library: the body limit middleware has bounded the size already."""

from __future__ import annotations

from urllib.parse import parse_qsl

from fastapi import Request

from sitetwin.errors import InvalidValueError

__all__ = ["number", "read_form", "site_time"]


async def read_form(request: Request) -> dict[str, str]:
    """The fields of a url-encoded form (the last value of a repeated one)."""
    media = request.headers.get("content-type", "").split(";")[0].strip().lower()
    if media != "application/x-www-form-urlencoded":
        raise InvalidValueError("send a url-encoded form", field="Content-Type")
    body = (await request.body()).decode("utf-8", errors="replace")
    return dict(parse_qsl(body, keep_blank_values=True, max_num_fields=50))


def number(fields: dict[str, str], name: str) -> float | None:
    """A number field (None when empty); a clear error when it is not a number."""
    text = fields.get(name, "").strip()
    if not text:
        return None
    try:
        value = float(text)
    except ValueError:
        raise InvalidValueError(f"{text!r} is not a number", field=name) from None
    if value != value or value in (float("inf"), float("-inf")):
        raise InvalidValueError("must be a finite number", field=name)
    return value


def site_time(fields: dict[str, str], name: str) -> float | None:
    """Site time as people type it, ``2:30`` or ``2.5``, in hours (None when empty)."""
    text = fields.get(name, "").strip()
    if ":" not in text:
        return number(fields, name)
    hours, _, minutes = text.partition(":")
    if not (hours.isdigit() and minutes.isdigit() and len(minutes) == 2 and int(minutes) < 60):
        raise InvalidValueError(f"{text!r} is not a time like 2:30", field=name)
    return int(hours) + int(minutes) / 60
