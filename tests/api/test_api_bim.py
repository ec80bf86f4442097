"""The site's IFC model over HTTP (download with a SHA-256 ETag) and the site view's element
footprints, joined with the tasks that build them."""

from __future__ import annotations

import hashlib
from pathlib import Path

import pytest

from api.support import ServerThread, wait_for
from sitetwin.api.auth import Role
from sitetwin.api.demo import SITE, demo_files

pytest.importorskip("ifcopenshell")


def test_model_download_and_elements(sqlite_url: str, tmp_path: Path) -> None:
    files = demo_files(tmp_path, speed=None)
    assert files.config.bim is not None, files.described
    with ServerThread(sqlite_url, [(files.config, files.project)]) as server:
        api = server.client(Role.VIEWER)
        r = api.get(f"/api/sites/{SITE}/bim/model.ifc")
        assert r.status_code == 200, r.text
        assert r.content.startswith(b"ISO-10303-21")
        assert r.headers["etag"] == f'"{hashlib.sha256(r.content).hexdigest()}"'
        assert r.headers["content-type"].startswith("application/x-step")
        assert "demo-building.ifc" in r.headers["content-disposition"]

        def revalidated() -> bool | None:
            """304 for an unchanged model; a model written meanwhile has a new ETag."""
            first = api.get(f"/api/sites/{SITE}/bim/model.ifc")
            tag = first.headers["etag"]
            again = api.get(f"/api/sites/{SITE}/bim/model.ifc", headers={"If-None-Match": tag})
            if again.status_code == 304:
                assert not again.content
                return True
            assert again.status_code == 200 and again.headers["etag"] != tag
            return None

        wait_for(revalidated, 60, what="an unchanged model to revalidate")

        wait_for(lambda: True if not server.runtime.handle(SITE).running else None, 60, what="run")
        elements = api.get(f"/api/sites/{SITE}/bim/elements").json()
        by_name = {e["name"]: e for e in elements}
        wall = by_name["Wall A"]
        assert wall["ifc_class"] == "IfcWall"
        assert set(wall["tasks"]) == {"T6", "T13"}
        assert len(wall["footprint"]) >= 3
        assert wall["bbox"]["zmax"] > wall["bbox"]["zmin"]
        assert wall["state"] == "as_built"
        assert {e["state"] for e in elements if e["tasks"]} == {"as_built"}
        assert api.get(f"/api/sites/{SITE}").json()["has_bim"] is True

        # The served model itself is as-run: every linked element is as-built in its IFC.
        from sitetwin.bim.asbuilt import element_states
        from sitetwin.bim.links import load_links

        def downloaded_states() -> dict[str, str] | None:
            data = api.get(f"/api/sites/{SITE}/bim/model.ifc").content
            path = tmp_path / "downloaded.ifc"
            path.write_bytes(data)
            states = element_states(path)
            return states if set(states.values()) == {"as-built"} else None

        states = wait_for(downloaded_states, 60, what="as-built model")
        linked = set(load_links(files.config.bim.links or "").elements)
        assert linked and set(states) == linked
