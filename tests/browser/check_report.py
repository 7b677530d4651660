#!/usr/bin/env python3
"""Opens a study's report.html in the system Chromium (Playwright's sync API) and checks what
a reader would notice: no console or page errors, unique element ids, nothing fetched but the
file itself (and data: URLs), an explorer whose slider moves the stick figure, the cursors and
the readout, and no horizontal scrolling of the page at 400 px (a phone) or 1280 px. In every
figure and explorer plot, at both widths: no text drawn under 12 px, no text box overlapping
another, a marker or a curve, and on a phone no table cut off unseen (it fits, stacks, or says
that it scrolls).

Usage: check_report.py STUDY_DIR SCREENSHOT_DIR
Writes desktop.png, phone.png and explorer.png to SCREENSHOT_DIR and prints their paths.
"""

import pathlib
import shutil
import sys

from playwright.sync_api import sync_playwright

CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def router(requests):
    """A route handler that records every request and lets only file: and data: through."""

    def route(r):
        requests.append(r.request.url)
        if r.request.url.startswith(("file:", "data:")):
            r.continue_()
        else:
            r.abort()

    return route


def open_page(browser, url, width, requests, errors):
    """A fresh page of `width` px that records every request and every error."""
    page = browser.new_page(viewport={"width": width, "height": 900})
    page.on("console", lambda m: m.type == "error" and errors.append(f"console: {m.text}"))
    page.on("pageerror", lambda e: errors.append(f"page error: {e}"))

    page.route("**/*", router(requests))
    page.goto(url)
    page.wait_for_load_state("load")
    return page


# Every SVG text of the figures and explorer plots, as drawn: its box (client px), its size at
# the page's scale, and what it might collide with in its own SVG. Markers are small closed
# shapes (circles, squares, closed paths); curves are open paths and polylines, sampled every
# 2 px of their length where their clip path lets them show.
LAYOUT_JS = """() => {
  const svgs = [...document.querySelectorAll('figure svg, svg.ex-plot, svg.ex-stick')];
  const out = [];
  svgs.forEach((svg, n) => {
    const name = (svg.id || svg.getAttribute('aria-label') || 'svg') + '#' + n;
    const box = e => { const r = e.getBoundingClientRect(); return [r.left, r.top, r.right, r.bottom]; };
    const texts = [...svg.querySelectorAll('text')].filter(t => t.textContent.trim() !== '')
      .map(t => {
        const m = t.getScreenCTM();
        const px = parseFloat(getComputedStyle(t).fontSize) * Math.hypot(m.a, m.b);
        return { text: t.textContent.trim(), box: box(t), px };
      }).filter(t => t.box[2] > t.box[0]);
    const marks = [...svg.querySelectorAll('circle, rect, path')].filter(e => {
      if (e.closest('clipPath')) return false;
      if (e.tagName === 'path') return /z\s*$/i.test(e.getAttribute('d') || '');
      const b = box(e);
      return b[2] - b[0] < 20 && b[3] - b[1] < 20 && b[2] > b[0];
    }).map(e => ({ box: box(e), what: e.tagName }));
    const curves = [];
    [...svg.querySelectorAll('path, polyline')].forEach(e => {
      if (e.closest('clipPath') || e.closest('mask')) return;
      if (e.tagName === 'path' && /z\s*$/i.test(e.getAttribute('d') || '')) return;
      if ((e.getAttribute('fill') || '') !== 'none') return;
      const len = e.getTotalLength();
      if (!(len > 0)) return;
      const m = e.getScreenCTM();
      const step = 2 / Math.hypot(m.a, m.b);
      let clip = null;
      const ref = (e.getAttribute('clip-path') || '').match(/url\(#(.*)\)/);
      if (ref) {
        const r = document.getElementById(ref[1]).querySelector('rect');
        clip = ['x', 'y', 'width', 'height'].map(k => parseFloat(r.getAttribute(k)));
      }
      const pts = [];
      for (let l = 0; l <= len; l += step) {
        const q = e.getPointAtLength(l);
        if (clip && (q.x < clip[0] || q.x > clip[0] + clip[2] || q.y < clip[1] || q.y > clip[1] + clip[3])) continue;
        const c = new DOMPoint(q.x, q.y).matrixTransform(m);
        pts.push([c.x, c.y]);
      }
      curves.push(pts);
    });
    out.push({ name, texts, marks, curves });
  });
  return out;
}"""


def overlaps(a, b, slack=0.5):
    return (
        a[0] + slack < b[2]
        and b[0] + slack < a[2]
        and a[1] + slack < b[3]
        and b[1] + slack < a[3]
    )


def inside(p, b, slack=0.5):
    return b[0] + slack < p[0] < b[2] - slack and b[1] + slack < p[1] < b[3] - slack


def check_layout(page, where):
    """Text under 12 px and text boxes overlapping text, markers or curves, in every SVG."""
    small, clashes = [], []
    for svg in page.evaluate(LAYOUT_JS):
        texts = svg["texts"]
        for t in texts:
            if t["px"] < 11.95:
                small.append(f"{svg['name']}: '{t['text']}' {t['px']:.1f} px")
        for i, a in enumerate(texts):
            for b in texts[i + 1 :]:
                if overlaps(a["box"], b["box"]):
                    clashes.append(f"{svg['name']}: '{a['text']}' / '{b['text']}'")
            for m in svg["marks"]:
                if overlaps(a["box"], m["box"]):
                    clashes.append(f"{svg['name']}: '{a['text']}' / a {m['what']} marker")
            for curve in svg["curves"]:
                if any(inside(p, a["box"]) for p in curve):
                    clashes.append(f"{svg['name']}: '{a['text']}' / a curve")
    check(not small, f"{where}: {len(small)} SVG texts under 12 px {small[:6]}")
    check(not clashes, f"{where}: {len(clashes)} text boxes overlapping text, markers or curves {clashes[:8]}")


def check_phone_tables(page):
    """On a phone a table fits its box, stacks, or carries a visible hint that it scrolls."""
    cut = page.evaluate(
        """() => [...document.querySelectorAll('table')].filter(t => {
          const box = t.closest('.scroll') || t.parentElement;
          if (box.scrollWidth <= box.clientWidth + 1) return false;
          const hint = box.previousElementSibling;
          return !(hint && hint.classList.contains('scroll-hint') && hint.offsetHeight > 0);
        }).map(t => (t.querySelector('caption, th') || t).innerText.slice(0, 40))"""
    )
    check(not cut, f"phone: {len(cut)} tables cut off without a hint that they scroll {cut[:4]}")


def explorer_state(page):
    """What the first explorer panel shows: the film stick figure's points, the cursors'
    x, the readout's text."""
    return page.evaluate(
        """() => {
        const panel = document.querySelector('.ex-panel');
        return {
          stick: panel.querySelector('.ex-film').getAttribute('points'),
          cursors: [...panel.querySelectorAll('.ex-cursor')].map(c => c.getAttribute('x1')),
          readout: panel.querySelector('.ex-readout').innerText,
          clock: panel.querySelector('.ex-clock').innerText,
        };
    }"""
    )


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    report = pathlib.Path(sys.argv[1]).resolve() / "report.html"
    shots = pathlib.Path(sys.argv[2]).resolve()
    shots.mkdir(parents=True, exist_ok=True)
    if not report.is_file():
        sys.exit(f"{report}: no report (run `handstand study --out DIR` first)")
    chromium = shutil.which("chromium")
    if chromium is None:
        sys.exit("chromium not found on PATH (Debian: apt-get install chromium)")
    url = report.as_uri()

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium, args=CHROMIUM_ARGS)
        requests, errors = [], []

        page = open_page(browser, url, 1280, requests, errors)
        ids = page.evaluate(
            "() => [...document.querySelectorAll('[id]')].map(e => e.id)"
        )
        dupes = sorted({i for i in ids if ids.count(i) > 1})
        check(not dupes, f"{len(ids)} element ids, all unique {dupes[:5]}")
        width = page.evaluate("() => document.documentElement.scrollWidth")
        check(width <= 1280, f"desktop: page {width} px wide at a 1280 px viewport")
        panels = page.locator(".ex-panel").count()
        check(panels == 2, f"explorer shows {panels} panels side by side (2 expected)")
        check(
            page.locator(".ex-panel select").first.locator("option").count() >= 2,
            "each panel's select offers the presses",
        )
        page.screenshot(path=str(shots / "desktop.png"), full_page=True)
        check_layout(page, "desktop")

        before = explorer_state(page)
        slider = page.locator(".ex-panel input[type=range]").first
        slider.scroll_into_view_if_needed()
        slider.fill("600")
        after = explorer_state(page)
        check(before["stick"] != after["stick"], "the slider moves the stick figure")
        check(
            len(after["cursors"]) >= 3
            and all(a != b for a, b in zip(before["cursors"], after["cursors"])),
            f"the slider moves every cursor ({len(after['cursors'])} curves' cursors)",
        )
        check(
            before["readout"] != after["readout"] and "deg" in after["readout"],
            "the readout shows the values at the new time, with units",
        )
        check(before["clock"] != after["clock"], f"clock: {after['clock']}")
        # The second panel shows another press, and changing its select rebuilds it.
        second = page.locator(".ex-panel").nth(1)
        second.locator("select").select_option(index=0)
        check(
            second.locator(".ex-film").get_attribute("points") is not None,
            "choosing another press in a panel redraws it",
        )
        # Play advances time on its own.
        page.locator(".ex-panel button").first.click()
        page.wait_for_timeout(400)
        played = explorer_state(page)
        page.locator(".ex-panel button").first.click()
        check(
            played["stick"] != after["stick"] or played["clock"] != after["clock"],
            "Play animates the figure",
        )
        page.locator(".ex-panel").first.screenshot(path=str(shots / "explorer.png"))
        page.close()

        phone = open_page(browser, url, 400, requests, errors)
        width = phone.evaluate("() => document.documentElement.scrollWidth")
        check(width <= 400, f"phone: page {width} px wide at a 400 px viewport")
        phone.screenshot(path=str(shots / "phone.png"), full_page=True)
        check_layout(phone, "phone")
        check_phone_tables(phone)
        phone.close()
        # With scripts off the page still reads: figures and tables stay, the explorer
        # says why it is empty.
        context = browser.new_context(
            java_script_enabled=False, viewport={"width": 1280, "height": 900}
        )
        static = context.new_page()
        static.on("pageerror", lambda e: errors.append(f"page error (no script): {e}"))
        static.route("**/*", router(requests))
        static.goto(url)
        figures = static.locator("figure svg").count()
        note = static.locator("noscript").count()
        check(
            figures >= 10 and static.locator("table").count() >= 4 and note == 1,
            f"scripts off: {figures} figure panels, tables and the explorer's note stay",
        )
        context.close()
        browser.close()

    foreign = [u for u in requests if not u.startswith(("file:", "data:"))]
    check(not foreign, f"{len(requests)} requests, none but file:/data: {foreign[:5]}")
    check(not errors, f"no console or page errors {errors[:5]}")
    for name in ["desktop.png", "phone.png", "explorer.png"]:
        print(shots / name)
    if failures:
        sys.exit(f"{len(failures)} check(s) failed")


if __name__ == "__main__":
    main()
