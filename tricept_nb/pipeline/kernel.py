"""The project's Jupyter kernel: ipykernel's, with an orderly shutdown.

Usage: ``python -m tricept_nb.pipeline.kernel -f CONNECTION_FILE`` (the kernelspec's command,
which ``make install`` writes: ``python -m tricept_nb.pipeline.kernel --install``).

ipykernel 7.4 answers a ``shutdown_request`` on its control thread: it asks the main loop to
stop and then flushes ``sys.stdout`` and ``sys.stderr`` through the IOPub thread. The main thread
meanwhile leaves its loop, and the interpreter's exit handlers stop the IOPub thread (registered
last, it is stopped first) and then join the control thread. When the IOPub thread stops between
a flush's check that it is alive and its handing the flush over, the control thread waits for it,
up to ``OutStream.flush_timeout`` (10 s) a flush, and the exit waits on the control thread:
measured here, one kernel in six took 10 to 60 s to exit after its last cell, tens of seconds
of a core in every ``make test``. ``KernelApp``, an ``IPKernelApp`` with its own ``start``, ends
the control and shell-channel threads when the main loop ends, while the IOPub thread still
runs; everything else is ipykernel's own.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from ipykernel.kernelapp import IPKernelApp

__all__ = ["KernelApp", "install", "main"]

#: The module the kernelspec runs.
MODULE = "tricept_nb.pipeline.kernel"


class KernelApp(IPKernelApp):
    """ipykernel's kernel application; when its loop ends, the control and shell-channel threads
    finish their work and end before the interpreter's exit handlers stop the IOPub thread."""

    def start(self):
        super().start()
        for thread in (self.control_thread, self.shell_channel_thread):
            if thread is not None and thread.is_alive():
                thread.stop()
                thread.join()


def install(prefix: str = sys.prefix, name: str = "python3",
            display_name: str = "Python 3 (tricept-nb)") -> Path:
    """Install ipykernel's kernelspec ``name`` under ``prefix`` with this module as its command in
    place of ``ipykernel_launcher``; returns its folder."""
    from ipykernel.kernelspec import install as ipykernel_install

    folder = Path(ipykernel_install(prefix=prefix, kernel_name=name, display_name=display_name))
    spec = json.loads((folder / "kernel.json").read_text())
    spec["argv"] = [MODULE if arg == "ipykernel_launcher" else arg for arg in spec["argv"]]
    if MODULE not in spec["argv"]:
        raise RuntimeError(f"ipykernel's kernelspec runs {spec['argv']}, not ipykernel_launcher")
    (folder / "kernel.json").write_text(json.dumps(spec, indent=1) + "\n")
    return folder


def main(argv: list[str] | None = None) -> int:
    """``--install``: :func:`install`; anything else: the kernel, with ipykernel's arguments."""
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv == ["--install"]:
        print(f"kernelspec python3 installed in {install()}")
        return 0
    KernelApp.launch_instance(argv=argv)
    return 0


if __name__ == "__main__":
    # As ipykernel_launcher: the working folder off sys.path (IPython puts it back for the user).
    if sys.path and (sys.path[0] == "" or Path(sys.path[0]) == Path.cwd()):
        del sys.path[0]
    sys.exit(main())
