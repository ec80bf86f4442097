"""Interventions: text (or typed changes) → a preview; confirm applies and replans."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Header, status

from sitetwin.api.deps import OperatorSiteDep, SiteDep
from sitetwin.api.errors import ApiError
from sitetwin.api.runtime import SiteHandle
from sitetwin.api.schemas.commands import (
    ConfirmResult,
    InterventionCreate,
    InterventionPublic,
    RejectCreate,
)
from sitetwin.api.schemas.common import ERRORS, ErrorPublic
from sitetwin.api.views import intervention_public, plan_public
from sitetwin.twin.state import InterventionState

__all__ = ["router"]

router = APIRouter(
    prefix="/api/sites/{site}/interventions",
    tags=["interventions"],
    responses={
        **ERRORS,
        404: {"model": ErrorPublic, "description": "No such site or intervention"},
        409: {"model": ErrorPublic, "description": "Decided already, or no plan fits"},
        422: {"model": ErrorPublic},
    },
)
IdempotencyKey = Annotated[
    str | None,
    Header(max_length=200, description="Retrying with the same key returns the first answer"),
]


def _known(handle: SiteHandle, intervention: str) -> InterventionState:
    i = handle.site.state.interventions.get(intervention)
    if i is None:
        raise ApiError(404, f"unknown intervention {intervention!r}", field="intervention")
    return i


@router.get("", summary="Every intervention, oldest first")
def list_interventions(handle: SiteDep) -> list[InterventionPublic]:
    return [intervention_public(i) for i in handle.site.state.interventions.values()]


@router.get("/{intervention}", summary="One intervention")
def get_intervention(handle: SiteDep, intervention: str) -> InterventionPublic:
    return intervention_public(_known(handle, intervention))


@router.post(
    "",
    status_code=status.HTTP_201_CREATED,
    summary="Read a site update and preview its changes; nothing is applied",
)
async def create_intervention(
    handle: OperatorSiteDep,
    body: InterventionCreate,
    idempotency_key: IdempotencyKey = None,
) -> InterventionPublic:
    received = await handle.site.receive_intervention(
        body.text, changes=body.changes or None, key=_key("intervention", idempotency_key)
    )
    return intervention_public(received)


@router.post("/{intervention}/confirm", summary="Apply the previewed changes and replan")
async def confirm_intervention(handle: OperatorSiteDep, intervention: str) -> ConfirmResult:
    _known(handle, intervention)
    adopted = await handle.site.confirm_intervention(intervention)
    return ConfirmResult(
        intervention=intervention_public(handle.site.state.interventions[intervention]),
        plan=plan_public(adopted) if adopted is not None else None,
    )


@router.post("/{intervention}/reject", summary="Drop the intervention; nothing changes")
async def reject_intervention(
    handle: OperatorSiteDep, intervention: str, body: RejectCreate | None = None
) -> InterventionPublic:
    _known(handle, intervention)
    rejected = await handle.site.reject_intervention(
        intervention, reason=body.reason if body is not None else ""
    )
    return intervention_public(rejected)


def _key(kind: str, key: str | None) -> str | None:
    return f"api:{kind}:{key}" if key else None
