"""The project's kernel: ipykernel's, whose control thread ends before the exit handlers run; and
the kernel server, whose forked kernels behave as kernels started alone."""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
import textwrap

import pytest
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


def _app(monkeypatch, log, control, shell):
    monkeypatch.setattr(IPKernelApp, "start", lambda self: log.append("loop ended"))
    app_class = kernel.kernel_app()
    monkeypatch.setattr(app_class, "control_thread", control, raising=False)
    monkeypatch.setattr(app_class, "shell_channel_thread", shell, raising=False)
    return app_class.__new__(app_class)  # no sockets: only start() is run


def test_the_control_and_shell_channel_threads_end_when_the_loop_ends(monkeypatch):
    log = []
    _app(monkeypatch, log, _Thread(log, "control"), _Thread(log, "shell")).start()
    # Stopped and joined in the main thread, after its loop and before the interpreter's exit
    # handlers (which stop the IOPub thread the control thread's last flushes go through).
    assert log == ["loop ended", "control.stop", "control.join", "shell.stop", "shell.join"]


def test_a_thread_already_ended_is_left_alone(monkeypatch):
    log = []
    done = _Thread(log, "control")
    done.alive = False
    _app(monkeypatch, log, done, None).start()
    assert log == ["loop ended"]


def test_install_writes_ipykernels_spec_with_this_module(tmp_path, monkeypatch):
    scratch = tmp_path / "tmp"
    scratch.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(scratch))
    folder = kernel.install(prefix=str(tmp_path / "prefix"), name="python3", display_name="Python 3 (test)")
    assert not any(scratch.iterdir()), "the staged kernelspec is left in the temporary folder"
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


# What the served command does, in one server's lifetime: each entry of the JSON it prints is
# checked by a test below.
SERVED = textwrap.dedent(r'''
    import asyncio, json, os, signal, sys, time
    from pathlib import Path
    import nbformat
    from tricept_nb.pipeline.notebook import run_notebook, _patient_kernel_manager

    folder = Path(sys.argv[1])
    server = os.getppid()

    def notebook(name, *sources):
        nb = nbformat.v4.new_notebook()
        nb.cells = [nbformat.v4.new_code_cell(s) for s in sources]
        nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
        (folder / name).parent.mkdir(parents=True, exist_ok=True)
        nbformat.write(nb, folder / name)
        return folder / name

    probe = ("import os, sys, json\n"
             "print(json.dumps({'parent': os.getppid(), 'cwd': os.getcwd(), 'probe': os.environ.get('PROBE'),"
             " 'sid': os.getsid(0) == os.getpid(), 'sum': sum(i * i for i in range(1000)),"
             " 'numpy': float(__import__('numpy').linalg.norm([3.0, 4.0])),"
             " 'frozen': __import__('gc').get_freeze_count()}))")

    def probed(name, env=None):
        path = notebook(name, probe)
        saved = dict(os.environ)
        os.environ.update(env or {})
        try:
            out = run_notebook(path, folder / ("out-" + path.name), kernel_name="python3")
        finally:
            os.environ.clear(); os.environ.update(saved)
        return json.loads(out.cells[-1].outputs[0]["text"])

    result = {"server": server}
    result["served"] = probed("sub/served.ipynb", {"PROBE": "from the requester"})
    result["other_env"] = probed("other.ipynb", {"OPENBLAS_CORETYPE": "Prescott"})

    marker = folder / "exited"
    path = notebook("atexit.ipynb", "import atexit\n"
                    f"atexit.register(lambda: open({str(marker)!r}, 'w').write('ok'))")
    run_notebook(path, folder / "out-atexit.ipynb", kernel_name="python3")
    result["exit_handler_ran"] = marker.exists()

    # A child that ignores SIGTERM, as the resource trackers of multiprocessing and joblib do.
    path = notebook("stubborn.ipynb", "import subprocess, sys\n"
                    "child = subprocess.Popen([sys.executable, '-c', 'import signal, time; "
                    "signal.signal(signal.SIGTERM, signal.SIG_IGN); time.sleep(120)'])")
    start = time.monotonic()
    run_notebook(path, folder / "out-stubborn.ipynb", kernel_name="python3")
    result["stubborn_child_s"] = time.monotonic() - start

    path = notebook("slow.ipynb", "import time\ntime.sleep(60)")
    start = time.monotonic()
    try:
        run_notebook(path, folder / "out-slow.ipynb", kernel_name="python3", timeout=2)
        result["timeout"] = "not raised"
    except Exception as exc:
        result["timeout"] = type(exc).__name__
    result["timeout_s"] = time.monotonic() - start

    async def orphan():
        km = _patient_kernel_manager()(kernel_name="python3")
        await km.start_kernel()
        kc = km.client()
        kc.start_channels()
        await kc.wait_for_ready(timeout=60)
        reply = await kc.execute_interactive("import os; print(os.getpid())", timeout=30,
                                             output_hook=lambda m: pids.append(m["content"].get("text")))
        kernel_pid = int([p for p in pids if p][0])
        os.kill(km.provisioner.pid, signal.SIGKILL)  # the requester, as Jupyter kills a kernel
        for _ in range(200):
            try:
                os.kill(kernel_pid, 0)
                # A dead kernel the server has not reaped yet (a zombie, on a busy machine) is gone.
                if Path(f"/proc/{kernel_pid}/stat").read_text().rpartition(")")[2].split()[0] == "Z":
                    return kernel_pid, True
            except (ProcessLookupError, FileNotFoundError):
                return kernel_pid, True
            time.sleep(0.05)
        return kernel_pid, False
    pids = []
    result["orphan_pid"], result["orphan_gone"] = asyncio.run(orphan())

    # The chapters' runner, as make starts it: forked by the server, so the process that runs
    # the notebook (the kernel's manager, JPY_PARENT_PID) is not the one started here.
    import subprocess
    path = notebook("runner.ipynb", "import os, json\nprint(json.dumps({'manager': int(os.environ['JPY_PARENT_PID'])}))")
    runner = [sys.executable, "-Xfrozen_modules=off", "-m", "tricept_nb.pipeline.run", str(path)]
    started = subprocess.Popen([*runner, str(folder / "out-runner.ipynb"), "-k", "python3"])
    status = started.wait()
    out = nbformat.read(folder / "out-runner.ipynb", as_version=4)
    result["runner"] = {"status": status, "requester": started.pid,
                        "manager": json.loads(out.cells[-1].outputs[0]["text"])["manager"]}
    refused = subprocess.run([*runner, str(folder / "out-refused.ipynb"), "-p", "nope", "1"], capture_output=True,
                             text=True)
    result["runner_refused"] = {"status": refused.returncode, "stderr": refused.stderr}

    # A check forked by the server (--fork, as make test runs its README check): pytest, with its
    # exit status reaching the caller.
    probe_test = folder / "test_probe.py"
    probe_test.write_text("import os, pathlib\n\ndef test_parent():\n"
                          f"    pathlib.Path({str(folder / 'check-parent')!r}).write_text(str(os.getppid()))\n"
                          "    assert os.environ.get('FAIL') != '1'\n")
    check = [sys.executable, "-Xfrozen_modules=off", "-m", "tricept_nb.pipeline.kernel", "--fork", "pytest", "--",
             "-q", "-p", "no:cacheprovider", str(probe_test)]
    passed = subprocess.run(check, capture_output=True, text=True, cwd=folder)
    parent = int((folder / "check-parent").read_text())
    failed = subprocess.run(check, capture_output=True, text=True, cwd=folder, env={**os.environ, "FAIL": "1"})
    result["check"] = {"passed": passed.returncode, "failed": failed.returncode, "parent": parent,
                       "output": passed.stdout}
    print("RESULT " + json.dumps(result))
''')


@pytest.fixture(scope="module")
def served(tmp_path_factory):
    folder = tmp_path_factory.mktemp("served")
    done = subprocess.run([sys.executable, "-Xfrozen_modules=off", "-m", "tricept_nb.pipeline.kernel", "--serve",
                           "--", sys.executable, "-c", SERVED, str(folder)],
                          capture_output=True, text=True, timeout=300,
                          env={**__import__("os").environ, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"})
    assert done.returncode == 0, done.stderr[-3000:]
    line = [x for x in done.stdout.splitlines() if x.startswith("RESULT ")][-1]
    return {**json.loads(line[len("RESULT "):]), "folder": folder}


def test_a_served_kernel_is_forked_by_the_server_with_the_requesters_folder_and_environment(served):
    run = served["served"]
    assert run["parent"] == served["server"]
    assert run["cwd"] == str(served["folder"] / "sub")
    assert run["probe"] == "from the requester"
    assert run["sid"]  # a session of its own, as Jupyter starts a kernel
    assert run["sum"] == sum(i * i for i in range(1000)) and run["numpy"] == 5.0
    # What the server imported is kept out of the kernel's garbage collections.
    assert run["frozen"] > 100_000


def test_a_request_from_another_numeric_environment_starts_its_own_kernel(served):
    # OPENBLAS_CORETYPE acts when numpy is imported: the server's numpy was imported without it.
    run = served["other_env"]
    assert run["parent"] != served["server"]
    assert run["numpy"] == 5.0 and run["frozen"] == 0


def test_a_served_kernel_runs_its_exit_handlers(served):
    assert served["exit_handler_ran"]


def test_a_served_kernel_is_interrupted_at_the_timeout(served):
    assert served["timeout"] in ("CellTimeoutError", "TimeoutError")
    assert served["timeout_s"] < 30  # the interrupt reached it: no 60 s sleep, no wait for a kill


def test_a_served_kernel_dies_with_its_requester(served):
    assert served["orphan_gone"], f"kernel {served['orphan_pid']} outlived its requester"


def test_a_chapters_runner_is_forked_by_the_server(served):
    run = served["runner"]
    assert run["status"] == 0
    assert run["manager"] != run["requester"]  # the notebook ran in the fork, not in the process make started


def test_a_forked_runner_reports_as_the_runner_does(served):
    # Its exit status and its one-line error reach the requester's caller.
    run = served["runner_refused"]
    assert run["status"] == 2
    assert "unknown parameter(s) ['nope']" in run["stderr"] and "Traceback" not in run["stderr"]


def test_a_check_is_forked_by_the_server_and_reports_its_status(served):
    check = served["check"]
    assert check["parent"] == served["server"], check
    assert check["passed"] == 0 and "1 passed" in check["output"]
    assert check["failed"] == 1


def test_fork_names_its_roles(capsys, monkeypatch):
    monkeypatch.delenv("TRICEPT_KERNEL_SERVER", raising=False)
    monkeypatch.setattr(sys, "argv", list(sys.argv))  # the role's command line, as python -m sets it
    monkeypatch.setattr(sys, "path", list(sys.path))
    assert kernel.main(["--fork", "shell"]) == 2
    assert "ROLE must be one of ['book', 'pytest', 'readme', 'run'], not 'shell'" in capsys.readouterr().err
    # Without a server the role runs in this process, with its own exit status.
    assert kernel.main(["--fork", "readme", "--", "--nope"]) == 2
    capsys.readouterr()
    assert kernel.main(["--fork", "book", "--", "--version"]) == 0  # jupyter-book's click command line
    assert "Jupyter Book" in capsys.readouterr().out


def test_forked_refuses_bad_input_and_needs_a_server(monkeypatch):
    monkeypatch.delenv("TRICEPT_KERNEL_SERVER", raising=False)
    assert kernel.forked("run", ["a.ipynb", "b.ipynb"]) is None
    with pytest.raises(ValueError, match="role='shell' must be one of"):
        kernel.forked("shell", [])
    with pytest.raises(TypeError, match="argv"):
        kernel.forked("run", "a.ipynb")


def test_a_kernel_with_a_child_that_ignores_sigterm_exits_at_once(served):
    # ipykernel alone waits 29 s for such a child before it exits.
    assert served["stubborn_child_s"] < 10


END_CHILDREN = textwrap.dedent(r'''
    import os, subprocess, sys, time
    from tricept_nb.pipeline.kernel import end_children
    stubborn = subprocess.Popen([sys.executable, "-c", "import signal, time; "
                                 "signal.signal(signal.SIGTERM, signal.SIG_IGN); print(flush=True); time.sleep(120)"],
                                stdout=subprocess.PIPE)
    polite = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(120)"])
    other_group = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(3)"], start_new_session=True)
    stubborn.stdout.readline()  # its handler is in place
    start = time.monotonic()
    left = end_children(grace=0.2)
    took = time.monotonic() - start
    def reaped(p):  # neither running nor a zombie left to reap
        try:
            os.waitpid(p.pid, os.WNOHANG)
        except ChildProcessError:
            return True
        return False
    print(left, round(took, 2), [reaped(stubborn), reaped(polite)], other_group.poll() is None)
    other_group.kill()
''')


def test_end_children_ends_and_reaps_the_group_and_leaves_other_groups():
    done = subprocess.run([sys.executable, "-c", END_CHILDREN], capture_output=True, text=True, timeout=60,
                          start_new_session=True)  # a group of its own: nothing of the test run's
    assert done.returncode == 0, done.stderr
    left, took, rest = done.stdout.strip().split(" ", 2)
    assert left == "0"
    assert float(took) < 2
    assert rest == "[True, True] True"


def test_serve_returns_the_commands_status_and_needs_a_command():
    done = subprocess.run([sys.executable, "-m", "tricept_nb.pipeline.kernel", "--serve", "--", "sh", "-c", "exit 3"],
                          capture_output=True, timeout=60)
    assert done.returncode == 3
    with pytest.raises(ValueError, match="no command"):
        kernel.serve([])


def test_the_kernels_launcher_imports_no_numpy():
    # The kernelspec's command (python -m tricept_nb.pipeline.kernel) starts for every kernel and
    # every chapter's run, to hand the request to the server: the package's front door is lazy.
    code = ("import sys, tricept_nb.pipeline.kernel, tricept_nb.pipeline.run\n"
            "print(sorted(m for m in ('numpy', 'pandas', 'tricept_nb.robot') if m in sys.modules))\n"
            "import tricept_nb as tn\n"
            "print(tn.TriceptGeometry.__module__, tn.inverse_kinematics.__module__, 'PRESETS' in dir(tn))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split("\n")
    assert out[0] == "[]"
    assert out[1] == "tricept_nb.robot.geometry tricept_nb.robot.kinematics True"
