"""``ui_router``: every UI route in one router, for the API app to include."""

from __future__ import annotations

from fastapi import APIRouter

from sitetwin.ui import actions, panels, signin, static_files, transcribe

__all__ = ["ui_router"]

ui_router = APIRouter(include_in_schema=False)
for _module in (static_files, signin, panels, actions, transcribe):
    ui_router.include_router(_module.router)
