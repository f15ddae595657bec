"""Take docs/images/live.png, the README's picture of `rdsl live` (run from the repository
root: `python docs/images/take_live_screenshot.py`). Starts `rdsl live` on Stenmark's `give`,
moves the timeline to where the arms carry the bar, and saves a 256-colour PNG."""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

from PIL import Image
from playwright.sync_api import sync_playwright

ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "docs" / "images" / "live.png"
AT_SECONDS = "2.4"


def main() -> None:
    process = subprocess.Popen(
        [sys.executable, "-m", "rdsl", "live", "examples/stenmark/give.rdsl", "--no-browser",
         "--port", "0"], cwd=ROOT, stdout=subprocess.PIPE, text=True)
    assert process.stdout is not None
    page_url = ""
    for line in process.stdout:
        if line.startswith("page: "):
            page_url = line.split(": ", 1)[1].strip()
            break
    try:
        with sync_playwright() as playwright:
            browser = playwright.chromium.launch(
                executable_path="/usr/bin/chromium",
                args=["--use-angle=swiftshader", "--enable-unsafe-swiftshader"])
            page = browser.new_page(viewport={"width": 1000, "height": 620})
            page.goto(page_url)
            timeline = page.locator("label", has_text="time (s)").first
            timeline.wait_for(timeout=60_000)
            number = timeline.locator("xpath=ancestor::div[2]").locator(
                "input[inputmode=decimal]")
            number.fill(AT_SECONDS)
            number.press("Enter")
            for close in page.locator("button.mantine-Notification-closeButton").all():
                close.click()  # "Software WebGL rendering detected"
            time.sleep(3.0)
            page.screenshot(path=str(OUT))
            browser.close()
    finally:
        process.terminate()
        process.wait(timeout=30)
    image = Image.open(OUT).convert("RGB").quantize(colors=256)
    image.save(OUT, optimize=True)
    print(f"wrote {OUT} ({OUT.stat().st_size // 1024} KB)")


if __name__ == "__main__":
    main()
