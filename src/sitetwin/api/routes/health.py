"""Liveness and readiness: public, for load balancers and orchestrators."""

from __future__ import annotations

from fastapi import APIRouter
from fastapi.responses import JSONResponse

from sitetwin.api.deps import RuntimeDep
from sitetwin.api.errors import error_response
from sitetwin.api.schemas.common import ErrorPublic, Public

__all__ = ["router"]

router = APIRouter(tags=["health"])


class Health(Public):
    status: str


class Ready(Public):
    status: str
    sites: list[str]


@router.get("/healthz", summary="The process is alive")
def healthz() -> Health:
    return Health(status="ok")


@router.get(
    "/readyz",
    summary="The database answers and every site is open",
    responses={503: {"model": ErrorPublic, "description": "Not ready, and why"}},
    response_model=Ready,
)
def readyz(runtime: RuntimeDep) -> Ready | JSONResponse:
    problem = runtime.readiness()
    if problem is not None:
        return error_response(503, problem)
    return Ready(status="ready", sites=sorted(runtime.handles))
