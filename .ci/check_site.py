"""Check the built documentation site as a reader sees it: headless Chromium (Debian's) screenshots the index, the API
reference and one gallery page, and each must be a real page: the text a reader looks for is in it, and its
screenshot is not blank (enough of it differs from the background, in more than one shade). The pages with
equations must have them typeset by the bundled MathJax (no network is needed): the rendered DOM holds MathJax's
containers and no raw TeX delimiters. Every page of the tutorial and the gallery is checked so, with its own figure,
and no block of code, output or table on it may be cut at the column's edge: the page's own script measures each
one's scrolled width against its box.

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
GALLERY = ("plot_predict", "plot_invert", "plot_trade", "plot_requirement", "plot_gravity_models", "plot_calibrate",
           "plot_reproduce")
PAGES = {
    "index.html": ("which command or function answers which question", 0.02),
    "api.html": ("touchdown.kernels.stopping.penetration", 0.02),
    "auto_tutorial/plot_first_steps.html": ("sphx_glr_plot_first_steps_001.png", 0.03),  # the tutorial's figure
    **{f"auto_examples/{name}.html": (f"sphx_glr_{name}_001.png", 0.02) for name in GALLERY},  # each one's figure
}
#: Blocks a reader must see whole, and the most pixels their content may run past their box.
CUT_BLOCKS = "pre, div.highlight, div.sphx-glr-script-out, table"
CUT_TOLERANCE = 2
#: Measures, once the page has laid out, each block that runs past its box, and leaves the answer in the DOM.
MEASURE = """<script>
window.addEventListener("load", () => setTimeout(() => {
  const cut = [];
  document.querySelectorAll("%s").forEach((block) => {
    const over = block.scrollWidth - block.clientWidth;
    if (over > %d) cut.push(over + "px: " + block.textContent.trim().slice(0, 60).replace(/\\s+/g, " "));
  });
  document.body.setAttribute("data-cut", JSON.stringify(cut));
}, 300));
</script>""" % (CUT_BLOCKS, CUT_TOLERANCE)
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
        if page.startswith("auto_"):
            problems += _cut(html, page)
    for page in PAGES:  # raw TeX on any page fails; the pages with equations must have them typeset
        problems += _math(site / page, page, MATH_PAGES.get(page, 0))
    return problems


def _cut(html: Path, page: str) -> list[str]:
    """Problems with blocks of ``page`` cut at the column's edge: a copy of it beside it (its assets resolve the same)
    runs :data:`MEASURE` in Chromium, and the DOM it dumps says which blocks run past their box."""
    import json
    import re

    probe = html.with_name(html.stem + ".cutcheck.html")
    probe.write_text(html.read_text(encoding="utf-8").replace("</body>", MEASURE + "</body>"), encoding="utf-8")
    try:
        with tempfile.TemporaryDirectory() as profile:
            dom = subprocess.run(
                ["chromium", *FLAGS, f"--user-data-dir={profile}", "--dump-dom", probe.resolve().as_uri()],
                check=False, capture_output=True, text=True, timeout=120,
            ).stdout
    finally:
        probe.unlink(missing_ok=True)
    found = re.search(r'data-cut="([^"]*)"', dom)
    if found is None:
        return [f"{page}: the overflow measurement did not run"]
    cut = json.loads(found.group(1).replace("&quot;", '"').replace("&amp;", "&").replace("&lt;", "<").replace("&gt;", ">"))
    if cut:
        return [f"{page}: {len(cut)} block(s) cut at the column's edge: " + "; ".join(cut[:3])]
    print(f"{page}: no block cut at the column's edge")
    return []


def _math(html: Path, page: str, least: int) -> list[str]:
    """Problems with the typeset math of ``page``: its DOM after MathJax has run, read with network access off."""
    with tempfile.TemporaryDirectory() as profile:
        dom = subprocess.run(
            ["chromium", *FLAGS, "--proxy-server=127.0.0.1:9", f"--user-data-dir={profile}", "--dump-dom",
             html.resolve().as_uri()],
            check=False, capture_output=True, text=True, timeout=120,
        ).stdout
    typeset = dom.count("<mjx-container")
    if not dom:
        return [f"{page}: Chromium returned no DOM"]
    if typeset < least:
        return [f"{page}: {typeset} equations typeset (at least {least} expected): MathJax did not render offline"]
    body = dom.split("<body", 1)[-1]
    raw = [mark for mark in ("\\(", "\\[", "$$") if mark in body.replace("<mjx-container", "")]
    if raw:
        return [f"{page}: raw TeX delimiters {raw} left in the rendered page"]
    print(f"{page}: {typeset} equations typeset offline, no raw TeX")
    return []


if __name__ == "__main__":
    found = check(Path(sys.argv[1]), Path(sys.argv[2]))
    for problem in found:
        print(f"site check: {problem}", file=sys.stderr)
    sys.exit(1 if found else 0)
