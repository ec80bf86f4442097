"""Dependencies of the routes (``Annotated``, as in the FastAPI full-stack template).

Authentication comes first in every protected route, so an unauthenticated caller learns
nothing (not even whether a site exists): ``Viewer`` / ``Operator`` / ``Admin`` check the
bearer token's role, ``SiteDep`` and friends also check that the token covers the site of
the path. ``StreamSiteDep`` also takes the token from ``?access_token=`` because a browser's
``EventSource`` cannot set headers.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Annotated

from fastapi import Depends, Path, Request
from fastapi.security import APIKeyQuery, HTTPAuthorizationCredentials, HTTPBearer

from sitetwin.api.auth import Principal, Role
from sitetwin.api.errors import ApiError
from sitetwin.api.runtime import Runtime, SiteHandle

__all__ = [
    "Admin",
    "AdminSiteDep",
    "Operator",
    "OperatorSiteDep",
    "RuntimeDep",
    "SiteDep",
    "StreamSiteDep",
    "Viewer",
]

_bearer = HTTPBearer(
    auto_error=False, description="`Authorization: Bearer stk_…` (sitetwin token create)"
)
_query = APIKeyQuery(
    name="access_token",
    auto_error=False,
    description="The token as a query parameter, for EventSource (event stream only)",
)
_CHALLENGE = {"WWW-Authenticate": "Bearer"}


def get_runtime(request: Request) -> Runtime:
    runtime: Runtime = request.app.state.runtime
    return runtime


RuntimeDep = Annotated[Runtime, Depends(get_runtime)]
Credentials = Annotated[HTTPAuthorizationCredentials | None, Depends(_bearer)]
QueryToken = Annotated[str | None, Depends(_query)]


def _verify(runtime: Runtime, token: str | None) -> Principal:
    if not token:
        raise ApiError(401, "missing bearer token", field="Authorization", headers=_CHALLENGE)
    principal = runtime.tokens.verify(token)
    if principal is None:
        raise ApiError(401, "invalid or revoked token", field="Authorization", headers=_CHALLENGE)
    return principal


def authenticated(runtime: RuntimeDep, credentials: Credentials) -> Principal:
    return _verify(runtime, credentials.credentials if credentials is not None else None)


def stream_authenticated(
    runtime: RuntimeDep, credentials: Credentials, access_token: QueryToken
) -> Principal:
    return _verify(runtime, credentials.credentials if credentials is not None else access_token)


def require(role: Role) -> Callable[[Principal], Principal]:
    def check(principal: Annotated[Principal, Depends(authenticated)]) -> Principal:
        if not principal.can(role):
            raise ApiError(
                403, f"this needs the {role.value} role (token has {principal.role.value})"
            )
        return principal

    return check


Viewer = Annotated[Principal, Depends(require(Role.VIEWER))]
Operator = Annotated[Principal, Depends(require(Role.OPERATOR))]
Admin = Annotated[Principal, Depends(require(Role.ADMIN))]
SitePath = Annotated[str, Path(description="Site id", max_length=100)]


def _site(runtime: Runtime, principal: Principal, site: str) -> SiteHandle:
    if not principal.sees(site):
        raise ApiError(403, f"this token is not for site {site!r}", field="site")
    return runtime.handle(site)


def viewer_site(runtime: RuntimeDep, principal: Viewer, site: SitePath) -> SiteHandle:
    return _site(runtime, principal, site)


def operator_site(runtime: RuntimeDep, principal: Operator, site: SitePath) -> SiteHandle:
    return _site(runtime, principal, site)


def admin_site(runtime: RuntimeDep, principal: Admin, site: SitePath) -> SiteHandle:
    return _site(runtime, principal, site)


def stream_site(
    runtime: RuntimeDep,
    principal: Annotated[Principal, Depends(stream_authenticated)],
    site: SitePath,
) -> SiteHandle:
    return _site(runtime, principal, site)


SiteDep = Annotated[SiteHandle, Depends(viewer_site)]
OperatorSiteDep = Annotated[SiteHandle, Depends(operator_site)]
AdminSiteDep = Annotated[SiteHandle, Depends(admin_site)]
StreamSiteDep = Annotated[SiteHandle, Depends(stream_site)]
