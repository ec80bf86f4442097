"""Command-line options shared by the bench commands that solve in parallel."""

from __future__ import annotations

from enum import StrEnum
from importlib.util import find_spec
from typing import Annotated

import typer

__all__ = [
    "Executor",
    "ExecutorOpt",
    "RayAddressOpt",
    "check_address",
    "executor_argv",
    "executor_settings",
    "require",
]


class Executor(StrEnum):
    process = "process"
    ray = "ray"


ExecutorOpt = Annotated[
    Executor,
    typer.Option(help="process: --jobs worker processes here; ray: --jobs Ray tasks at a time."),
]
RayAddressOpt = Annotated[
    str | None,
    typer.Option(
        "--ray-address", help="Ray cluster to connect to (default: a local Ray for the run)."
    ),
]


def require(module: str, extra: str, option: str) -> None:
    """A usage error (exit 2) if an optional dependency an option needs is not installed."""
    if find_spec(module) is None:
        raise typer.BadParameter(
            f"needs {module}, which is not installed: pip install 'sitetwin[{extra}]'",
            param_hint=option,
        )


def check_address(executor: Executor, address: str | None) -> None:
    """``--ray-address`` only means something with ``--executor ray``, which needs Ray."""
    if address is not None and executor is not Executor.ray:
        raise typer.BadParameter("--ray-address needs --executor ray", param_hint="--ray-address")
    if executor is Executor.ray:
        require("ray", "ray", "--executor")


def executor_argv(executor: Executor, address: str | None) -> list[str]:
    """The options as they appear in a report's command line (nothing for the default)."""
    argv = ["--executor", executor.value] if executor is not Executor.process else []
    return argv + (["--ray-address", address] if address else [])


def executor_settings(executor: Executor, address: str | None) -> dict[str, object]:
    if executor is Executor.process:
        return {"executor": "worker processes"}
    return {"executor": f"Ray ({address or 'local'})"}
