"""A papermill runner for the chapters that refuses unknown parameter names.

papermill only warns about a ``-p`` name the notebook does not declare; :func:`run_notebook`
turns that into a ``ValueError``. Each chapter checks its parameters in the first code cell
after its parameters cell with the package's one set of checks (:mod:`tricept_nb.validation`:
``seed = check_int(seed, "seed", minimum=0)``); a failed check there is reported by
:func:`run_notebook` as one :class:`ParameterError` line, without papermill's traceback.
"""

from __future__ import annotations

import functools
import math
from pathlib import Path

__all__ = ["ParameterError", "declared_parameters", "run_notebook", "DEFAULT_TIMEOUT_S"]

#: Seconds a single cell may run under :func:`run_notebook` before the run is stopped.
DEFAULT_TIMEOUT_S = 1800


class ParameterError(ValueError):
    """A notebook parameter with a bad value; the message names the parameter."""


def declared_parameters(path: str | Path) -> dict:
    """The names and defaults of a notebook's ``parameters`` cell (via papermill)."""
    path = _notebook_path(path, "path")
    import papermill as pm

    return {name: info["default"] for name, info in pm.inspect_notebook(str(path)).items()}


def _notebook_path(path, name: str) -> Path:
    if not isinstance(path, (str, Path)):
        raise TypeError(f"{name}={path!r} must be a str or Path to a .ipynb file")
    path = Path(path)
    if path.suffix != ".ipynb" or not path.is_file():
        raise ValueError(f"{name}={str(path)!r} is not a notebook file (.ipynb)")
    return path


def run_notebook(path: str | Path, output: str | Path, parameters: dict | None = None, *,
                 timeout: float | None = DEFAULT_TIMEOUT_S, **kwargs):
    """Execute a notebook with papermill after checking every parameter name it is given.

    Parameters
    ----------
    timeout : float or None
        Seconds each cell may run (papermill's ``execution_timeout``); ``None`` for no limit.
    **kwargs
        Passed to ``papermill.execute_notebook``. ``output`` is written when the run ends, and
        with the failing cell's error when a cell fails, but not before and after every cell as
        papermill does by default (``request_save_on_cell_execute=True`` restores that): those
        writes serialize the whole notebook twice per cell, about 5 s of a core over the
        chapters.

    Raises
    ------
    ValueError
        If a name in ``parameters`` is not declared in the notebook's parameters cell.
    ParameterError
        If the notebook's check of a parameter fails: the check's one-line message, without the
        papermill traceback.
    papermill.PapermillExecutionError
        If another cell fails.
    """
    path = _notebook_path(path, "path")
    if not isinstance(output, (str, Path)):
        raise TypeError(f"output={output!r} must be a str or Path")
    if parameters is not None and not isinstance(parameters, dict):
        raise TypeError(f"parameters={parameters!r} must be a dict of name: value")
    if timeout is not None and (isinstance(timeout, bool) or not isinstance(timeout, (int, float))
                                or not 0 < timeout < math.inf):
        raise ValueError(f"timeout={timeout!r} must be a positive number of seconds or None")
    import papermill as pm

    parameters = dict(parameters or {})
    known = declared_parameters(path)
    unknown = sorted(set(parameters) - set(known))
    if unknown:
        raise ValueError(
            f"parameters: unknown parameter(s) {unknown} for {path.name}; it declares {sorted(known)}"
        )
    kwargs.setdefault("kernel_manager_class", _patient_kernel_manager())
    kwargs.setdefault("request_save_on_cell_execute", False)
    try:
        return pm.execute_notebook(str(path), str(output), parameters=parameters,
                                   cwd=str(path.parent), progress_bar=False,
                                   execution_timeout=timeout, **kwargs)
    except pm.PapermillExecutionError as exc:
        if _is_check_cell(output, exc.cell_index) and exc.ename in ("ValueError", "TypeError", "ParameterTypeError"):
            raise ParameterError(f"{path.name}: {exc.evalue}") from None
        raise


#: Seconds a kernel may take to exit after the run before it is killed. Its exit handlers
#: commit the run's figures (:func:`tricept_nb.pipeline.provenance.finish`); a kernel whose
#: sweep left joblib workers to stop, on a loaded machine, takes longer than jupyter_client's
#: 5 s, and a killed kernel leaves its figures staged.
KERNEL_EXIT_S = 120.0


#: Seconds between two looks at a kernel that has been asked to exit (jupyter_client looks every 0.1 s).
EXIT_POLL_S = 0.01


@functools.cache
def _patient_kernel_manager():
    # nbclient's kernel manager (the asynchronous one), waiting KERNEL_EXIT_S for the kernel to
    # exit and looking every EXIT_POLL_S whether it has; its clients wait for a kernel as
    # _prompt_client does.
    import asyncio

    from jupyter_client.manager import AsyncKernelManager
    from traitlets import Float, Type

    async def wait(self, pollinterval: float = 0.1) -> None:
        # The library's wait (it polls until the kernel is gone; its callers time it out), more often.
        while await self.is_alive():
            await asyncio.sleep(min(pollinterval, EXIT_POLL_S))

    return type("PatientKernelManager", (AsyncKernelManager,), {
        "shutdown_wait_time": Float(KERNEL_EXIT_S, config=True),
        "client_factory": Type(_prompt_client(), klass="jupyter_client.asynchronous.AsyncKernelClient", config=True),
        "_async_wait": wait,
    })


@functools.cache
def _prompt_client():
    # jupyter_client's asynchronous client, whose wait for a new kernel ends when the kernel has
    # answered kernel_info and an IOPub message has arrived (IOPub is connected), as the library's
    # does, and then takes what IOPub holds without waiting. The library's then reads IOPub until
    # 0.2 s pass without a message: 0.2 s of every run idle. nbclient reads only the IOPub
    # messages of the requests it sends, so nothing read or left there reaches a notebook.
    import time
    from queue import Empty

    from jupyter_client.asynchronous import AsyncKernelClient

    class PromptKernelClient(AsyncKernelClient):
        """An asynchronous kernel client whose ``wait_for_ready`` does not idle at its end."""

        async def wait_for_ready(self, timeout: float | None = None) -> None:
            deadline = time.monotonic() + (math.inf if timeout is None else timeout)
            while True:
                self.kernel_info()
                try:
                    msg = await self.shell_channel.get_msg(timeout=1)
                except Empty:
                    pass
                else:
                    if msg["msg_type"] == "kernel_info_reply":
                        try:
                            await self.iopub_channel.get_msg(timeout=0.2)
                        except Empty:  # IOPub not connected yet: ask again
                            pass
                        else:
                            self._handle_kernel_info_reply(msg)
                            break
                if not await self.is_alive():
                    raise RuntimeError("Kernel died before replying to kernel_info")
                if time.monotonic() > deadline:
                    raise RuntimeError(f"Kernel didn't respond in {timeout:.0f} seconds")
            while await self.iopub_channel.msg_ready():
                await self.iopub_channel.get_msg(timeout=0)

    return PromptKernelClient


def _is_check_cell(output, index: int) -> bool:
    # Whether the failed cell is the chapter's check of its parameters: the first code cell after
    # the parameters (and papermill's injected parameters), found by its error output (papermill
    # adds a banner cell to the saved notebook, so ``index`` may not count the saved cells).
    import nbformat

    try:
        cells = nbformat.read(str(output), as_version=4).cells
    except (OSError, ValueError):
        return False
    tags = [set(c.metadata.get("tags", [])) for c in cells]
    last = max((i for i, t in enumerate(tags) if t & {"parameters", "injected-parameters"}), default=None)
    if last is None:
        return False
    following = [i for i in range(last + 1, len(cells)) if cells[i].cell_type == "code"]
    return bool(following) and any(o.get("output_type") == "error" for o in cells[following[0]].get("outputs", []))
