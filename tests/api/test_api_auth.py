"""Every route refuses a caller without a token (401) and one with the wrong role or for
another site (403); the walk goes over the OpenAPI route list, so a new route is covered."""

from __future__ import annotations

from collections.abc import Iterator

import httpx
import pytest

from api.support import ServerThread, site_config, wait_for
from sitetwin.api.auth import Role
from sitetwin.domain import paper_case_study

SITE = "case"
PUBLIC = {("/healthz", "get"), ("/readyz", "get")}
ANY_TOKEN = {("/api/me", "get"), ("/api/sites", "get")}
"""Not about one site and open to every role: no token is 'wrong' for them."""
ADMIN = {("/api/sites", "post"), ("/api/tokens", "get"), ("/api/tokens", "post")}


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[ServerThread]:
    url = f"sqlite:///{tmp_path_factory.mktemp('auth') / 'api.db'}"
    with ServerThread(url, [(site_config(SITE, None), paper_case_study())]) as s:
        wait_for(lambda: True if not s.runtime.handle(SITE).running else None, 60, what="the run")
        yield s


def required_role(path: str, method: str) -> Role:
    if (path, method) in ADMIN or path.startswith("/api/tokens"):
        return Role.ADMIN
    return Role.VIEWER if method == "get" else Role.OPERATOR


def routes(server: ServerThread) -> list[tuple[str, str]]:
    spec = server.app.openapi()
    return [(path, method) for path, ops in spec["paths"].items() for method in ops]


def concrete(path: str, intervention: str) -> str:
    ids = {
        "site": SITE,
        "task": "T1",
        "robot": "R1-1",
        "material": "M-T1",
        "version": "1",
        "intervention": intervention,
        "token_id": "tok_000000000000",
    }
    for name, value in ids.items():
        path = path.replace("{" + name + "}", value)
    assert "{" not in path, f"no test value for a parameter of {path}"
    return path


def call(client: httpx.Client, method: str, path: str) -> httpx.Response:
    if path.endswith("/stream"):
        with client.stream(method.upper(), path) as r:
            r.read()
            return r
    return client.request(method.upper(), path, json={} if method == "post" else None)


def test_every_route_needs_the_right_token(server: ServerThread) -> None:
    operator = server.client(Role.OPERATOR)
    made = operator.post(f"/api/sites/{SITE}/interventions", json={"text": "T7 takes 2 hours"})
    assert made.status_code == 201, made.text
    intervention = made.json()["id"]
    elsewhere = server.runtime.tokens.create(Role.ADMIN, "other site", ["elsewhere"]).token
    clients = {
        "none": server.client(None),
        "garbage": server.client(token="stk_not-a-real-token"),
        "elsewhere": server.client(token=elsewhere),
        **{role.value: server.client(role) for role in Role},
    }
    walked = routes(server)
    assert len(walked) >= 30
    assert set(walked) >= PUBLIC
    for path, method in walked:
        url = concrete(path, intervention)
        if (path, method) in PUBLIC:
            assert call(clients["none"], method, url).status_code in (200, 503)
            continue
        for who in ("none", "garbage"):
            r = call(clients[who], method, url)
            assert r.status_code == 401, (who, method, path, r.text)
            assert r.headers["www-authenticate"] == "Bearer"
            assert set(r.json()) == {"error", "field"}
        need = required_role(path, method)
        for role in Role:
            if role.rank < need.rank:
                r = call(clients[role.value], method, url)
                assert r.status_code == 403, (role, method, path, r.text)
                assert need.value in r.json()["error"]
        if path.startswith("/api/sites/{site}"):
            r = call(clients["elsewhere"], method, url)
            assert r.status_code == 403, ("elsewhere", method, path, r.text)
            assert r.json()["field"] == "site"
        else:
            assert (path, method) in ANY_TOKEN | ADMIN or path.startswith("/api/tokens"), path
        if method == "get" and not path.endswith("/stream"):
            allowed = call(clients[need.value], method, url)
            assert allowed.status_code not in (401, 403), (method, path, allowed.text)


def test_the_query_token_is_for_the_stream_only(server: ServerThread) -> None:
    anonymous = server.client(None)
    token = server.tokens[Role.VIEWER]
    r = anonymous.get(f"/api/sites/{SITE}", params={"access_token": token})
    assert r.status_code == 401
    with anonymous.stream(
        "GET", f"/api/sites/{SITE}/stream", params={"access_token": token, "since": 0}
    ) as stream:
        assert stream.status_code == 200
        assert stream.headers["content-type"].startswith("text/event-stream")
        for line in stream.iter_lines():
            if line.startswith("id: "):
                assert line == "id: 1"
                break


def test_a_revoked_token_is_refused_at_once(server: ServerThread) -> None:
    admin = server.client(Role.ADMIN)
    made = admin.post("/api/tokens", json={"role": "viewer", "name": "temp"})
    assert made.status_code == 201
    token, token_id = made.json()["token"], made.json()["info"]["id"]
    viewer = server.client(token=token)
    assert viewer.get("/api/me").json()["role"] == "viewer"
    listed = admin.get("/api/tokens").json()
    assert token_id in [t["id"] for t in listed]
    assert token not in str(listed)
    assert admin.delete(f"/api/tokens/{token_id}").status_code == 204
    assert viewer.get("/api/me").status_code == 401
    assert admin.delete(f"/api/tokens/{token_id}").status_code == 404


def test_me_says_what_the_ui_may_show(server: ServerThread) -> None:
    me = server.client(Role.VIEWER).get("/api/me").json()
    assert (me["role"], me["can_operate"], me["can_admin"]) == ("viewer", False, False)
    me = server.client(Role.OPERATOR).get("/api/me").json()
    assert (me["can_operate"], me["can_admin"]) == (True, False)
