"""The site's BIM model: the IFC file as it is now, and element footprints for the site view."""

from __future__ import annotations

import asyncio
from typing import Annotated, Any

from fastapi import APIRouter, Header, Response

from sitetwin.api.deps import SiteDep
from sitetwin.api.errors import ApiError
from sitetwin.api.registry import BimConfig
from sitetwin.api.runtime import SiteHandle
from sitetwin.api.schemas.common import ERRORS, ErrorPublic
from sitetwin.api.schemas.status import ElementPublic
from sitetwin.api.site_view import elements_view

__all__ = ["router"]

router = APIRouter(
    prefix="/api/sites/{site}/bim",
    tags=["bim"],
    responses={
        **ERRORS,
        404: {"model": ErrorPublic, "description": "No such site, or it has no model"},
        501: {"model": ErrorPublic, "description": "The bim extra is not installed"},
    },
)


def _bim() -> Any:
    try:
        import ifcopenshell  # noqa: F401

        from sitetwin import bim
    except ImportError:
        raise ApiError(501, "IFC support (the bim extra) is not installed here") from None
    return bim


def _config(handle: SiteHandle) -> BimConfig:
    if handle.config.bim is None:
        raise ApiError(404, f"site {handle.config.id!r} has no BIM model", field="site")
    return handle.config.bim


def _matches(if_none_match: str | None, etag: str) -> bool:
    if not if_none_match:
        return False
    tags = [t.strip().removeprefix("W/") for t in if_none_match.split(",")]
    return "*" in tags or etag in tags


@router.get(
    "/model.ifc",
    summary="Download the IFC model as it is now (ETag: its SHA-256)",
    response_class=Response,
    responses={200: {"content": {"application/x-step": {}}}, 304: {"description": "Unchanged"}},
)
async def model(
    handle: SiteDep, if_none_match: Annotated[str | None, Header(max_length=1000)] = None
) -> Response:
    bim = _bim()
    config = _config(handle)
    snapshot = await asyncio.to_thread(bim.current_model, config.model)
    etag = f'"{snapshot.sha256}"'
    headers = {"ETag": etag, "Cache-Control": "no-cache"}
    if _matches(if_none_match, etag):
        return Response(status_code=304, headers=headers)
    headers["Content-Disposition"] = f'attachment; filename="{snapshot.filename}"'
    headers["X-Model-Revision"] = str(snapshot.revision)
    return Response(snapshot.data, media_type=snapshot.media_type, headers=headers)


@router.get(
    "/elements", summary="Element footprints with the tasks that build them and their state"
)
async def elements(handle: SiteDep) -> list[ElementPublic]:
    bim = _bim()
    config = _config(handle)
    geometry = await asyncio.to_thread(bim.element_geometry, config.model)
    model_states = await asyncio.to_thread(bim.element_states, config.model)
    products = bim.load_links(config.links).products if config.links else {}
    return elements_view(geometry, products, handle.site.state, model_states)
