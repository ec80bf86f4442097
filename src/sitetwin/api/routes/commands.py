"""Operator commands that change the plan: typed changes, disruptions, replan now."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Header, status

from sitetwin.api.deps import OperatorSiteDep
from sitetwin.api.disrupt import disrupt
from sitetwin.api.schemas.commands import (
    ChangeResult,
    ChangesCreate,
    DisruptionCreate,
    DisruptionResult,
    ReplanCreate,
)
from sitetwin.api.schemas.common import ERRORS, ErrorPublic
from sitetwin.api.schemas.plans import PlanVersionPublic
from sitetwin.api.views import plan_public

__all__ = ["router"]

router = APIRouter(
    prefix="/api/sites/{site}",
    tags=["commands"],
    responses={
        **ERRORS,
        404: {"model": ErrorPublic, "description": "No such site"},
        409: {"model": ErrorPublic, "description": "No feasible plan: nothing was changed"},
        422: {"model": ErrorPublic, "description": "The change names unknown ids, loops, ..."},
    },
)
IdempotencyKey = Annotated[
    str | None,
    Header(max_length=200, description="Retrying with the same key applies the change once"),
]


@router.post("/changes", summary="Apply typed changes and replan (all or nothing)")
async def submit_changes(
    handle: OperatorSiteDep, body: ChangesCreate, idempotency_key: IdempotencyKey = None
) -> ChangeResult:
    site = handle.site
    key = f"api:changes:{idempotency_key}" if idempotency_key else None
    adopted = await site.submit_changes(body.changes, source="typed", key=key)
    current = adopted if adopted is not None else site.state.current
    assert current is not None
    return ChangeResult(plan=plan_public(current), duplicate=adopted is None)


@router.post(
    "/disruptions",
    status_code=status.HTTP_202_ACCEPTED,
    summary="Report a robot down or repaired, a late material, a slow task",
)
async def report_disruption(handle: OperatorSiteDep, body: DisruptionCreate) -> DisruptionResult:
    adopted = await disrupt(
        handle,
        body.kind,
        robot=body.robot,
        task=body.task,
        material=body.material,
        factor=body.factor,
        until_hours=body.until_hours,
        detail=body.detail,
    )
    return DisruptionResult(
        accepted_by="simulation" if handle.sim is not None else "twin",
        plan=plan_public(adopted) if adopted is not None else None,
    )


@router.post("/replan", summary="Replan now (started work stays frozen)")
async def replan(handle: OperatorSiteDep, body: ReplanCreate | None = None) -> PlanVersionPublic:
    adopted = await handle.site.replan(body.reason if body is not None else "operator request")
    return plan_public(adopted)
