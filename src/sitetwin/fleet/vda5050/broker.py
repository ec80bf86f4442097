"""Where the MQTT broker is and how to log in: URL, username/password, TLS.

``mqtt://HOST:PORT`` is plain TCP (default port 1883), ``mqtts://HOST:PORT`` is TLS (8883; the
system's CAs unless ``ca_file`` is given). Credentials may be in the URL
(``mqtt://user:secret@host``) or given apart; ``BrokerSettings.from_env`` reads
``SITETWIN_MQTT_URL``, ``_USERNAME``, ``_PASSWORD``, ``_CA_FILE``, ``_CERT_FILE``, ``_KEY_FILE``
and ``_TLS_INSECURE`` for services configured by their environment.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import Annotated
from urllib.parse import unquote, urlsplit

from pydantic import BaseModel, ConfigDict, Field, SecretStr

from sitetwin.errors import InvalidValueError

__all__ = ["BrokerSettings", "TlsSettings"]

_PORTS = {"mqtt": 1883, "tcp": 1883, "mqtts": 8883, "ssl": 8883}


class TlsSettings(BaseModel):
    """TLS for the broker connection: a CA to trust, an optional client certificate."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    ca_file: Path | None = None
    """PEM file of the CA(s) to trust; None trusts the system's CAs."""
    cert_file: Path | None = None
    """Client certificate (PEM) for brokers that authenticate clients by certificate."""
    key_file: Path | None = None
    insecure: bool = False
    """Skip the host name check (self-signed test brokers only)."""


class BrokerSettings(BaseModel):
    """An MQTT broker endpoint and credentials."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    host: str = "127.0.0.1"
    port: Annotated[int, Field(ge=1, le=65535)] = 1883
    username: str | None = None
    password: SecretStr | None = None
    tls: TlsSettings | None = None
    keepalive_s: Annotated[int, Field(ge=2, le=3600)] = 10
    """MQTT keep-alive: the broker sends a client's last will after 1.5 times this silence."""
    reconnect_max_s: Annotated[int, Field(ge=1, le=300)] = 2

    @classmethod
    def from_url(
        cls,
        url: str,
        *,
        username: str | None = None,
        password: str | None = None,
        tls: TlsSettings | None = None,
        **options: object,
    ) -> BrokerSettings:
        """Settings from ``mqtt[s]://[user[:password]@]host[:port]``; explicit values win."""
        parts = urlsplit(url)
        scheme = parts.scheme.lower()
        if scheme not in _PORTS or not parts.hostname:
            raise InvalidValueError(
                f"{url!r} is not an mqtt://HOST:PORT or mqtts://HOST:PORT URL", field="broker"
            )
        try:
            port = parts.port or _PORTS[scheme]
        except ValueError:
            raise InvalidValueError(f"{url!r} has a bad port", field="broker") from None
        if scheme in ("mqtts", "ssl") and tls is None:
            tls = TlsSettings()
        user = username if username is not None else unquote(parts.username or "") or None
        secret = password if password is not None else unquote(parts.password or "") or None
        return cls.model_validate(
            {
                "host": parts.hostname,
                "port": port,
                "username": user,
                "password": secret,
                "tls": tls,
                **options,
            }
        )

    @classmethod
    def from_env(
        cls, env: Mapping[str, str] | None = None, prefix: str = "SITETWIN_MQTT_"
    ) -> BrokerSettings:
        """Settings from environment variables (see the module docstring)."""
        env = os.environ if env is None else env

        def get(name: str) -> str | None:
            return env.get(prefix + name) or None

        tls = None
        if any(get(n) for n in ("CA_FILE", "CERT_FILE", "KEY_FILE", "TLS_INSECURE")):
            tls = TlsSettings(
                ca_file=get("CA_FILE"),
                cert_file=get("CERT_FILE"),
                key_file=get("KEY_FILE"),
                insecure=(get("TLS_INSECURE") or "").lower() in ("1", "true", "yes"),
            )
        return cls.from_url(
            get("URL") or "mqtt://127.0.0.1:1883",
            username=get("USERNAME"),
            password=get("PASSWORD"),
            tls=tls,
        )

    @property
    def url(self) -> str:
        """The endpoint as a URL, without credentials (for logs)."""
        return f"{'mqtts' if self.tls else 'mqtt'}://{self.host}:{self.port}"
