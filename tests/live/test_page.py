"""The live page in a real browser: Debian's Chromium (software WebGL), driven by Playwright.

The page is viser's web client; it renders once its websocket has the scene, so the test
waits for the panel's content, not for the load event."""

from __future__ import annotations

import io
import time

import numpy as np
import pytest
from PIL import Image
from playwright.sync_api import Browser, Page, sync_playwright

from tests.live.conftest import LiveServer

CHROMIUM = "/usr/bin/chromium"
ARGS = ["--use-angle=swiftshader", "--enable-unsafe-swiftshader"]  # WebGL without a GPU


@pytest.fixture(scope="module")
def browser() -> Browser:
    with sync_playwright() as playwright:
        launched = playwright.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        yield launched
        launched.close()


@pytest.fixture(scope="module")
def page(browser: Browser, live: LiveServer) -> Page:
    opened = browser.new_page(viewport={"width": 1000, "height": 600})
    opened.goto(live.page)
    opened.locator("label", has_text="yumi_joint_1_l (deg)").first.wait_for(timeout=60_000)
    return opened


def test_the_page_renders_the_robot(page: Page):
    """The 3-D view (left of the panel) is not blank: the robot and objects are drawn."""
    time.sleep(2.0)  # the first frames with the meshes
    shot = Image.open(io.BytesIO(page.screenshot(clip={"x": 0, "y": 100, "width": 480,
                                                       "height": 420}))).convert("L")
    pixels = np.asarray(shot, dtype=float)
    assert pixels.std() > 8.0, f"the view looks blank (std {pixels.std():.1f})"
    assert (pixels < 200).mean() > 0.01  # something darker than the background and grid


def test_moving_a_joint_slider_jogs_the_arm(page: Page, live: LiveServer):
    before = live.get("/pose/left_arm").body
    label = page.locator("label", has_text="yumi_joint_1_l (deg)").first
    number = label.locator("xpath=ancestor::div[2]").locator("input[inputmode=decimal]")
    wanted = 25.0 if abs(before["jvector"][0] - 25.0) > 1 else -25.0
    number.fill(str(wanted))
    number.press("Enter")
    deadline = time.monotonic() + 20
    while True:
        now = live.get("/pose/left_arm").body
        if abs(now["jvector"][0] - wanted) < 0.05 or time.monotonic() > deadline:
            break
        time.sleep(0.1)
    assert now["jvector"][0] == pytest.approx(wanted, abs=0.05)
    assert now["jvector"][1:] == pytest.approx(before["jvector"][1:], abs=1e-6)
    assert now["cvector"] != before["cvector"]
