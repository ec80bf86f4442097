"""Sign-in: the page sends the token once to learn who it belongs to and which sites it
may see. Always 200 (a wrong token is an answer, not an error), so a typo does not show
up as a failed request in the browser."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter
from pydantic import Field

from sitetwin.api.deps import RuntimeDep
from sitetwin.api.schemas.common import Public

__all__ = ["SignIn", "SignInResult", "SiteLink", "router"]

router = APIRouter(include_in_schema=False)


class SignIn(Public):
    token: Annotated[str, Field(max_length=200)]


class SiteLink(Public):
    id: str
    name: str
    url: str


class SignInResult(Public):
    ok: bool
    message: str
    role: str | None = None
    name: str = ""
    sites: tuple[SiteLink, ...] = ()


@router.post("/ui/signin")
def sign_in(runtime: RuntimeDep, body: SignIn) -> SignInResult:
    principal = runtime.tokens.verify(body.token.strip())
    if principal is None:
        return SignInResult(ok=False, message="This token is unknown or was revoked.")
    sites = [
        SiteLink(
            id=sid,
            name=h.site.state.project.name if h.site.state.project is not None else sid,
            url=f"/ui/sites/{sid}",
        )
        for sid, h in sorted(runtime.handles.items())
        if principal.sees(sid)
    ]
    role = principal.role.value
    return SignInResult(
        ok=True,
        message=f"Signed in as {role}" + (f" ({principal.name})" if principal.name else ""),
        role=role,
        name=principal.name,
        sites=sites,
    )
