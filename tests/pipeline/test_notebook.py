import json

import nbformat
import pytest

from tricept_nb.pipeline.notebook import declared_parameters, run_notebook
from tricept_nb.pipeline.run import main


@pytest.fixture
def tiny_notebook(tmp_path):
    nb = nbformat.v4.new_notebook()
    cell = nbformat.v4.new_code_cell("seed = 0\npreset = 'paper_fit'")
    cell.metadata["tags"] = ["parameters"]
    nb.cells = [cell, nbformat.v4.new_code_cell("print(seed)")]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    path = tmp_path / "tiny.ipynb"
    nbformat.write(nb, path)
    return path


def test_declared_parameters(tiny_notebook):
    assert declared_parameters(tiny_notebook) == {"seed": "0", "preset": "'paper_fit'"}


def test_unknown_parameter_is_refused(tiny_notebook, tmp_path):
    with pytest.raises(ValueError, match=r"unknown parameter\(s\) \['sead'\].*declares \['preset', 'seed'\]"):
        run_notebook(tiny_notebook, tmp_path / "out.ipynb", {"sead": 1})
    assert not (tmp_path / "out.ipynb").exists()


def test_the_output_is_written_once_when_the_run_ends(tmp_path):
    import os

    nb = nbformat.v4.new_notebook()
    out = tmp_path / "out.ipynb"
    nb.cells = [nbformat.v4.new_code_cell(f"import os\nprint(os.path.exists({str(out)!r}))"),
                nbformat.v4.new_code_cell("raise RuntimeError('stop')")]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nbformat.write(nb, tmp_path / "in.ipynb")
    import papermill as pm

    with pytest.raises(pm.PapermillExecutionError, match="stop"):
        run_notebook(tmp_path / "in.ipynb", out, kernel_name="python3")
    # Not written while the first cell ran; written with the failing cell's error at the end.
    code = [c for c in nbformat.read(out, 4).cells if c.cell_type == "code"]
    assert code[0].outputs[0]["text"] == "False\n"
    assert code[1].outputs[0]["ename"] == "RuntimeError"
    assert os.path.getsize(out) > 0


def test_cli_reports_unknown_parameter(tiny_notebook, tmp_path, capsys):
    assert main([str(tiny_notebook), str(tmp_path / "o.ipynb"), "-p", "sead", "1"]) == 2
    assert "unknown parameter(s) ['sead']" in capsys.readouterr().err


def test_chapter_notebook_stops_on_a_bad_value(tmp_path):
    from pathlib import Path

    from tricept_nb.pipeline.notebook import ParameterError

    nb = Path(__file__).resolve().parents[2] / "notebooks" / "01_kinematics.ipynb"
    with pytest.raises(ParameterError, match="geometry_preset='nope' is not allowed") as info:
        run_notebook(nb, tmp_path / "out.ipynb", {"geometry_preset": "nope"}, kernel_name="python3")
    assert "\n" not in str(info.value)  # one line, not papermill's traceback


def test_chapters_check_parameters_with_the_package_checks():
    import numpy as np

    from tricept_nb.validation import check_bool, check_choice, check_choice_sequence, check_int, check_int_sequence

    # One set of checks, value first: what the chapters call in the cell after their parameters.
    assert check_int_sequence((0, 2), "seeds", minimum=0) == (0, 2)
    with pytest.raises(ValueError, match=r"seeds\[1\]=-1 is outside the allowed range \[0, inf\)"):
        check_int_sequence([1, -1], "seeds", minimum=0)
    with pytest.raises(TypeError, match=r"seeds\[1\]=2.0 must be an integer, not float"):
        check_int_sequence([0, 2.0], "seeds", minimum=0)
    assert check_choice_sequence(["a"], "g", ("a", "b")) == ("a",)
    with pytest.raises(ValueError, match=r"g\[1\]='c' is not allowed"):
        check_choice_sequence(["a", "c"], "g", ("a", "b"))
    with pytest.raises(ValueError, match="must be a non-empty list drawn from"):
        check_choice_sequence("a", "g", ("a", "b"))
    with pytest.raises(ValueError, match="must be a non-empty list drawn from"):
        check_choice_sequence([], "g", ("a", "b"))
    assert type(check_int(np.int64(3), "seed", minimum=0)) is int
    assert check_bool(np.bool_(True), "interactive") is True
    for bad in (1, 0, "yes", None):
        with pytest.raises(TypeError, match="interactive=.* must be True or False"):
            check_bool(bad, "interactive")
    with pytest.raises(ValueError, match="not allowed"):
        check_choice(1, "interactive", (True, False))  # 1 == True, but is no bool
    for bad in (float("nan"), float("inf"), "3", 1e300, 3.0):
        with pytest.raises(TypeError, match="seed="):
            check_int(bad, "seed", minimum=0, maximum=10)


@pytest.fixture
def checking_notebook(tmp_path):
    nb = nbformat.v4.new_notebook()
    cell = nbformat.v4.new_code_cell("seed = 0\nnap = 0")
    cell.metadata["tags"] = ["parameters"]
    nb.cells = [cell,
                nbformat.v4.new_code_cell("from tricept_nb.validation import check_int\n"
                                          "seed = check_int(seed, 'seed', minimum=0, maximum=10)"),
                nbformat.v4.new_code_cell("import time\ntime.sleep(nap)\nprint(seed + 1)")]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    path = tmp_path / "checking.ipynb"
    nbformat.write(nb, path)
    return path


def test_cli_reports_a_failed_check_in_one_line(checking_notebook, tmp_path, capsys):
    assert main([str(checking_notebook), str(tmp_path / "o.ipynb"), "-p", "seed", "-1"]) == 2
    err = capsys.readouterr().err
    assert err.strip().count("\n") == 0
    assert "seed=-1 is outside the allowed range [0, 10]" in err


def test_cli_stops_a_cell_that_runs_too_long(checking_notebook, tmp_path, capsys):
    assert main([str(checking_notebook), str(tmp_path / "o.ipynb"), "-p", "nap", "60", "--timeout", "3"]) == 1
    err = capsys.readouterr().err
    assert err.startswith("error: ") and err.strip().count("\n") == 0


def test_cli_skips_a_run_from_the_same_inputs(tiny_notebook, tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("TRICEPT_BUILD", str(tmp_path / "build"))
    out = tmp_path / "o.ipynb"
    args = [str(tiny_notebook), str(out), "-p", "seed", "3", "--skip-unchanged"]
    assert main(args) == 0
    assert "unchanged" not in capsys.readouterr().out
    stamp = tmp_path / "o.ipynb.inputs.json"
    assert stamp.exists()
    assert main(args) == 0
    assert "unchanged: " in capsys.readouterr().out
    # Another kernel server (make test starts one per run, on a new socket): still the same inputs.
    monkeypatch.setenv("TRICEPT_KERNEL_SERVER", str(tmp_path / "no-server-here"))
    assert main(args) == 0
    assert "unchanged: " in capsys.readouterr().out
    monkeypatch.delenv("TRICEPT_KERNEL_SERVER")
    # Another parameter value, an edited notebook, or a file the run wrote gone: executed again.
    assert main(args[:4] + ["4", "--skip-unchanged"]) == 0
    assert "unchanged" not in capsys.readouterr().out
    assert main(args) == 0
    capsys.readouterr()
    nb = nbformat.read(tiny_notebook, 4)
    nb.cells[1].source = "print(seed + 1)"
    nbformat.write(nb, tiny_notebook)
    assert main(args) == 0
    assert "unchanged" not in capsys.readouterr().out
    record = json.loads(stamp.read_text())
    record["wrote"] = {str(tmp_path / "build" / "figures" / "gone.png"): "0" * 64}
    stamp.write_text(json.dumps(record))
    assert main(args) == 0
    assert "unchanged" not in capsys.readouterr().out
    # A failed run leaves no stamp behind.
    nb.cells[1].source = "raise RuntimeError('no')"
    nbformat.write(nb, tiny_notebook)
    assert main(args) == 1
    assert not stamp.exists()
    assert main([str(tmp_path / "missing.ipynb"), str(out), "--skip-unchanged"]) == 2


def test_a_kernel_slow_to_exit_finishes_its_exit_handlers(tmp_path, monkeypatch):
    # A chapter's figures are committed by the kernel's exit handler: a kernel that takes longer
    # to exit than jupyter_client's wait (5 s; joblib workers to stop on a loaded machine) must
    # not be killed before it has run. That wait is cut to 1 s here, so that the handler's 2.5 s
    # outlast it without the test sleeping 7 s: a manager that kept the library's wait kills it.
    from jupyter_client.manager import KernelManager

    monkeypatch.setattr(KernelManager.class_traits()["shutdown_wait_time"], "default_value", 1.0)
    marker = tmp_path / "exited"
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell(
        "import atexit, time\n"
        f"atexit.register(lambda: (time.sleep(2.5), open({str(marker)!r}, 'w').write('ok')))")]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    path = tmp_path / "slow.ipynb"
    nbformat.write(nb, path)
    run_notebook(path, tmp_path / "out.ipynb", kernel_name="python3")
    assert marker.read_text() == "ok"


def test_cli_makes_the_output_folder(tiny_notebook, tmp_path):
    out = tmp_path / "not" / "yet" / "o.ipynb"
    assert main([str(tiny_notebook), str(out), "-p", "seed", "2"]) == 0
    assert out.is_file()


class _Channel:
    # A channel that hands out its scripted messages (Empty where the script says None) and
    # records the timeout of each read.
    def __init__(self, script, log, name):
        self.script, self.log, self.name = list(script), log, name

    async def get_msg(self, timeout=None):
        from queue import Empty

        self.log.append((self.name, timeout))
        msg = self.script.pop(0) if self.script else None
        if msg is None:
            raise Empty
        return msg

    async def msg_ready(self):
        return bool(self.script) and self.script[0] is not None


def test_a_new_kernel_is_ready_without_an_idle_wait(monkeypatch):
    import asyncio

    from tricept_nb.pipeline import notebook

    client_class = notebook._patient_kernel_manager().client_factory.default_value
    log = []
    client = client_class.__new__(client_class)
    reply = {"msg_type": "kernel_info_reply", "content": {}}
    # The first reply comes before IOPub is connected (no IOPub message): the kernel is asked
    # again. Then two messages wait on IOPub: one proves it connected, the other is taken.
    monkeypatch.setattr(client_class, "shell_channel", _Channel([reply, reply], log, "shell"), raising=False)
    monkeypatch.setattr(client_class, "iopub_channel", _Channel([None, {"msg_type": "status"}, {"msg_type": "stream"}],
                                                                log, "iopub"), raising=False)
    monkeypatch.setattr(client_class, "kernel_info", lambda self: log.append(("kernel_info", None)))

    async def is_alive(self):
        return True

    monkeypatch.setattr(client_class, "is_alive", is_alive)
    handled = []
    monkeypatch.setattr(client_class, "_handle_kernel_info_reply", lambda self, msg: handled.append(msg))
    asyncio.run(client.wait_for_ready(timeout=5))
    assert handled == [reply]
    assert log == [("kernel_info", None), ("shell", 1), ("iopub", 0.2),
                   ("kernel_info", None), ("shell", 1), ("iopub", 0.2),
                   ("iopub", 0)]  # what was left is taken at once: no read waits for nothing to come


def test_the_manager_looks_for_the_kernels_exit_often(monkeypatch):
    import asyncio

    from tricept_nb.pipeline import notebook

    manager = notebook._patient_kernel_manager()(kernel_name="python3")
    alive, naps = [True, True, False], []

    async def is_alive(self):
        return alive.pop(0)

    monkeypatch.setattr(type(manager), "is_alive", is_alive)
    real_sleep = asyncio.sleep
    monkeypatch.setattr(asyncio, "sleep", lambda s, *a: naps.append(s) or real_sleep(0, *a))
    asyncio.run(manager._async_wait(pollinterval=0.1))  # as finish_shutdown calls it
    assert naps == [notebook.EXIT_POLL_S] * 2 and notebook.EXIT_POLL_S <= 0.01
