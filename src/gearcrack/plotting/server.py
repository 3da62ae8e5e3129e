"""The figure job: draw one figure, in a forked child of a warm process when it can.

A figure job used to spend most of its time starting Python and importing numpy, xarray and
matplotlib; drawing takes a fraction of that.  The workflow's figure rule runs

    python -m gearcrack.plotting.server FIGURE OUTPUT LOG NAME=PATH ...

which hands the job to a *server* that has imported those libraries once and forks a child per
figure.  The child is a fresh copy of the warm process: it takes the job's working directory and
environment, resets matplotlib's style to the project's (:data:`gearcrack.plotting.STYLE`),
imports the figure's module and every module of ours it needs anew (the server imports none of
them but ``gearcrack.plotting`` itself, whose source is part of the server's key), draws with
:func:`render`, writes the PNG and the job's log, and exits with the job's status, which the
job's process passes on to Snakemake.  The PNG is the one the job would draw in its own
process: the same code draws it either way.

The server is private to the user (a socket in a directory only the user can enter, the peer's
uid checked), one per interpreter, copy of this module and working directory, started by the
first job that finds none (a lock makes that race-free), and it exits after
:data:`IDLE_SECONDS` without a job.  Where it cannot work -- no ``fork`` or UNIX sockets,
inside a SLURM job (whose processes end with the job), ``GEARCRACK_FIGURE_SERVER=0`` -- or
when anything about it fails, the job draws the figure in its own process.

A figure job's benchmark file (``results/{study}/benchmarks/figure/``) measures the job's
process: its wall-clock time is the job's, its memory and CPU time are the client's.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import socket
import struct
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

IDLE_SECONDS = 30.0
"""The server exits when no job came for this long."""

_START_TIMEOUT = 20.0  # s to wait for a new server to accept, then draw in-process
_WARM_MODULES = (
    "numpy",
    "xarray",
    "netCDF4",
    "matplotlib.pyplot",
    "matplotlib.backends.backend_agg",
)


def render(figure: str, inputs: dict[str, str], output: str) -> None:
    """Draw ``gearcrack.plotting.<figure>`` from the NetCDF files ``inputs`` into ``output``.

    ``inputs`` maps the names of ``make_figure``'s datasets to files.  They are opened lazily:
    xarray reads a variable (or just the slice selected) when the figure first uses it, e.g. not
    the noisy indicator values in ``noise.nc`` for the figures that draw only its summaries.
    """
    import importlib  # noqa: PLC0415 (the job's process stays light until it draws)

    import xarray as xr  # noqa: PLC0415

    from gearcrack import io  # noqa: PLC0415

    module = importlib.import_module(f"gearcrack.plotting.{figure}")
    with contextlib.ExitStack() as files:
        datasets = {
            name: files.enter_context(xr.open_dataset(path, engine="netcdf4"))
            for name, path in inputs.items()
        }
        io.save_figure(module.make_figure(**datasets), output)


def main(argv: list[str]) -> int:
    """The figure job ``FIGURE OUTPUT LOG NAME=PATH ...``; returns its exit status."""
    if argv[:1] == ["--serve"]:
        _serve(Path(argv[1]))
        return 0
    figure, output, log, *pairs = argv
    request = {
        "figure": figure,
        "inputs": dict(pair.split("=", 1) for pair in pairs),
        "output": output,
        "log": log,
        "cwd": os.getcwd(),
        "environ": dict(os.environ),
    }
    status = _by_server(request) if server_allowed() else None
    return _in_process(request) if status is None else status


def _in_process(request: dict[str, Any]) -> int:
    """Draw the job's figure in this process, errors to the job's log; the job's status.

    A short-lived process: the cyclic garbage collector would scan the imports' ~200 000 objects
    again and again, and at exit over all of them, for garbage that never matters (``gc.freeze``
    spares the last scan); neither changes the PNG.
    """
    import gc  # noqa: PLC0415

    gc.disable()
    start = time.time()
    with open(request["log"], "w") as log, contextlib.redirect_stderr(log):
        logger = _job_logger(log, start)
        logger.info("%s from %s", request["figure"], ", ".join(sorted(request["inputs"].values())))
        try:
            render(request["figure"], request["inputs"], request["output"])
        except Exception:  # noqa: BLE001 (the job reports it through its log and status)
            import traceback  # noqa: PLC0415

            traceback.print_exc()
            return 1
        logger.info("wrote %s in %.2f s", request["output"], time.time() - start)
    gc.freeze()
    return 0


def _job_logger(stream, start: float):
    """The job's logger on its log ``stream``, in the rule logs' format.

    Times count from ``start``, the job's; Python warnings go to the log too.
    """
    import logging  # noqa: PLC0415

    from gearcrack import io  # noqa: PLC0415

    def since_start(record: logging.LogRecord) -> bool:
        record.relativeCreated = (record.created - start) * 1000
        return True

    handler = logging.StreamHandler(stream)
    handler.setFormatter(logging.Formatter(io.LOG_FORMAT))
    handler.addFilter(since_start)
    logging.basicConfig(level=logging.INFO, handlers=[handler], force=True)
    logging.captureWarnings(True)
    return logging.getLogger("figure")


def server_allowed() -> bool:
    """Whether a job may hand its figure to a server (see the module docstring)."""
    return (
        os.environ.get("GEARCRACK_FIGURE_SERVER", "1") != "0"
        and "SLURM_JOB_ID" not in os.environ
        and hasattr(os, "fork")
        and hasattr(socket, "AF_UNIX")
        and hasattr(socket, "SO_PEERCRED")
    )


def socket_path() -> Path:
    """The server's socket: one per user, interpreter, copy of this module and directory."""
    base = os.environ.get("XDG_RUNTIME_DIR") or "/tmp"  # noqa: S108 (a private subdirectory)
    directory = Path(base) / f"gearcrack-figures-{os.getuid()}"
    directory.mkdir(mode=0o700, exist_ok=True)
    status = directory.stat()
    if status.st_uid != os.getuid() or status.st_mode & 0o077:
        raise PermissionError(f"{directory} is not private to this user")
    # A server runs this module and the package's __init__ (the style): editing either starts
    # a new one.
    source = Path(__file__).read_bytes() + (Path(__file__).parent / "__init__.py").read_bytes()
    key = "\0".join([sys.executable, sys.version, __file__, os.getcwd()]).encode() + source
    return directory / f"{hashlib.sha256(key).hexdigest()[:16]}.sock"


def _by_server(request: dict[str, Any]) -> int | None:
    """The job's status from a server, or None if no server took the job."""
    try:
        path = socket_path()
        connection = _connect(path) or _start_and_connect(path)
        if connection is None:
            return None
        with connection:
            connection.sendall(json.dumps(request).encode() + b"\n")
            reply = connection.makefile("rb").readline()
        return int(reply) if reply.strip() else None
    except (OSError, ValueError):
        return None


def _connect(path: Path) -> socket.socket | None:
    client = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    try:
        client.connect(str(path))
    except OSError:
        client.close()
        return None
    return client


def _start_and_connect(path: Path) -> socket.socket | None:
    """Start a server (one, however many jobs ask at once) and connect to it."""
    import fcntl  # noqa: PLC0415

    with open(path.with_suffix(".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        connection = _connect(path)
        if connection is not None:
            return connection
        with contextlib.suppress(FileNotFoundError):
            path.unlink()  # a socket left by a server that died
        subprocess.Popen(  # noqa: S603 (this interpreter running this module)
            [sys.executable, "-m", "gearcrack.plotting.server", "--serve", str(path)],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            start_new_session=True,
        )
        deadline = time.monotonic() + _START_TIMEOUT
        while time.monotonic() < deadline:
            connection = _connect(path)
            if connection is not None:
                return connection
            time.sleep(0.01)
    return None


def _serve(path: Path) -> None:
    """The server: import once, then fork a child per job; exit when idle."""
    import gc  # noqa: PLC0415
    import importlib  # noqa: PLC0415
    import select  # noqa: PLC0415

    os.environ["MPLBACKEND"] = "Agg"
    for name in _WARM_MODULES:
        importlib.import_module(name)
    gc.freeze()  # the children share the imports' pages instead of copying them on a scan
    listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    listener.bind(str(path))
    os.chmod(path, 0o600)
    listener.listen(64)
    children: set[int] = set()
    last = time.monotonic()
    while children or time.monotonic() - last < IDLE_SECONDS:
        ready, _, _ = select.select([listener], [], [], 1.0)
        children -= _finished(children)
        if not ready:
            continue
        connection, _ = listener.accept()
        last = time.monotonic()
        pid = os.fork()
        if pid == 0:
            listener.close()
            os._exit(_child(connection))
        children.add(pid)
        connection.close()
    with contextlib.suppress(FileNotFoundError):
        path.unlink()  # first: a job that comes now starts a new server
    listener.close()


def _finished(children: set[int]) -> set[int]:
    done = set()
    for pid in children:
        with contextlib.suppress(ChildProcessError):
            if os.waitpid(pid, os.WNOHANG)[0]:
                done.add(pid)
    return done


def _child(connection: socket.socket) -> int:
    """One job in a forked child: check the peer, take the job's place, draw, answer."""
    with connection:
        credentials = connection.getsockopt(
            socket.SOL_SOCKET, socket.SO_PEERCRED, struct.calcsize("3i")
        )
        if struct.unpack("3i", credentials)[1] != os.getuid():
            return 1
        request = json.loads(connection.makefile("rb").readline())
        os.chdir(request["cwd"])
        os.environ.clear()
        os.environ.update(request["environ"])
        import matplotlib  # noqa: PLC0415 (imported by the server already)

        from gearcrack import plotting  # noqa: PLC0415

        # The job's style, as a fresh process has it: matplotlib's defaults, then ours.
        matplotlib.rcdefaults()
        plotting.use_style()
        status = _in_process(request)
        connection.sendall(f"{status}\n".encode())
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
