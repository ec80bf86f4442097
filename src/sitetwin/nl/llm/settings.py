"""LLM settings from keyword arguments, then the environment, then defaults.

    SITETWIN_LLM_BACKEND      openai | anthropic | openai-compatible (the model ``hybrid`` asks)
    SITETWIN_LLM_MODEL        model name (default gpt-4.1 / claude-sonnet-5-5; required for
                              openai-compatible servers)
    SITETWIN_LLM_BASE_URL     API base URL (openai-compatible default: Ollama's, localhost:11434)
    SITETWIN_LLM_API_KEY      key for any provider; else OPENAI_API_KEY / ANTHROPIC_API_KEY
    SITETWIN_LLM_TIMEOUT      seconds per request (default 60)
    SITETWIN_LLM_RETRIES      times an invalid answer goes back to the model, 0-2 (default 2)
    SITETWIN_LLM_PROMPT       prompt template file (default: the paper's prompt)
    SITETWIN_LLM_FORMAT       typed (our vocabulary, default) | paper (the paper's 5 types)
    SITETWIN_LLM_TEMPERATURE  sampling temperature (default: the provider's)
    SITETWIN_LLM_HYBRID_THRESHOLD  hybrid asks the model below this rules confidence (0.8)

Nothing here touches the network; a missing key is only an error when a request is made.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import Annotated, Any, Literal, get_args

from pydantic import BaseModel, ConfigDict, Field, SecretStr, ValidationError

from sitetwin.nl.llm.errors import LLMConfigError

__all__ = ["DEFAULT_MODELS", "LLMSettings", "OutputFormat", "Provider"]

Provider = Literal["openai", "anthropic", "openai-compatible"]
OutputFormat = Literal["typed", "paper"]

DEFAULT_MODELS: dict[str, str] = {"openai": "gpt-4.1", "anthropic": "claude-sonnet-5-5"}
"""GPT-4.1 is the paper's best model; the Anthropic default is a current Sonnet."""
DEFAULT_COMPATIBLE_URL = "http://localhost:11434/v1"
"""Ollama's OpenAI-compatible endpoint; vLLM and llama.cpp serve the same API elsewhere."""
_KEY_VARS: dict[str, str] = {"openai": "OPENAI_API_KEY", "anthropic": "ANTHROPIC_API_KEY"}

_ENV: dict[str, str] = {
    "provider": "SITETWIN_LLM_BACKEND",
    "model": "SITETWIN_LLM_MODEL",
    "base_url": "SITETWIN_LLM_BASE_URL",
    "api_key": "SITETWIN_LLM_API_KEY",
    "timeout_s": "SITETWIN_LLM_TIMEOUT",
    "retries": "SITETWIN_LLM_RETRIES",
    "prompt": "SITETWIN_LLM_PROMPT",
    "output": "SITETWIN_LLM_FORMAT",
    "temperature": "SITETWIN_LLM_TEMPERATURE",
    "hybrid_threshold": "SITETWIN_LLM_HYBRID_THRESHOLD",
}


class LLMSettings(BaseModel):
    """How to reach a model and how to ask it."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    provider: Provider = "openai"
    model: str | None = None
    base_url: str | None = None
    api_key: SecretStr | None = None
    timeout_s: Annotated[float, Field(gt=0)] = 60.0
    retries: Annotated[int, Field(ge=0, le=2)] = 2
    """Times an answer with validation errors goes back to the model (the issue: at most 2)."""
    network_retries: Annotated[int, Field(ge=0, le=5)] = 1
    """Times the SDK itself retries a failed connection, 429 or 5xx."""
    prompt: Path | None = None
    output: OutputFormat = "typed"
    temperature: Annotated[float, Field(ge=0, le=2)] | None = None
    max_tokens: Annotated[int, Field(ge=256)] = 4096
    hybrid_threshold: Annotated[float, Field(ge=0, le=1)] = 0.8
    """``hybrid`` asks the model about rule readings below this confidence (and questions)."""

    @classmethod
    def from_env(cls, env: Mapping[str, str] | None = None, **overrides: Any) -> LLMSettings:
        """Keyword arguments first, then ``SITETWIN_LLM_*``; a bad value names its source."""
        source = os.environ if env is None else env
        values: dict[str, Any] = {}
        origin: dict[str, str] = {}
        for name, var in _ENV.items():
            raw = source.get(var, "").strip()
            if raw:
                values[name], origin[name] = raw, var
        for name, value in overrides.items():
            if value is not None:
                values[name], origin[name] = value, name
        if "provider" not in overrides and values.get("provider") not in (
            None,
            *get_args(Provider),
        ):
            choices = ", ".join(get_args(Provider))
            raise LLMConfigError(
                f"unknown backend {values['provider']!r} (choose from {choices})",
                field=origin["provider"],
            )
        try:
            return cls.model_validate(values)
        except ValidationError as e:
            err = e.errors()[0]
            name = str(err["loc"][0]) if err["loc"] else "settings"
            raise LLMConfigError(err["msg"], field=origin.get(name, name)) from None

    def resolved_model(self) -> str:
        """The model to ask; openai-compatible servers have no default."""
        if self.model:
            return self.model
        if self.provider in DEFAULT_MODELS:
            return DEFAULT_MODELS[self.provider]
        raise LLMConfigError(
            "an openai-compatible server needs a model name (set SITETWIN_LLM_MODEL or --model)",
            field="model",
        )

    def resolved_base_url(self) -> str | None:
        if self.base_url:
            return self.base_url
        return DEFAULT_COMPATIBLE_URL if self.provider == "openai-compatible" else None

    def resolved_key(self, env: Mapping[str, str] | None = None) -> str:
        """The API key, or a clear error naming the variable to set."""
        if self.api_key is not None and self.api_key.get_secret_value():
            return self.api_key.get_secret_value()
        source = os.environ if env is None else env
        var = _KEY_VARS.get(self.provider)
        if var and source.get(var, "").strip():
            return source[var].strip()
        if self.provider == "openai-compatible":
            return "not-needed"  # local servers ignore it, the SDK insists on one
        raise LLMConfigError(
            f"no API key for {self.provider}: set {var} (or SITETWIN_LLM_API_KEY)",
            field="api_key",
        )
