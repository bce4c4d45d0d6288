"""The project's kernel: ipykernel's, whose control thread ends before the exit handlers run."""

from __future__ import annotations

import json
import sys

from ipykernel.kernelapp import IPKernelApp

from tricept_nb.pipeline import kernel


class _Thread:
    def __init__(self, log, name):
        self.log, self.name, self.alive = log, name, True

    def is_alive(self):
        return self.alive

    def stop(self):
        self.log.append(f"{self.name}.stop")

    def join(self, timeout=None):
        self.log.append(f"{self.name}.join")
        self.alive = False


def test_the_control_and_shell_channel_threads_end_when_the_loop_ends(monkeypatch):
    log = []
    monkeypatch.setattr(IPKernelApp, "start", lambda self: log.append("loop ended"))
    app = kernel.KernelApp.__new__(kernel.KernelApp)  # no sockets: only start() is run
    threads = {"control_thread": _Thread(log, "control"), "shell_channel_thread": _Thread(log, "shell")}
    monkeypatch.setattr(kernel.KernelApp, "control_thread", threads["control_thread"], raising=False)
    monkeypatch.setattr(kernel.KernelApp, "shell_channel_thread", threads["shell_channel_thread"], raising=False)
    app.start()
    # Stopped and joined in the main thread, after its loop and before the interpreter's exit
    # handlers (which stop the IOPub thread the control thread's last flushes go through).
    assert log == ["loop ended", "control.stop", "control.join", "shell.stop", "shell.join"]


def test_a_thread_already_ended_is_left_alone(monkeypatch):
    log = []
    monkeypatch.setattr(IPKernelApp, "start", lambda self: None)
    app = kernel.KernelApp.__new__(kernel.KernelApp)
    done = _Thread(log, "control")
    done.alive = False
    monkeypatch.setattr(kernel.KernelApp, "control_thread", done, raising=False)
    monkeypatch.setattr(kernel.KernelApp, "shell_channel_thread", None, raising=False)
    app.start()
    assert log == []


def test_install_writes_ipykernels_spec_with_this_module(tmp_path):
    folder = kernel.install(prefix=str(tmp_path), name="python3", display_name="Python 3 (test)")
    spec = json.loads((folder / "kernel.json").read_text())
    assert spec["argv"] == [sys.executable, "-Xfrozen_modules=off", "-m", "tricept_nb.pipeline.kernel",
                            "-f", "{connection_file}"]
    assert spec["display_name"] == "Python 3 (test)" and spec["language"] == "python"
    assert (folder / "logo-64x64.png").exists()


def test_the_installed_kernel_is_this_one():
    # make install writes it: every notebook run, nbval and JupyterLab start this module.
    from jupyter_client.kernelspec import KernelSpecManager

    argv = KernelSpecManager().get_kernel_spec("python3").argv
    assert argv[argv.index("-m") + 1] == "tricept_nb.pipeline.kernel"
