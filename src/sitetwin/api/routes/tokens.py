"""Tokens (admin): create one (the secret is shown once), list them, revoke one."""

from __future__ import annotations

from fastapi import APIRouter, Response, status

from sitetwin.api.auth import TokenInfo
from sitetwin.api.deps import Admin, RuntimeDep
from sitetwin.api.errors import ApiError
from sitetwin.api.schemas.common import ERRORS, ErrorPublic
from sitetwin.api.schemas.tokens import TokenCreate, TokenCreated

__all__ = ["router"]

router = APIRouter(prefix="/api/tokens", tags=["tokens"], responses=ERRORS)


@router.get("", summary="Every token (never the secrets)")
def list_tokens(runtime: RuntimeDep, _admin: Admin) -> list[TokenInfo]:
    return runtime.tokens.list()


@router.post("", status_code=status.HTTP_201_CREATED, summary="A new token")
def create_token(runtime: RuntimeDep, _admin: Admin, body: TokenCreate) -> TokenCreated:
    issued = runtime.tokens.create(body.role, body.name, body.sites)
    return TokenCreated(token=issued.token, info=issued.info)


@router.delete(
    "/{token_id}",
    status_code=status.HTTP_204_NO_CONTENT,
    summary="Revoke a token",
    responses={404: {"model": ErrorPublic}},
)
def revoke_token(runtime: RuntimeDep, _admin: Admin, token_id: str) -> Response:
    if not runtime.tokens.revoke(token_id):
        raise ApiError(404, f"unknown token {token_id!r}", field="token_id")
    return Response(status_code=204)
