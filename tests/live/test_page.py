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
    """The 3-D view around the robot (the middle of the page, left of the panel) is not
    blank: the robot and the objects are drawn on the white background."""
    for close in page.locator("button.mantine-Notification-closeButton").all():
        close.click()  # "Software WebGL rendering detected", over the view
    time.sleep(1.0)
    shot = page.screenshot(clip={"x": 200, "y": 120, "width": 400, "height": 400})
    pixels = np.asarray(Image.open(io.BytesIO(shot)).convert("L"), dtype=float)
    # The grid alone shades a few percent of this square with light grey; the robot and the
    # table shade about a fifth of it, some of it dark (the grippers, the edges).
    shaded, dark = (pixels < 235).mean(), (pixels < 200).mean()
    assert pixels.std() > 15.0 and shaded > 0.10 and dark > 0.01, (
        f"the view looks blank (std {pixels.std():.1f}, {shaded:.1%} shaded, {dark:.1%} dark)")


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
