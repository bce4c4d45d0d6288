"""Chapter 1 live: `make lab` started on a free local port with a token, the chapter opened in
headless Chromium with ``interactive = True``, the θ slider dragged with the mouse.

Run by `make test` (``pytest tests/lab_check.py``). Passes when the figure below the sliders is
redrawn and the printed leg lengths become those :func:`tricept_nb.inverse_kinematics` gives for
the pose the sliders now show, with no request leaving the machine and no JavaScript exception;
then the server is shut down and no process it started may remain. The chapter runs from a copy
(papermill injects the parameter) in a temporary folder, with ``TRICEPT_BUILD`` there too, so
neither ``notebooks/`` nor ``build/`` is touched. Skipped, saying how to get it, without Chromium
(failed instead where ``CI`` is set: .ci/run installs it).
"""

from __future__ import annotations

import base64
import json
import os
import re
import secrets
import signal
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import numpy as np
import pytest
from browser_check import BROWSERS, INSTALL_HINT, Browser, find_chromium

import tricept_nb as tn

ROOT = Path(__file__).resolve().parents[1]
CHAPTER = "notebooks/01_kinematics.ipynb"
SHOT = ROOT / "build" / "screenshots" / "lab_01_kinematics.png"
LOCAL = ("data:", "blob:", "about:")
LEGS = re.compile(r"q1 = ([\d.]+) mm, q2 = ([\d.]+) mm, q3 = ([\d.]+) mm")

# The interact widget of the last cell: its sliders' labels and readouts, the printed leg
# lengths and the figure (the PNG's data URL) of its output.
STATE = """(() => {
  const box = document.querySelector('.widget-interact');
  if (!box) return null;
  const sliders = {};
  box.querySelectorAll('.widget-slider').forEach(s => {
    // d3-format writes a minus sign (U+2212), not a hyphen.
    sliders[s.querySelector('.widget-label').textContent] =
      parseFloat(s.querySelector('.widget-readout').textContent.replace('\u2212', '-'));
  });
  const out = box.querySelector('.widget-output');
  const img = out && out.querySelector('img');
  return {sliders, text: out ? out.innerText : '', png: img ? img.src : null};
})()"""

HANDLE = """(() => {
  const s = [...document.querySelectorAll('.widget-interact .widget-slider')]
    .find(e => e.querySelector('.widget-label').textContent === %s);
  const h = s.querySelector('.noUi-handle');
  h.scrollIntoView({block: 'center'});
  const r = h.getBoundingClientRect();
  return [r.left + r.width / 2, r.top + r.height / 2];
})()"""


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _api(port: int, token: str, path: str, method: str = "GET") -> dict:
    request = urllib.request.Request(f"http://127.0.0.1:{port}{path}", method=method,
                                     headers={"Authorization": f"token {token}"})
    with urllib.request.urlopen(request, timeout=10) as reply:
        body = reply.read()
    return json.loads(body) if body else {}


def _processes_with(marker: bytes) -> list[int]:
    """Processes whose environment holds ``marker``: the server and everything it started."""
    found = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit() and int(entry.name) != os.getpid():
            try:
                if marker in (entry / "environ").read_bytes():
                    found.append(int(entry.name))
            except OSError:  # gone meanwhile, or not ours to read
                pass
    return found


@pytest.fixture
def chromium() -> str:
    # JupyterLab in the browser itself (its headless shell as a last resort): a reader's.
    binary = find_chromium((*BROWSERS[1:], BROWSERS[0]))
    if binary is None:
        if os.environ.get("CI"):  # .ci/run installs it: a skip there would hide the test
            pytest.fail(f"no Chromium in CI: {INSTALL_HINT}")
        pytest.skip(f"no Chromium: {INSTALL_HINT}")
    return binary


@pytest.fixture
def lab(tmp_path):
    """`make lab` on a copy of chapter 1 with ``interactive = True``: yields (port, token)."""
    import papermill as pm

    root = tmp_path / "root"
    (root / "notebooks").mkdir(parents=True)
    pm.execute_notebook(ROOT / CHAPTER, root / CHAPTER, parameters={"interactive": True},
                        prepare_only=True, kernel_name="python3", progress_bar=False)
    port, token = _free_port(), secrets.token_hex(16)
    marker = f"TRICEPT_LAB_CHECK={token}"
    env = dict(os.environ, TRICEPT_LAB_CHECK=token, TRICEPT_BUILD=str(tmp_path / "build"),
               JUPYTER_RUNTIME_DIR=str(tmp_path / "runtime"), JUPYTERLAB_WORKSPACES_DIR=str(tmp_path / "ws"),
               JUPYTERLAB_SETTINGS_DIR=str(tmp_path / "user-settings"), IPYTHONDIR=str(tmp_path / "ipython"))
    args = (f"--no-browser --port={port} --ServerApp.port_retries=0 --IdentityProvider.token={token} "
            "--LabApp.expose_app_in_browser=True")
    log = tmp_path / "server.log"
    with log.open("w") as fh:
        server = subprocess.Popen(["make", "--no-print-directory", "-s", "lab", f"VENV={sys.prefix}", f"LAB_DIR={root}",
                                   f"LAB_ARGS={args}"],
                                  cwd=ROOT, env=env, stdout=fh, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                  start_new_session=True)
    try:
        deadline = time.monotonic() + 90
        while True:
            assert server.poll() is None, f"make lab exited:\n{log.read_text()}"
            try:
                _api(port, token, "/api/status")
                break
            except OSError:
                assert time.monotonic() < deadline, f"JupyterLab did not start:\n{log.read_text()}"
                time.sleep(0.3)
        yield port, token
    finally:
        try:
            _api(port, token, "/api/shutdown", method="POST")  # shuts the kernels down too
        except OSError:
            pass
        try:
            server.wait(timeout=30)
        except subprocess.TimeoutExpired:
            os.killpg(server.pid, signal.SIGKILL)
            server.wait()
        for _ in range(50):  # a kernel may still be on its way out
            survivors = _processes_with(marker.encode())
            if not survivors:
                break
            time.sleep(0.1)
        for pid in survivors:
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        assert not survivors, f"processes left behind: {survivors}"
        assert "Traceback" not in log.read_text(), log.read_text()


class Page:
    """One tab of Chromium, attached over the DevTools protocol."""

    def __init__(self, browser: Browser):
        self.browser = browser
        target = browser.send("Target.createTarget", {"url": "about:blank"})["targetId"]
        self.session = browser.send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        for domain in ("Page", "Runtime", "Network"):
            self.send(f"{domain}.enable")
        self.send("Emulation.setDeviceMetricsOverride", {"width": 1280, "height": 900, "deviceScaleFactor": 1,
                                                         "mobile": False})

    def send(self, method: str, params: dict | None = None, timeout: float = 60) -> dict:
        return self.browser.send(method, params, session=self.session, timeout=timeout)

    def eval(self, expression: str, await_promise: bool = False):
        reply = self.send("Runtime.evaluate", {"expression": expression, "returnByValue": True,
                                               "awaitPromise": await_promise})
        assert "exceptionDetails" not in reply, reply["exceptionDetails"]
        return reply["result"].get("value")

    def wait(self, expression: str, what: str, timeout: float = 60):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            value = self.eval(expression)
            if value:
                return value
            time.sleep(0.2)
        self.screenshot()
        raise AssertionError(f"timed out after {timeout} s waiting for {what} (screenshot: {SHOT})")

    def drag(self, x: float, y: float, dx: float, steps: int = 10) -> None:
        mouse = {"button": "left", "buttons": 1, "clickCount": 1}
        self.send("Input.dispatchMouseEvent", {"type": "mouseMoved", "x": x, "y": y})
        self.send("Input.dispatchMouseEvent", {"type": "mousePressed", "x": x, "y": y, **mouse})
        for k in range(1, steps + 1):
            self.send("Input.dispatchMouseEvent", {"type": "mouseMoved", "x": x + dx * k / steps, "y": y,
                                                   "button": "left", "buttons": 1})
        self.send("Input.dispatchMouseEvent", {"type": "mouseReleased", "x": x + dx, "y": y, **mouse})

    def screenshot(self) -> None:
        SHOT.parent.mkdir(parents=True, exist_ok=True)
        SHOT.write_bytes(base64.b64decode(self.send("Page.captureScreenshot", {"format": "png"})["data"]))


def _leg_lengths(text: str) -> np.ndarray | None:
    found = LEGS.findall(text)
    return np.array(found[-1], dtype=float) if found else None


def test_theta_slider_redraws_and_updates_the_leg_lengths(chromium, lab, tmp_path):
    port, token = lab
    geometry = tn.TriceptGeometry.preset("paper_fit")  # the chapter's default geometry_preset
    browser = Browser(chromium, tmp_path / "profile", tmp_path / "chromium.log")
    try:
        page = Page(browser)
        page.send("Page.navigate", {"url": f"http://127.0.0.1:{port}/lab/tree/{CHAPTER}?token={token}"})
        page.wait("!!(window.jupyterapp && document.querySelector('.jp-Notebook'))", "the notebook")
        page.wait("(() => { const k = jupyterapp.shell.currentWidget?.sessionContext?.session?.kernel;"
                  " return k && k.status === 'idle'; })()", "the kernel")
        page.eval("jupyterapp.commands.execute('notebook:run-all-cells')", await_promise=True)
        before = page.wait(f"(() => {{ const s = {STATE}; return s && s.png && /q1 = /.test(s.text) && s; }})()",
                           "the sliders and their first figure", timeout=180)
        assert set(before["sliders"]) == {"θ [rad]", "ψ [rad]", "c [mm]"}
        assert before["sliders"]["θ [rad]"] == 0.0, before

        x, y = page.eval(HANDLE % json.dumps("θ [rad]"))
        page.drag(x, y, dx=40)
        pose = None

        def settled():
            nonlocal pose
            state = page.eval(STATE)
            pose = [state["sliders"][k] for k in ("θ [rad]", "ψ [rad]", "c [mm]")]
            shown = _leg_lengths(state["text"])
            expected = tn.inverse_kinematics([pose], geometry)[0]
            done = (pose[0] > 0 and state["png"] not in (None, before["png"]) and shown is not None
                    and np.abs(shown - expected).max() <= 0.0005 + 1e-9)
            return state if done else None

        deadline = time.monotonic() + 60
        while (after := settled()) is None:
            if time.monotonic() > deadline:
                page.screenshot()
                raise AssertionError(f"after the drag the output did not match the pose {pose}: {page.eval(STATE)}")
            time.sleep(0.2)
        page.screenshot()
        assert pose[1:] == [before["sliders"]["ψ [rad]"], before["sliders"]["c [mm]"]]
        assert not np.allclose(_leg_lengths(after["text"]), _leg_lengths(before["text"]))

        events = browser.events
        outside = sorted({e["params"]["request"]["url"][:100] for e in events
                          if e.get("method") == "Network.requestWillBeSent"
                          and not e["params"]["request"]["url"].startswith((f"http://127.0.0.1:{port}/",
                                                                            f"ws://127.0.0.1:{port}/", *LOCAL))})
        assert not outside, f"requests leaving the machine: {outside}"
        thrown = [e["params"]["exceptionDetails"].get("text") for e in events if e.get("method") == "Runtime.exceptionThrown"]
        assert not thrown, f"JavaScript exceptions: {thrown}"
    finally:
        browser.close()
