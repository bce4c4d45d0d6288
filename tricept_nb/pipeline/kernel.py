"""The project's Jupyter kernel: ipykernel's, with an orderly shutdown, and a server that starts
kernels from a process that has already imported the chapters' libraries.

Usage: ``python -m tricept_nb.pipeline.kernel -f CONNECTION_FILE`` (the kernelspec's command,
which ``make install`` writes: ``python -m tricept_nb.pipeline.kernel --install``), and
``python -Xfrozen_modules=off -m tricept_nb.pipeline.kernel --serve -- COMMAND [ARG]...``.

**Shutdown.** ipykernel 7.4 answers a ``shutdown_request`` on its control thread: it asks the
main loop to stop and then flushes ``sys.stdout`` and ``sys.stderr`` through the IOPub thread.
The main thread meanwhile leaves its loop, and the interpreter's exit handlers stop the IOPub
thread (registered last, it is stopped first) and then join the control thread. When the IOPub
thread stops between a flush's check that it is alive and its handing the flush over, the
control thread waits for it, up to ``OutStream.flush_timeout`` (10 s) a flush, and the exit
waits on the control thread: measured here, one kernel in six took 10 to 60 s to exit after its
last cell, tens of seconds of a core in every ``make test``. The kernel application of
:func:`kernel_app` ends the control and shell-channel threads when the main loop ends, while the
IOPub thread still runs; everything else is ipykernel's own.

**Kernel server.** A kernel spends about 3 s of a core importing numpy, pandas, scipy,
scikit-learn, IPython and the package before its first cell does anything, and ``make test``
starts some forty kernels. ``--serve`` runs COMMAND (``make test`` runs its steps so) beside a
server that imports those libraries once (:data:`PRELOAD`) and forks a kernel for each request;
COMMAND and everything it starts find the server in ``$TRICEPT_KERNEL_SERVER``. The kernelspec's
command asks the server for a kernel and stands in for it: it passes its standard streams, its
working folder and environment to the fork, relays the signals Jupyter sends it (an interrupt is
a SIGINT), and exits with the kernel's status; a forked kernel whose requester dies (Jupyter
kills it) kills itself. A forked kernel computes what a started one computes: the server serves
only requests whose interpreter, interpreter flags, import-relevant environment (every variable
that starts with one of :data:`IMPORT_ENVIRONMENT`: the numeric emulations, ``PYTHON*``,
``TRICEPT_*``, ...) and package sources are the ones it imported under, and refuses any other;
a refused request, or one without a server, starts the kernel in the requesting process as usual.
What the server imported is moved out of the garbage collector's reach (``gc.freeze``) before it
forks: a kernel's collections (IPython runs a full one as the kernel exits: 0.2 s of a core over
the imported heap, in every kernel) pass over the kernel's own objects alone, and leave the
pages it shares with the server unwritten. A kernel that ends wakes the server at once
(``SIGCHLD``), so that its requester learns of it then, not at the server's next look.
A forked kernel ends as any process does (its threads joined, every exit handler run, its
streams flushed) but without tearing down the server's modules (0.6-0.8 s of a core saved).

**Chapter runners.** The server also forks the chapters' runner (``python -Xfrozen_modules=off
-m tricept_nb.pipeline.run``, as ``make`` starts it for each chapter) when asked by
:func:`forked`: the runner's papermill, nbclient and jupyter_client (0.7 s of a core to import)
are then imported once, in the server, as the kernels' libraries are. A runner is served, or
refused, as a kernel is; a refused one runs in the requesting process.

**Checks.** ``python -Xfrozen_modules=off -m tricept_nb.pipeline.kernel --fork ROLE [--] ARGS``
runs one of :data:`RUNNERS` so, with ``ARGS`` as its command line: ``pytest`` (as ``python -m
pytest``), ``readme`` (the README check, as ``make test`` runs it) and ``book`` (``jupyter-book``,
as ``make test`` builds the book). Each then starts with numpy, pandas, scipy, matplotlib and the
package imported: the README check takes 1.9 s of a core instead of 4.5, a run of the unit tests
about 2 s less, and the book's build, whose API page imports every module of the package, 18.5 s
instead of 23-26 (the same HTML, file for file).

**Child processes.** At shutdown ipykernel signals the kernel's child processes and polls for
them for up to 29 s, counting dead ones it has not reaped; the resource trackers that a joblib
sweep on several workers leaves ignore SIGTERM, so such a kernel (chapter 4's) waited 29 s
before it exited. The kernel of :func:`kernel_app` ends and reaps them first
(:func:`end_children`).
"""

from __future__ import annotations

import atexit
import gc
import json
import os
import select
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
from pathlib import Path

__all__ = ["kernel_app", "end_children", "install", "serve", "forked", "main", "PRELOAD", "SERVER_ENV",
           "IMPORT_ENVIRONMENT", "CHILD_GRACE_S", "ROLES", "RUNNERS"]

#: The module the kernelspec runs.
MODULE = "tricept_nb.pipeline.kernel"
#: The environment variable that holds the kernel server's socket.
SERVER_ENV = "TRICEPT_KERNEL_SERVER"
#: Prefixes of the environment variables that can change what an import does or how numbers round;
#: the server serves a request only where all of them are as it imported under.
IMPORT_ENVIRONMENT = ("PYTHON", "OPENBLAS", "GOTO", "NPY_", "NUMPY", "OMP_", "MKL_", "GLIBC_", "LD_", "MPL",
                      "NUMBA_", "SCIPY", "SKLEARN", "JOBLIB", "LOKY", "TRICEPT_", "VIRTUAL_ENV", "JUPYTER", "IPYTHON", "XDG_",
                      "HOME")
#: What the server imports before it forks kernels: the libraries and package modules that the
#: chapters import in their first cells. Nothing that imports ``matplotlib.pyplot``: pyplot ties
#: itself to the IPython shell it finds when it is imported, and the shell exists only in a kernel.
PRELOAD = (
    "numpy", "scipy.linalg", "scipy.optimize", "scipy.spatial", "scipy.stats", "scipy.interpolate", "pandas",
    "sklearn.base", "sklearn.utils.validation", "sympy", "matplotlib", "threadpoolctl", "joblib", "numba",
    # What drawing and saving a chapter's figures imports besides pyplot (0.25 s of a core a chapter).
    "matplotlib.figure", "matplotlib.backends.backend_agg", "mpl_toolkits.mplot3d", "matplotlib._constrained_layout",
    "matplotlib._tight_bbox", "PIL.PngImagePlugin", "fontTools.ttLib",
    "IPython", "IPython.display", "ipykernel.kernelapp", "ipykernel.ipkernel", "ipykernel.zmqshell",
    "ipykernel.debugger",
    "jupyter_client.session", "myst_nb",
    "tricept_nb", "tricept_nb.validation", "tricept_nb.text", "tricept_nb.pipeline.cache",
    "tricept_nb.pipeline.provenance", "tricept_nb.robot.kinematics", "tricept_nb.robot.symbolic",
    "tricept_nb.nets.mlp", "tricept_nb.nets.rbf", "tricept_nb.paper.data", "tricept_nb.paper.printed",
    "tricept_nb.paper.verdicts", "tricept_nb.studies.experiments", "tricept_nb.studies.rounding",
    "tricept_nb.studies.sweeps",
    # The chapters' runner (role "run").
    "papermill", "nbclient", "nbformat", "jupyter_client.manager", "tricept_nb.pipeline.run",
)
#: The modules whose ``main(argv)`` the server forks, by role: the chapters' runner
#: (:mod:`tricept_nb.pipeline.run`, which asks for it, so it is named here, not imported),
#: pytest, the README check and the book's build (``jupyter-book``) (``--fork``).
RUNNERS = {"run": "tricept_nb.pipeline.run", "pytest": "pytest", "readme": "tricept_nb.report.readme",
           "book": "jupyter_book.cli.main"}
#: What the server forks: a kernel (the kernelspec's command) or one of :data:`RUNNERS`.
ROLES = ("kernel", *RUNNERS)

_APP = []

#: Seconds a child process of a kernel has, at shutdown, to end after SIGTERM before SIGKILL.
CHILD_GRACE_S = 0.2


def end_children(grace: float = CHILD_GRACE_S) -> int:
    """End the processes in this process's group that descend from it, as ipykernel does at
    shutdown (SIGTERM, then SIGKILL), and reap them; returns how many there were.

    ipykernel 7.4 signals them and then polls for them for up to 29 s (SIGTERM, then SIGKILL,
    each with sleeps of 0.01-10 s), counting the dead ones it does not reap: a process that
    ignores SIGTERM, as the resource trackers of multiprocessing and joblib do, holds the kernel
    29 s after every chapter that ran a sweep on several workers. Reaped here first, nothing is
    left for it to wait on.
    """
    try:
        import psutil
    except ImportError:
        return 0
    group = os.getpgrp()
    children = []
    for child in psutil.Process().children(recursive=True):
        try:
            if os.getpgid(child.pid) == group:
                children.append(child)
        except OSError:
            pass
    for signum in (signal.SIGTERM, signal.SIGKILL):
        for child in children:
            try:
                child.send_signal(signum)
            except psutil.Error:
                pass
        _, children = psutil.wait_procs(children, timeout=grace)
        if not children:
            break
    return len(children)


def kernel_app():
    """ipykernel's ``IPKernelApp`` with a ``start`` that, when the main loop ends, stops and joins
    the control and shell-channel threads before the interpreter's exit handlers run, and a
    kernel whose shutdown ends its child processes with :func:`end_children` (the classes are
    made on first use: the requesting side of the server imports no ipykernel)."""
    if not _APP:
        from ipykernel.ipkernel import IPythonKernel
        from ipykernel.kernelapp import IPKernelApp
        from traitlets import Type

        class Kernel(IPythonKernel):
            """ipykernel's kernel; at shutdown its child processes are ended and reaped first."""

            def do_shutdown(self, restart):
                end_children()
                return super().do_shutdown(restart)

        class KernelApp(IPKernelApp):
            """ipykernel's kernel application; its control and shell-channel threads end with its loop."""

            kernel_class = Type(Kernel, klass="ipykernel.kernelbase.Kernel").tag(config=True)

            def start(self):
                super().start()
                for thread in (self.control_thread, self.shell_channel_thread):
                    if thread is not None and thread.is_alive():
                        thread.stop()
                        thread.join()

        _APP.append(KernelApp)
    return _APP[0]


def install(prefix: str = sys.prefix, name: str = "python3",
            display_name: str = "Python 3 (tricept-nb)") -> Path:
    """Install ipykernel's kernelspec ``name`` under ``prefix`` with this module as its command in
    place of ``ipykernel_launcher``; returns its folder."""
    from ipykernel.kernelspec import write_kernel_spec
    from jupyter_client.kernelspec import KernelSpecManager

    # As ipykernel's own install (without debugpy's frozen-module warning), staged in a folder
    # that is removed afterwards (ipykernel's install leaves its empty temporary folder behind).
    with tempfile.TemporaryDirectory() as stage:
        staged = Path(write_kernel_spec(Path(stage) / name, overrides={"display_name": display_name},
                                        python_arguments=["-Xfrozen_modules=off"]))
        spec = json.loads((staged / "kernel.json").read_text())
        spec["argv"] = [MODULE if arg == "ipykernel_launcher" else arg for arg in spec["argv"]]
        if MODULE not in spec["argv"]:
            raise RuntimeError(f"ipykernel's kernelspec runs {spec['argv']}, not ipykernel_launcher")
        (staged / "kernel.json").write_text(json.dumps(spec, indent=1) + "\n")
        return Path(KernelSpecManager().install_kernel_spec(str(staged), kernel_name=name, prefix=prefix))


# ---------------------------------------------------------------------------------------------
# The requests, and what must be equal for the server to serve one.

def _import_environment(env: dict) -> dict:
    return {k: v for k, v in env.items() if k.startswith(IMPORT_ENVIRONMENT) and k != SERVER_ENV}


def _interpreter() -> dict:
    return {"python": sys.executable, "flags": list(sys.flags), "xoptions": sorted(map(str, sys._xoptions.items()))}


def _send(conn: socket.socket, message: dict, fds=()) -> None:
    data = json.dumps(message).encode() + b"\n"
    if fds:
        sent = socket.send_fds(conn, [data], list(fds))
        data = data[sent:]
    conn.sendall(data)


class _Lines:
    # Newline-separated JSON messages from a stream socket, with the file descriptors of the first.
    def __init__(self, conn: socket.socket):
        self.conn, self.buffer, self.fds = conn, b"", []

    def read(self, with_fds: bool = False) -> dict | None:
        while b"\n" not in self.buffer:
            if with_fds and not self.fds:
                chunk, fds, _, _ = socket.recv_fds(self.conn, 1 << 16, 3)
                self.fds = list(fds)
            else:
                chunk = self.conn.recv(1 << 16)
            if not chunk:
                return None
            self.buffer += chunk
        line, self.buffer = self.buffer.split(b"\n", 1)
        return json.loads(line)


# ---------------------------------------------------------------------------------------------
# The requesting side: the kernelspec's command.

def forked(role: str, argv: list[str]) -> int | None:
    """Run ``role`` (one of :data:`ROLES`) with ``argv`` in a process forked by the server in
    ``$TRICEPT_KERNEL_SERVER``, with this process's standard streams, folder and environment,
    relaying the signals this process gets; returns its exit status, or None when there is no
    server or it refused the request (the caller then runs ``role`` itself)."""
    if role not in ROLES:
        raise ValueError(f"role={role!r} must be one of {ROLES}")
    if not isinstance(argv, (list, tuple)) or not all(isinstance(a, str) for a in argv):
        raise TypeError(f"argv={argv!r} must be a list of str")
    address = os.environ.get(SERVER_ENV)
    return _through_server(address, list(argv), role) if address else None


def _through_server(address: str, argv: list[str], role: str) -> int | None:
    # The exit status of what the server ran, None when there is none or it refused.
    conn = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    try:
        conn.connect(address)
        _send(conn, {"argv": argv, "role": role, "cwd": os.getcwd(), "env": dict(os.environ), **_interpreter()},
              fds=(0, 1, 2))
        lines = _Lines(conn)
        reply = lines.read()
    except OSError:
        conn.close()
        return None
    if not reply or "pid" not in reply:
        conn.close()
        return None
    pid = reply["pid"]

    def relay(signum, _frame):
        try:
            os.kill(pid, signum)
        except ProcessLookupError:
            pass

    for signum in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP, signal.SIGQUIT, signal.SIGUSR1, signal.SIGUSR2):
        signal.signal(signum, relay)
    parent = os.getppid()
    while True:
        ready = b"\n" in lines.buffer or select.select([conn], [], [], 1.0)[0]
        if ready:
            reply = lines.read()
            return int(reply["exit"]) if reply else 1
        if os.getppid() != parent:  # whoever started the kernel is gone: so is the kernel
            relay(signal.SIGKILL, None)
            return 1


def _run_kernel(argv: list[str]) -> None:
    kernel_app().launch_instance(argv=argv)


#: In a forked kernel: its exit status once the kernel has ended normally (else 1).
_FORKED: list = []


def _end_forked_kernel() -> None:
    # The server's first exit handler, so the last to run: in a forked kernel, once its threads
    # are joined and every other exit handler has run (as the interpreter ends any process), the
    # process ends without tearing down the modules the server imported (0.6-0.8 s of a core in
    # every kernel, for nothing: the process is about to go).
    if _FORKED:
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except (AttributeError, OSError, ValueError):
                pass
        os._exit(_FORKED[-1])


# ---------------------------------------------------------------------------------------------
# The server.

class _Child(Exception):
    # Raised in a forked process, to leave the server's loop with its role and arguments.
    def __init__(self, argv, role="kernel"):
        super().__init__()
        self.argv, self.role = argv, role


def _os_threads() -> int:
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Threads:"):
                return int(line.split()[1])
    except OSError:
        pass
    return threading.active_count()


def _preload() -> None:
    # As the kernel does before it imports matplotlib: its inline backend.
    os.environ.setdefault("MPLBACKEND", "module://matplotlib_inline.backend_inline")
    import importlib

    for name in PRELOAD:
        try:
            importlib.import_module(name)
        except ImportError:
            pass


def _refusal(request: dict, imported_under: dict, fingerprint: str) -> str | None:
    from .cache import code_fingerprint

    if {k: request.get(k) for k in ("python", "flags", "xoptions")} != _interpreter():
        return "another interpreter or other interpreter flags"
    if _import_environment(request.get("env", {})) != imported_under:
        return "another environment"
    if code_fingerprint() != fingerprint:
        return "the package's sources changed since the server imported them"
    if request.get("role", "kernel") not in ROLES:
        return f"an unknown role {request.get('role')!r}"
    return None


def _fork_kernel(conn: socket.socket, lines: _Lines, request: dict, listener: socket.socket, others, fds) -> int:
    sys.stdout.flush()
    sys.stderr.flush()
    pid = os.fork()
    if pid:
        return pid
    # The kernel: a session of its own (as Jupyter starts one: a Ctrl-C at the terminal is not
    # an interrupt), the requester's streams, folder and environment, default signal handling.
    os.setsid()
    signal.set_wakeup_fd(-1)
    listener.close()
    for other in others:
        other.close()
    for fd in fds:
        os.close(fd)
    signal.signal(signal.SIGINT, signal.default_int_handler)
    for signum in (signal.SIGTERM, signal.SIGHUP, signal.SIGQUIT, signal.SIGCHLD):
        signal.signal(signum, signal.SIG_DFL)
    for target, fd in enumerate(lines.fds):
        os.dup2(fd, target)
        os.close(fd)
    os.chdir(request["cwd"])
    os.environ.clear()
    os.environ.update(request["env"])
    argv = list(request["argv"])
    role = request.get("role", "kernel")
    if role == "kernel" and os.environ.get("JPY_PARENT_PID", "").isdigit():
        # ipykernel reads its parent's pid from the environment when it is imported, which was in
        # the server: the requester's is given on the command line instead.
        argv.append(f"--IPKernelApp.parent_handle={os.environ['JPY_PARENT_PID']}")
    sys.argv = [sys.argv[0], *argv]

    def watch():
        # The requester closes its end when it dies (Jupyter kills it): the kernel follows.
        try:
            while conn.recv(1 << 10):
                pass
        except OSError:
            pass
        os.kill(os.getpid(), signal.SIGKILL)

    threading.Thread(target=watch, name="requester", daemon=True).start()
    raise _Child(argv, role)


def serve(command: list[str]) -> int:
    """Run ``command`` with a kernel server beside it (see the module's description) and return
    its exit status. The server imports :data:`PRELOAD` at the first request, then forks a kernel
    for each request it serves, until the command exits."""
    from .cache import code_fingerprint

    if not command:
        raise ValueError("serve: no command to run beside the server")
    atexit.register(_end_forked_kernel)
    folder = tempfile.mkdtemp(prefix="tricept-kernels-")
    address = os.path.join(folder, "socket")
    listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    listener.bind(address)
    listener.listen(64)
    imported_under = _import_environment(os.environ)
    me = os.getpid()
    # A child that ends (a kernel, the command) wakes the loop at once: its requester learns of
    # it then, not at the loop's next look (0.1 s later, in every kernel's shutdown).
    woken, wake = os.pipe()
    os.set_blocking(wake, False)
    signal.signal(signal.SIGCHLD, lambda *_: None)
    signal.set_wakeup_fd(wake)
    proc = subprocess.Popen(command, env={**os.environ, SERVER_ENV: address})
    # Ctrl-C reaches the command, which stops; the server stops when it has.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    # What it serves is imported at the first request: a command that starts no kernel (a make
    # with nothing to do) costs nothing.
    fingerprint, forkable = None, False
    kernels: dict[int, socket.socket] = {}
    try:
        while proc.poll() is None:
            ready, _, _ = select.select([listener, woken], [], [], 0.1)
            if woken in ready:
                os.read(woken, 1 << 10)
            if listener in ready:
                conn, _ = listener.accept()
                lines = _Lines(conn)
                try:
                    request = lines.read(with_fds=True)
                    if fingerprint is None:
                        fingerprint = code_fingerprint()
                        _preload()
                        # What it imported is never garbage: collections in the kernels (IPython
                        # runs one as a kernel exits, 0.2 s of a core over the imported heap)
                        # pass over what they made, and leave the shared pages unwritten.
                        gc.freeze()
                        # A process with threads cannot fork safely (a multithreaded BLAS, say).
                        forkable = _os_threads() == 1
                    reason = "the server has threads" if not forkable else (
                        "no request" if request is None else _refusal(request, imported_under, fingerprint))
                    if reason:
                        _send(conn, {"refused": reason})
                        conn.close()
                    else:
                        pid = _fork_kernel(conn, lines, request, listener, kernels.values(), (woken, wake))
                        kernels[pid] = conn
                        _send(conn, {"pid": pid})
                except (OSError, ValueError, KeyError, TypeError):  # a requester gone, or not one
                    conn.close()
                finally:
                    if os.getpid() == me:
                        for fd in lines.fds:
                            os.close(fd)
            for pid in list(kernels):
                done, status = os.waitpid(pid, os.WNOHANG)
                if done:
                    conn = kernels.pop(pid)
                    try:
                        _send(conn, {"exit": os.waitstatus_to_exitcode(status)})
                    except OSError:
                        pass
                    conn.close()
    finally:
        if os.getpid() == me:
            for pid, conn in kernels.items():  # the command is gone: nobody waits on these
                try:
                    os.kill(pid, signal.SIGKILL)
                    os.waitpid(pid, 0)
                except OSError:
                    pass
                conn.close()
            listener.close()
            signal.set_wakeup_fd(-1)
            signal.signal(signal.SIGCHLD, signal.SIG_DFL)
            os.close(woken)
            os.close(wake)
            shutil.rmtree(folder, ignore_errors=True)  # it holds the socket alone
    return proc.wait()


def main(argv: list[str] | None = None) -> int:
    """``--install``: :func:`install`; ``--serve [--] COMMAND...``: :func:`serve`; ``--fork ROLE
    [--] ARGS...``: one of :data:`RUNNERS` with ``ARGS`` (from the server if one serves it);
    anything else: a kernel, with ipykernel's arguments (from the server in
    ``$TRICEPT_KERNEL_SERVER`` if one serves it)."""
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv == ["--install"]:
        print(f"kernelspec python3 installed in {install()}")
        return 0
    if argv[:1] == ["--serve"]:
        command = argv[2:] if argv[1:2] == ["--"] else argv[1:]
        try:
            return serve(command)
        except _Child as child:
            _FORKED.append(1)
            if child.role in RUNNERS:
                status = _run_role(child.role, child.argv)
                _FORKED.append(status)
                return status
            _run_kernel(child.argv)
            _FORKED.append(0)
            return 0
    if argv[:1] == ["--fork"]:
        role, rest = (argv[1], argv[2:]) if len(argv) > 1 else (None, [])
        if role not in RUNNERS:
            print(f"--fork ROLE [--] ARGS: ROLE must be one of {sorted(RUNNERS)}, not {role!r}", file=sys.stderr)
            return 2
        rest = rest[1:] if rest[:1] == ["--"] else rest
        status = forked(role, rest)
        return _run_role(role, rest) if status is None else status
    status = forked("kernel", argv)
    if status is not None:
        return status
    _run_kernel(argv)
    return 0


def _run_role(role: str, argv: list[str]) -> int:
    # RUNNERS[role].main(argv) as ``python -m`` would run it: the working folder first on
    # sys.path, the exit status of a SystemExit returned.
    import importlib

    if role != "run":
        sys.path.insert(0, os.getcwd())
        sys.argv = [RUNNERS[role], *argv]
    try:
        status = importlib.import_module(RUNNERS[role]).main(argv)
    except SystemExit as done:
        status = done.code
    if status is None:
        return 0
    if not isinstance(status, int):
        print(status, file=sys.stderr)
        return 1
    return int(status)


if __name__ == "__main__":
    # As ipykernel_launcher: the working folder off sys.path (IPython puts it back for the user).
    if sys.path and (sys.path[0] == "" or Path(sys.path[0]) == Path.cwd()):
        del sys.path[0]
    sys.exit(main())
