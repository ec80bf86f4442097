"""The browser for the UI tests: Playwright driving Debian's Chromium (never a downloaded
browser), one profile per test module; each test opens its own pages.

Module scope, not session: Playwright's sync API keeps an event loop running in the main
thread while it is open, which would break every later test that calls ``asyncio.run``."""

from __future__ import annotations

from collections.abc import Callable, Iterator

import pytest
from playwright.sync_api import BrowserContext, Playwright, sync_playwright

from sitetwin.bench.uiserve import chromium, find_chromium
from ui.support import Watched


@pytest.fixture(scope="module")
def playwright() -> Iterator[Playwright]:
    if find_chromium() is None:
        pytest.fail("no Chromium: run scripts/bootstrap.sh (apt-get install chromium)")
    with sync_playwright() as p:
        yield p


@pytest.fixture(scope="module")
def browser(playwright: Playwright) -> Iterator[BrowserContext]:
    with chromium(playwright, viewport={"width": 1280, "height": 800}) as ctx:
        yield ctx


@pytest.fixture
def open_page(browser: BrowserContext) -> Iterator[Callable[..., Watched]]:
    """``open_page(width, height)``: a new tab; closed, and checked for console errors,
    when the test ends."""
    pages: list[Watched] = []

    def make(width: int = 1280, height: int = 800) -> Watched:
        page = browser.new_page()
        page.set_viewport_size({"width": width, "height": height})
        w = Watched(page)
        pages.append(w)
        return w

    yield make
    for w in pages:
        w.page.close()
    for w in pages:
        w.assert_clean()
