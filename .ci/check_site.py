"""Check the built documentation site as a reader sees it: headless Chromium (Debian's) screenshots the index, the API
reference and one gallery page, and each must be a real page: the text a reader looks for is in it, and its
screenshot is not blank (enough of it differs from the background, in more than one shade). The pages with
equations must have them typeset by the bundled MathJax (no network is needed): the rendered DOM holds MathJax's
containers and no raw TeX delimiters.

Usage: python .ci/check_site.py SITE_DIR SCREENSHOT_DIR
"""

import subprocess
import sys
import tempfile
from pathlib import Path

from PIL import Image

#: Pages whose equations must be typeset, and the least number of typeset equations each holds.
MATH_PAGES = {"api.html": 5}
#: Each page, the text it must hold, and the least share of its screenshot that must differ from the background.
#: A rendered page measured 3.6 % (index), 6.0 % (API) and 4.9 % (gallery, with its figure); a blank one is near 0.
PAGES = {
    "index.html": ("which command or function answers which question", 0.02),
    "api.html": ("touchdown.kernels.stopping.penetration", 0.02),
    "auto_examples/plot_predict.html": ("sphx_glr_plot_predict_001.png", 0.03),  # the example's own figure
    "auto_tutorial/plot_first_steps.html": ("sphx_glr_plot_first_steps_001.png", 0.03),  # the tutorial's figure
}
FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--hide-scrollbars",
    "--window-size=1280,1600",
    "--virtual-time-budget=4000",
]


def check(site: Path, shots: Path) -> list[str]:
    problems = []
    shots.mkdir(parents=True, exist_ok=True)
    for page, (text, share) in PAGES.items():
        html = site / page
        if not html.is_file():
            problems.append(f"{page}: not built")
            continue
        if text.lower() not in html.read_text(encoding="utf-8").lower():
            problems.append(f"{page}: does not say {text!r}")
        shot = shots / (page.replace("/", "_").replace(".html", ".png"))
        with tempfile.TemporaryDirectory() as profile:
            subprocess.run(
                ["chromium", *FLAGS, f"--user-data-dir={profile}", f"--screenshot={shot}", html.resolve().as_uri()],
                check=False,
                capture_output=True,
                timeout=120,
            )
        if not shot.is_file():
            problems.append(f"{page}: no screenshot")
            continue
        histogram = Image.open(shot).convert("L").histogram()  # 256 grey levels
        total = sum(histogram)
        background = max(range(256), key=histogram.__getitem__)
        differs = sum(n for level, n in enumerate(histogram) if abs(level - background) > 30) / total
        shades = sum(sum(histogram[i : i + 32]) > 0.001 * total for i in range(0, 256, 32))
        if differs < share or shades < 3:
            problems.append(f"{page}: looks blank ({differs:.1%} of the screenshot differs from the background)")
        else:
            print(f"{page}: {differs:.1%} of the screenshot is content, {shades} shades ({shot})")
    for page, least in MATH_PAGES.items():
        problems += _math(site / page, page, least)
    return problems


def _math(html: Path, page: str, least: int) -> list[str]:
    """Problems with the typeset math of ``page``: its DOM after MathJax has run, read with network access off."""
    with tempfile.TemporaryDirectory() as profile:
        dom = subprocess.run(
            ["chromium", *FLAGS, "--proxy-server=127.0.0.1:9", f"--user-data-dir={profile}", "--dump-dom",
             html.resolve().as_uri()],
            check=False, capture_output=True, text=True, timeout=120,
        ).stdout
    typeset = dom.count("<mjx-container")
    if typeset < least:
        return [f"{page}: {typeset} equations typeset (at least {least} expected): MathJax did not render offline"]
    body = dom.split("<body", 1)[-1]
    raw = [mark for mark in ("\\(", "\\[", "$$") if mark in body.replace("<mjx-container", "")]
    if raw:
        return [f"{page}: raw TeX delimiters {raw} left in the rendered page"]
    print(f"{page}: {typeset} equations typeset offline")
    return []


if __name__ == "__main__":
    found = check(Path(sys.argv[1]), Path(sys.argv[2]))
    for problem in found:
        print(f"site check: {problem}", file=sys.stderr)
    sys.exit(1 if found else 0)
