"""Where the MQTT broker is and how to log in: URL, username/password, TLS.

``mqtt://HOST:PORT`` is plain TCP (default port 1883), ``mqtts://HOST:PORT`` is TLS (8883; the
system's CAs unless ``ca_file`` is given). Credentials may be in the URL
(``mqtt://user:secret@host``) or given apart; so may the TLS files, as query parameters
(``mqtts://host?ca_file=/etc/ca.pem&cert_file=…&key_file=…&tls_insecure=1``), so one URL says
everything but the password — it is what a site's stored configuration keeps and what the
bench hands its emulator processes. ``BrokerSettings.from_env`` reads ``SITETWIN_MQTT_URL``,
``_USERNAME``, ``_PASSWORD``, ``_CA_FILE``, ``_CERT_FILE``, ``_KEY_FILE`` and ``_TLS_INSECURE``
for services configured by their environment.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import Annotated
from urllib.parse import parse_qsl, unquote, urlencode, urlsplit, urlunsplit

from pydantic import BaseModel, ConfigDict, Field, SecretStr, model_validator

from sitetwin.errors import InvalidValueError

__all__ = ["BrokerSettings", "TlsSettings", "tls_options", "url_with_tls"]

_PORTS = {"mqtt": 1883, "tcp": 1883, "mqtts": 8883, "ssl": 8883}
_TLS_SCHEMES = ("mqtts", "ssl")
_FILES = ("ca_file", "cert_file", "key_file")
_TRUE, _FALSE = ("1", "true", "yes", "on"), ("0", "false", "no", "off", "")


class TlsSettings(BaseModel):
    """TLS for the broker connection: a CA to trust, an optional client certificate."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    ca_file: Path | None = None
    """PEM file of the CA(s) to trust; None trusts the system's CAs."""
    cert_file: Path | None = None
    """Client certificate (PEM) for brokers that authenticate clients by certificate."""
    key_file: Path | None = None
    insecure: bool = False
    """Skip the host name check (the certificate is still checked against the CA)."""

    @model_validator(mode="after")
    def _files(self) -> TlsSettings:
        if self.key_file is not None and self.cert_file is None:
            raise InvalidValueError("a client key needs its certificate (cert_file)", field="tls")
        for name in _FILES:
            path = getattr(self, name)
            if path is not None and not Path(path).is_file():
                raise InvalidValueError(f"{name} {str(path)!r}: no such file", field=name)
        return self

    def query(self) -> dict[str, str]:
        """These settings as URL query parameters (absolute paths)."""
        out = {n: str(Path(getattr(self, n)).resolve()) for n in _FILES if getattr(self, n)}
        return out | ({"tls_insecure": "1"} if self.insecure else {})


def _tls_from_query(url: str, query: str) -> TlsSettings | None:
    """TLS settings given as query parameters of a broker URL (None if there are none)."""
    pairs = parse_qsl(query, keep_blank_values=True)
    if not pairs:
        return None
    values: dict[str, object] = {}
    for key, value in pairs:
        if key in _FILES:
            values[key] = value
        elif key == "tls_insecure" and value.lower() in _TRUE + _FALSE:
            values["insecure"] = value.lower() in _TRUE
        else:
            known = ", ".join((*_FILES, "tls_insecure"))
            raise InvalidValueError(
                f"{url!r}: unknown or bad query parameter {key}={value!r} (known: {known})",
                field="broker",
            )
    return TlsSettings.model_validate(values)


def tls_options(
    ca_file: Path | None, cert_file: Path | None, key_file: Path | None, insecure: bool
) -> TlsSettings | None:
    """A command's ``--ca-file --cert-file --key-file --tls-insecure``; None when none given."""
    if not (ca_file or cert_file or key_file or insecure):
        return None
    return TlsSettings(ca_file=ca_file, cert_file=cert_file, key_file=key_file, insecure=insecure)


def url_with_tls(url: str, tls: TlsSettings | None) -> str:
    """``url`` with ``tls`` as its query (replacing any there): one string for a broker."""
    if tls is None:
        return url
    parts = urlsplit(url)
    return urlunsplit(parts._replace(query=urlencode(tls.query())))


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
        given = _tls_from_query(url, parts.query)
        if (given is not None or tls is not None) and scheme not in _TLS_SCHEMES:
            raise InvalidValueError(f"{url!r}: TLS options need an mqtts:// URL", field="broker")
        tls = tls or given
        if scheme in _TLS_SCHEMES and tls is None:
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
                insecure=(get("TLS_INSECURE") or "").lower() in _TRUE,
            )
        return cls.from_url(
            get("URL") or "mqtt://127.0.0.1:1883",
            username=get("USERNAME"),
            password=get("PASSWORD"),
            tls=tls,
        )

    @classmethod
    def for_service(cls, url: str, env: Mapping[str, str] | None = None) -> BrokerSettings:
        """``url`` completed by the environment (see ``from_env``): its username and password
        win over the URL's, its TLS files apply when the URL names none."""
        base = cls.from_env({**(os.environ if env is None else env), "SITETWIN_MQTT_URL": url})
        given = cls.from_url(url)
        if given.tls is not None and given.tls != TlsSettings():
            base = base.model_copy(update={"tls": given.tls})
        return base

    @property
    def url(self) -> str:
        """The endpoint as a URL, without credentials (for logs)."""
        return f"{'mqtts' if self.tls else 'mqtt'}://{self.host}:{self.port}"
