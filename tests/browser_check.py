"""The built book as a reader sees it: every page loaded in headless Chromium, offline.

Run by `make test` after the book is built (``pytest tests/browser_check.py``). Each page of
``book/_build/html`` is opened from disk at 1280 px (a desktop) and at 390 px (a phone) and
fails on a MathJax error, a JavaScript exception or console error, a request that leaves the
machine, an image that does not load, an element wider than its column (a display equation, a
table, an image, a code block or anything else) without a way to scroll to it, an image
without a description (its alt text, not its file name) or a caption with its download link
below it, and, on the reproduction report, a verdict cell that is not on screen or, on a
phone, not on the line of its item. The landing page's count of each verdict must be the
number of report rows that carry it. A full-page screenshot of every page at each width goes
to ``build/screenshots/`` (``NAME.png`` at 1280 px, ``NAME-390px.png`` at 390 px). Chromium (its
headless shell where installed, :data:`BROWSERS`) is driven over the DevTools protocol on a pipe,
so nothing but the browser itself is needed; without one, the checks are skipped with a message
saying how to get them.
"""

from __future__ import annotations

import base64
import json
import os
import select
import shutil
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
HTML = ROOT / "book" / "_build" / "html"
SHOTS = ROOT / "build" / "screenshots"
WIDTH, HEIGHT = 1280, 900
# A desktop, and a phone (an iPhone 12 to 15's CSS width) with its taller screen.
SCREENS = {1280: 900, 390: 844}
INSTALL_HINT = ("install Chromium (Debian: apt-get install chromium chromium-headless-shell) or set "
                "CHROMIUM=/path/to/chromium")
#: The browsers tried in turn. Debian's headless shell (the old headless mode, split off from
#: Chromium 132 on) is the same Blink and V8 without the browser's user interface: the check
#: of the 23 pages at both widths took 51-59 core-seconds in it against 70 in Chromium, with the
#: same findings.
BROWSERS = ("chromium-headless-shell", "chromium", "chromium-browser", "google-chrome", "chrome")
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--disable-extensions", "--disable-default-apps", "--mute-audio", "--hide-scrollbars",
         f"--window-size={WIDTH},{HEIGHT}", "--remote-debugging-pipe"]
LOCAL_SCHEMES = ("file:", "data:", "blob:", "about:", "chrome-error:")


def find_chromium(names=BROWSERS) -> str | None:
    """The Chromium binary: ``$CHROMIUM``, else the first of ``names`` on PATH."""
    named = os.environ.get("CHROMIUM")
    if named:
        return shutil.which(named) or (named if os.access(named, os.X_OK) else None)
    for name in names:
        if shutil.which(name):
            return shutil.which(name)
    return None


class Browser:
    """Headless Chromium and its DevTools protocol on fds 3 (commands) and 4 (replies)."""

    def __init__(self, binary: str, profile: Path, log: Path):
        cmd_r, self._cmd_w = os.pipe()
        self._out_r, out_w = os.pipe()
        self.pid = os.posix_spawn(
            binary, [binary, *FLAGS, f"--user-data-dir={profile}", "about:blank"], dict(os.environ),
            file_actions=[(os.POSIX_SPAWN_DUP2, cmd_r, 3), (os.POSIX_SPAWN_DUP2, out_w, 4),
                          (os.POSIX_SPAWN_OPEN, 0, os.devnull, os.O_RDONLY, 0),
                          (os.POSIX_SPAWN_OPEN, 1, str(log), os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644),
                          (os.POSIX_SPAWN_DUP2, 1, 2)],
        )
        os.close(cmd_r)
        os.close(out_w)
        self._buf = b""
        self._next = 0
        self.events: list[dict] = []

    def _receive(self, deadline: float) -> dict:
        while b"\0" not in self._buf:
            ready, _, _ = select.select([self._out_r], [], [], max(0.0, deadline - time.monotonic()))
            if not ready:
                raise TimeoutError("Chromium did not answer")
            chunk = os.read(self._out_r, 1 << 20)
            if not chunk:
                raise RuntimeError("Chromium exited")
            self._buf += chunk
        msg, self._buf = self._buf.split(b"\0", 1)
        return json.loads(msg)

    def send(self, method: str, params: dict | None = None, session: str | None = None, timeout: float = 60):
        self._next += 1
        msg = {"id": self._next, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        os.write(self._cmd_w, json.dumps(msg).encode() + b"\0")
        deadline = time.monotonic() + timeout
        while True:
            reply = self._receive(deadline)
            if reply.get("id") == self._next:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error']}")
                return reply.get("result", {})
            self.events.append(reply)

    def wait_for(self, method: str, timeout: float = 60) -> dict:
        deadline = time.monotonic() + timeout
        for k, event in enumerate(self.events):
            if event.get("method") == method:
                return self.events.pop(k)
        while True:
            event = self._receive(deadline)
            if event.get("method") == method:
                return event
            self.events.append(event)

    def close(self):
        try:
            self.send("Browser.close", timeout=5)
        except (RuntimeError, TimeoutError, OSError):
            pass
        for _ in range(50):
            if os.waitpid(self.pid, os.WNOHANG)[0]:
                break
            time.sleep(0.1)
        else:
            os.kill(self.pid, 9)
            os.waitpid(self.pid, 0)
        os.close(self._cmd_w)
        os.close(self._out_r)


# Waits for MathJax and the fonts, then measures what a reader sees.
SETTLE = """(async () => {
  if (window.MathJax && MathJax.startup && MathJax.startup.promise) { await MathJax.startup.promise; }
  await document.fonts.ready;
  await new Promise(r => requestAnimationFrame(() => setTimeout(r, 50)));
  return true;
})()"""

INSPECT = r"""(() => {
  const out = {merror: [], images: [], clipped: [], verdict: null, wide: []};
  document.querySelectorAll('mjx-merror').forEach(e =>
    out.merror.push((e.getAttribute('data-mjx-error') || e.textContent).slice(0, 160)));
  document.querySelectorAll('img').forEach(i => {
    if (!i.complete || i.naturalWidth === 0) out.images.push(i.getAttribute('src'));
  });
  const article = document.querySelector('article.bd-article') || document.querySelector('main') || document.body;
  const col = article.getBoundingClientRect();
  const colRight = Math.min(col.right, window.innerWidth);
  // The nearest ancestor that scrolls (or hides) horizontally.
  function box(el) {
    for (let p = el.parentElement; p && p !== article && p !== document.body; p = p.parentElement) {
      const o = getComputedStyle(p).overflowX;
      if (o === 'auto' || o === 'scroll') return {el: p, scrolls: true};
      if (o === 'hidden' || o === 'clip') return {el: p, scrolls: false};
    }
    return null;
  }
  function describe(el) {
    return (el.getAttribute('data-check-label') || el.textContent || '').replace(/\s+/g, ' ').trim().slice(0, 70);
  }
  function check(el, what) {
    const r = el.getBoundingClientRect();
    if (r.width === 0 || r.height === 0) return;
    const b = box(el);
    let left = col.left, right = colRight, scrolls = false;
    if (b) {
      const br = b.el.getBoundingClientRect();
      // A scroll box must itself fit the column (or the box it scrolls in, which measures it as
      // one of its own elements); inside it, only what lies left of it is unreachable.
      if (!box(b.el) && (br.left < col.left - 1 || br.right > colRight + 1))
        out.clipped.push({what: what + ' (its scroll box)', text: describe(el), left: br.left, right: br.right});
      left = br.left; right = br.right; scrolls = b.scrolls;
    }
    if (r.left < left - 1 || (!scrolls && r.right > right + 1))
      out.clipped.push({what, text: describe(el), left: Math.round(r.left), right: Math.round(r.right),
                        column: [Math.round(left), Math.round(right)]});
    else if (scrolls && r.right > right + 1)
      out.wide.push({what, text: describe(el), width: Math.round(r.width)});
  }
  const reported = [];
  function checkOnce(el, what) {
    if (reported.some(r => r.contains(el))) return;
    const before = out.clipped.length;
    check(el, what);
    if (out.clipped.length > before) reported.push(el);
  }
  document.querySelectorAll('mjx-container[display="true"]').forEach(c => {
    const m = c.querySelector('mjx-math') || c;
    checkOnce(m, 'display equation');
    c.querySelectorAll('mjx-mlabeledtr mjx-mtd:first-child, mjx-labels').forEach(l => checkOnce(l, 'equation number'));
  });
  document.querySelectorAll('article table').forEach(t => checkOnce(t, 'table'));
  document.querySelectorAll('article img').forEach(i => checkOnce(i, 'image'));
  document.querySelectorAll('article pre').forEach(p => {
    if (p.scrollWidth > p.clientWidth + 1) out.wide.push({what: 'code block', text: describe(p), width: p.scrollWidth});
    checkOnce(p, 'code block');
  });
  // Anything else that sticks out of the column (or of the box it scrolls in) on the left, or
  // on the right where nothing scrolls to it. What only assistive technology reads is skipped.
  article.querySelectorAll('*').forEach(el => {
    if (el.closest('mjx-assistive-mml')) return;
    const st = getComputedStyle(el);
    if (st.visibility === 'hidden' || st.position === 'fixed') return;
    checkOnce(el, el.tagName.toLowerCase() + (typeof el.className === 'string' && el.className.trim()
      ? '.' + el.className.trim().split(/\s+/)[0] : ''));
  });
  if (document.documentElement.scrollWidth > window.innerWidth + 1)
    out.clipped.push({what: 'the page (it scrolls sideways)', text: '', left: 0, right: document.documentElement.scrollWidth});
  // Every image says what it shows (not its file name) and has a caption with its download link.
  out.unlabelled = [];
  article.querySelectorAll('img').forEach(i => {
    const src = (i.getAttribute('src') || '');
    if (/(^|\/)_static\//.test(src)) return;  // the theme's own icons (the module index's toggles)
    const file = src.startsWith('data:') ? src.slice(0, 30) : src.split('/').pop();
    const alt = (i.getAttribute('alt') || '').trim();
    const problems = [];
    if (!alt || /\.(png|jpe?g|gif|svg|webp)$/i.test(alt) || alt.includes('/_images/') || alt.includes('build/'))
      problems.push('no alt text');
    const figure = i.closest('figure');
    const caption = figure && figure.querySelector('figcaption');
    if (!caption || !caption.textContent.trim()) problems.push('no caption');
    else if (!caption.querySelector('a[href*="_downloads/"]')) problems.push('no download link in its caption');
    if (problems.length) out.unlabelled.push({image: file, alt: alt.slice(0, 60), problems});
  });
  // The reproduction report: every verdict cell on screen at this width, without scrolling,
  // and on the line of its item (a phone cannot hold the table's columns side by side).
  const verdicts = [];
  const besides = [];
  document.querySelectorAll('article table').forEach(t => {
    const head = [...t.querySelectorAll('thead th')].map(th => th.textContent.trim().toLowerCase());
    const k = head.indexOf('verdict');
    if (k < 0) return;
    verdicts.push(t.querySelector('thead tr').children[k]);
    t.querySelectorAll('tbody tr').forEach(tr => {
      if (!tr.children[k]) return;
      verdicts.push(tr.children[k]);
      besides.push([tr.children[0], tr.children[k]]);
    });
  });
  if (verdicts.length) {
    const hidden = verdicts.filter(v => {
      const r = v.getBoundingClientRect();
      let right = colRight;
      const b = box(v);
      if (b) right = Math.min(right, b.el.getBoundingClientRect().right);
      return r.width === 0 || r.left < col.left - 1 || r.right > right + 1;
    });
    const apart = besides.filter(([item, v]) => {
      const a = item.getBoundingClientRect(), r = v.getBoundingClientRect();
      return !(r.top < a.bottom && r.bottom > a.top);
    });
    out.verdict = {cells: verdicts.length, hidden: hidden.length,
                   first_hidden: hidden.slice(0, 3).map(v => v.textContent.trim().slice(0, 40)),
                   apart: apart.length, first_apart: apart.slice(0, 3).map(([i]) => i.textContent.trim().slice(0, 40))};
  }
  // Counts of verdicts: the badges of the report's rows, the summary's "(N)" after each badge,
  // and a line "N rows: n1 verdict1, n2 verdict2, ...".
  const counts = {badges: {}, summary: {}, line: null};
  // Only the report's own tables (item | paper | companion | verdict): the headline table above
  // them repeats some of their rows.
  document.querySelectorAll('article table').forEach(t => {
    const heads = [...t.querySelectorAll('thead th')].map(th => th.textContent.trim());
    if (!heads.includes('companion')) return;
    t.querySelectorAll('tbody .sd-badge').forEach(b => {
      const v = b.textContent.trim();
      counts.badges[v] = (counts.badges[v] || 0) + 1;
    });
  });
  article.querySelectorAll('li').forEach(li => {
    const b = li.querySelector('.sd-badge');
    if (!b || li.querySelector('table')) return;
    const rest = li.textContent.slice(li.textContent.indexOf(b.textContent) + b.textContent.length);
    const m = rest.match(/^[^(]{0,80}\((\d+)\)/);
    if (m) counts.summary[b.textContent.trim()] = parseInt(m[1]);
  });
  const line = article.textContent.match(/(\d+) rows: ([^\n.]*)/);
  if (line) {
    counts.line = {rows: parseInt(line[1])};
    for (const m of line[2].matchAll(/(\d+) ([a-z][a-z ]*[a-z])/g)) counts.line[m[2]] = parseInt(m[1]);
  }
  out.counts = counts;
  out.height = Math.ceil(document.documentElement.scrollHeight);
  return JSON.stringify(out);
})()"""


def _problems(events: list[dict]) -> dict:
    found = {"js": [], "console": [], "remote": [], "failed": []}
    for e in events:
        method, p = e.get("method"), e.get("params", {})
        if method == "Runtime.exceptionThrown":
            d = p["exceptionDetails"]
            found["js"].append((d.get("exception", {}).get("description") or d.get("text", "")).splitlines()[0])
        elif method == "Runtime.consoleAPICalled" and p["type"] in ("error", "assert", "warning"):
            found["console"].append(f"{p['type']}: " + " ".join(
                str(a.get("value", a.get("description", ""))) for a in p["args"])[:200])
        elif method == "Log.entryAdded" and p["entry"]["level"] in ("error", "warning"):
            found["console"].append(f"{p['entry']['level']}: {p['entry']['text'][:200]}")
        elif method == "Network.requestWillBeSent" and not p["request"]["url"].startswith(LOCAL_SCHEMES):
            found["remote"].append(p["request"]["url"])
        elif method == "Network.loadingFailed" and not p.get("canceled"):
            found["failed"].append(f"{p.get('errorText')} ({p.get('type')})")
    return found


def _shot_name(name: str, width: int) -> str:
    return name.replace("/", "__").removesuffix(".html") + ("" if width == WIDTH else f"-{width}px") + ".png"


def inspect_book(binary: str, pages: list[Path], shots: Path = SHOTS, screens: dict = SCREENS) -> dict:
    """Load each page at each screen width, wait for MathJax, and return what was found on it:
    ``{width: {page: findings}}``."""
    shots.mkdir(parents=True, exist_ok=True)
    results = {}
    with tempfile.TemporaryDirectory(prefix="tricept-chromium-") as profile:
        browser = Browser(binary, Path(profile), shots / f"chromium-{'-'.join(map(str, screens))}.log")
        try:
            target = browser.send("Target.createTarget", {"url": "about:blank"})["targetId"]
            session = browser.send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
            for domain in ("Page", "Runtime", "Log", "Network"):
                browser.send(f"{domain}.enable", session=session)
            for width, height in screens.items():
                # A phone lays the page out for its own width (the theme's viewport meta tag).
                screen = {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": width < 800}
                browser.send("Emulation.setDeviceMetricsOverride", screen, session=session)
                found = results.setdefault(width, {})
                for page in pages:
                    name = str(page.relative_to(HTML))
                    browser.events.clear()
                    browser.send("Page.navigate", {"url": page.as_uri()}, session=session)
                    browser.wait_for("Page.loadEventFired")
                    browser.send("Runtime.evaluate", {"expression": SETTLE, "awaitPromise": True}, session=session)
                    seen = json.loads(browser.send("Runtime.evaluate", {"expression": INSPECT, "returnByValue": True},
                                                   session=session)["result"]["value"])
                    # A viewport as tall as the page: captureBeyondViewport shifts this theme's layout.
                    browser.send("Emulation.setDeviceMetricsOverride",
                                 screen | {"height": min(seen["height"], 16000)}, session=session)
                    shot = browser.send("Page.captureScreenshot", {"format": "png", "optimizeForSpeed": True},
                                        session=session)
                    browser.send("Emulation.setDeviceMetricsOverride", screen, session=session)
                    (shots / _shot_name(name, width)).write_bytes(base64.b64decode(shot["data"]))
                    # Events that arrived after the page settled belong to it too.
                    browser.send("Runtime.evaluate", {"expression": "1"}, session=session)
                    seen.update(_problems(browser.events))
                    found[name] = seen
        finally:
            browser.close()
    return results


BINARY = find_chromium()


def _is_redirect(page: Path) -> bool:
    return 'http-equiv="Refresh"' in page.read_text(encoding="utf-8")[:500]


# index.html only redirects to the intro.
PAGES = sorted(p for p in HTML.rglob("*.html")
               if not {"_static", "_sources", "_selftest", "_downloads", "_images"} & set(p.parts)
               and not _is_redirect(p))


@pytest.fixture(scope="module")
def seen():
    if BINARY is None:
        pytest.skip(f"browser checks skipped: no Chromium found; {INSTALL_HINT}")
    if not PAGES:
        pytest.fail("no book: run `make book` first")
    # One browser per screen width, side by side: they share nothing, and each mostly waits on
    # its own renderer.
    with ThreadPoolExecutor(len(SCREENS)) as pool:
        parts = list(pool.map(lambda item: inspect_book(BINARY, PAGES, screens=dict([item])), SCREENS.items()))
    return {width: found for part in parts for width, found in part.items()}


def _ids(page: Path) -> str:
    return str(page.relative_to(HTML))


ON_SCREENS = [pytest.param(page, width, id=f"{_ids(page)}@{width}px") for width in SCREENS for page in PAGES]
REPORT = "chapters/15_report.html"


@pytest.mark.parametrize(("page", "width"), ON_SCREENS)
def test_every_equation_is_typeset(seen, page, width):
    assert seen[width][_ids(page)]["merror"] == []


@pytest.mark.parametrize(("page", "width"), ON_SCREENS)
def test_no_javascript_errors(seen, page, width):
    found = seen[width][_ids(page)]
    assert found["js"] == [] and found["console"] == [], found["js"] + found["console"]


@pytest.mark.parametrize(("page", "width"), ON_SCREENS)
def test_nothing_leaves_the_machine(seen, page, width):
    found = seen[width][_ids(page)]
    assert found["remote"] == [] and found["failed"] == [], found["remote"] + found["failed"]


@pytest.mark.parametrize(("page", "width"), ON_SCREENS)
def test_every_image_loads(seen, page, width):
    assert seen[width][_ids(page)]["images"] == []


@pytest.mark.parametrize(("page", "width"), ON_SCREENS)
def test_nothing_is_wider_than_its_column(seen, page, width):
    clipped = seen[width][_ids(page)]["clipped"]
    assert clipped == [], clipped


@pytest.mark.parametrize("page", PAGES, ids=_ids)
def test_every_image_has_alt_text_and_a_caption(seen, page):
    unlabelled = seen[WIDTH][_ids(page)]["unlabelled"]
    assert unlabelled == [], unlabelled


@pytest.mark.parametrize("width", SCREENS, ids=lambda w: f"{w}px")
def test_the_verdicts_are_on_screen(seen, width):
    report = seen[width][REPORT]["verdict"]
    assert report is not None and report["cells"] > 50, report
    assert report["hidden"] == 0, report
    assert report["apart"] == 0, report


def test_the_landing_page_counts_what_the_report_shows(seen):
    # What a reader counts on the report (its rows' badges) is what the landing page and the
    # report's own count line say.
    rows = seen[WIDTH][REPORT]["counts"]
    summary = seen[WIDTH]["intro.html"]["counts"]["summary"]
    assert rows["badges"], "the report shows no verdict badges"
    assert summary == rows["badges"], f"landing page {summary}, report rows {rows['badges']}"
    line = rows["line"]
    assert line is not None, "the report has no count line ('N rows: ...')"
    stated = {verdict: n for verdict, n in line.items() if verdict != "rows" and n}
    assert stated == rows["badges"] and line["rows"] == sum(rows["badges"].values()), \
        f"the report's count line {line}, its rows {rows['badges']}"


def test_a_screenshot_of_every_page(seen):
    for width in SCREENS:
        for page in PAGES:
            assert (SHOTS / _shot_name(_ids(page), width)).stat().st_size > 10_000


SELFTEST = r"""<!DOCTYPE html><html><head><meta charset="utf-8">
<script>window.MathJax = {tex: {inlineMath: [["\\(", "\\)"]]}};</script>
<script defer src="../_static/mathjax/tex-chtml.js"></script></head>
<body><article class="bd-article" style="width: 600px; margin-left: 300px">
<div class="math">\[\begin{split}a = b \tag{8}\end{split}\]</div>
<table><tr><td style="white-space: nowrap">%s</td></tr></table>
<img src="missing.png">
<figure><img src="../_images/a.png" alt="../_images/a.png"><figcaption>A caption, no link</figcaption></figure>
<div style="margin-left: -40px">a paragraph pushed off the column</div>
<div style="display: flex; flex-direction: row-reverse; overflow: hidden">\[x = %s \tag{3}\]</div>
<script>fetch("http://example.invalid/x").catch(() => {}); console.error("broken"); undefinedFunction();</script>
</article></body></html>""" % ("wide " * 300, " + ".join("x_{%d}" % k for k in range(80)))


def test_the_check_sees_each_defect(tmp_path):
    # A page with one of every defect: if the check misses one, it would miss it in the book too.
    if BINARY is None:
        pytest.skip(f"browser checks skipped: no Chromium found; {INSTALL_HINT}")
    page = HTML / "_selftest" / "defects.html"
    page.parent.mkdir(exist_ok=True)
    try:
        page.write_text(SELFTEST, encoding="utf-8")
        found = inspect_book(BINARY, [page], shots=tmp_path, screens={WIDTH: HEIGHT})[WIDTH]["_selftest/defects.html"]
    finally:
        page.unlink(missing_ok=True)
        page.parent.rmdir()
    assert found["merror"] and "split" in found["merror"][0]
    assert any("undefinedFunction" in e for e in found["js"]) and any("broken" in e for e in found["console"])
    assert found["remote"] == ["http://example.invalid/x"]
    assert found["images"] == ["missing.png", "../_images/a.png"]
    assert any(c["what"] == "table" for c in found["clipped"])
    assert any(c["what"] == "div" and "pushed off" in c["text"] for c in found["clipped"])
    # A numbered equation wider than the column, in a reversed flex row as the theme's div.math:
    # MathJax's min-width pushes it out on the left.
    assert any(c["what"] == "display equation" for c in found["clipped"])
    assert found["unlabelled"] == [{"image": "missing.png", "alt": "", "problems": ["no alt text", "no caption"]},
                                   {"image": "a.png", "alt": "../_images/a.png",
                                    "problems": ["no alt text", "no download link in its caption"]}]


if __name__ == "__main__":
    # `python tests/browser_check.py [page.html ...]`: the findings, by page, as JSON.
    import sys

    if BINARY is None:
        raise SystemExit(f"no Chromium found; {INSTALL_HINT}")
    chosen = [HTML / name for name in sys.argv[1:]] or PAGES
    print(json.dumps(inspect_book(BINARY, chosen), indent=1, ensure_ascii=False))
