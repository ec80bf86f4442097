"""Sites: list (what the token may see), one site's summary, create (admin); the caller."""

from __future__ import annotations

from fastapi import APIRouter, status

from sitetwin.api.auth import Role
from sitetwin.api.deps import Admin, RuntimeDep, SiteDep, Viewer
from sitetwin.api.registry import SiteConfig
from sitetwin.api.schemas.common import ERRORS, ErrorPublic, Public
from sitetwin.api.schemas.sites import SiteCreate, SitePublic
from sitetwin.api.schemas.tokens import MePublic
from sitetwin.api.views import site_public
from sitetwin.twin.orchestrator import state_digest
from sitetwin.twin.state import TwinState

__all__ = ["router"]

router = APIRouter(prefix="/api", tags=["sites"], responses=ERRORS)


@router.get("/me", summary="Who the token belongs to and what it may do")
def me(principal: Viewer) -> MePublic:
    return MePublic(
        token_id=principal.token_id,
        role=principal.role,
        name=principal.name,
        sites=principal.sites,
        can_operate=principal.can(Role.OPERATOR),
        can_admin=principal.can(Role.ADMIN),
    )


@router.get("/sites", summary="Sites this token may see")
def list_sites(runtime: RuntimeDep, principal: Viewer) -> list[SitePublic]:
    return [site_public(h) for sid, h in sorted(runtime.handles.items()) if principal.sees(sid)]


@router.post(
    "/sites",
    status_code=status.HTTP_201_CREATED,
    summary="Open a new site with its project and fleet (admin); plan v1 is adopted",
    responses={409: {"model": ErrorPublic}, 422: {"model": ErrorPublic}},
)
async def create_site(runtime: RuntimeDep, _admin: Admin, body: SiteCreate) -> SitePublic:
    handle = await runtime.create(SiteConfig(id=body.id, fleet=body.fleet), body.project)
    return site_public(handle)


@router.get("/sites/{site}", summary="A site at a glance", responses={404: {"model": ErrorPublic}})
def get_site(handle: SiteDep) -> SitePublic:
    return site_public(handle)


class StatePublic(Public):
    revision: int
    digest: str
    """SHA-256 of the state: equal to ``state_digest(fold(events))`` of the log."""
    state: TwinState


@router.get("/sites/{site}/state", summary="The whole twin state (the fold of the log)")
def get_state(handle: SiteDep) -> StatePublic:
    state = handle.site.state
    return StatePublic(revision=state.revision, digest=state_digest(state), state=state)
