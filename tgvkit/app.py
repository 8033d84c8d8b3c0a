"""The served app: the explorers of :mod:`tgvkit.widgets` on one web page, served by Voila.

``python -m tgvkit app [--port N]`` (or :func:`serve`) writes a notebook
(:func:`notebook`) into a temporary folder, with a heading and one
``explorer.widget()`` cell for each explorer that ``tgvkit.widgets.__all__``
lists, and runs Voila on it as a child process, bound to 127.0.0.1. Voila
shows the notebook's markdown and outputs (not its code), one kernel per page
opened; the kernels are preheated (Voila's ``preheat_kernel``, a pool of one):
a kernel starts with the server and runs the cells (the imports, the
explorers' first draws and their ground tables) before a page asks for it, and
after a page has taken it the next one starts :data:`REFILL_DELAY` seconds
later. A page opened while its kernel is still running the cells gets what is
drawn so far and the rest as it comes. The address is printed once the server answers;
Ctrl-C (SIGINT, and SIGTERM or SIGHUP alike) stops Voila, which shuts its
kernels down, removes the folder and returns.

The kernels draw with matplotlib's inline backend whatever ``MPLBACKEND``
says (the batch commands and CI set ``Agg``, which would leave the figures
out of the page).
"""

from __future__ import annotations

import contextlib
import importlib.util
import inspect
import os
import re
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

__all__ = ["serve", "notebook", "explorers", "DEFAULT_PORT"]

DEFAULT_PORT = 8866  # Voila's own default
HOST = "127.0.0.1"
_NOTEBOOK_NAME = "tgvkit.ipynb"  # Voila names the page after the notebook
_INLINE_BACKEND = "module://matplotlib_inline.backend_inline"
#: seconds after a page takes the preheated kernel before the next one starts running the cells: the new page's
#: first slider moves do not share the 2 cores with it
REFILL_DELAY = 30.0


def explorers() -> list:
    """The explorer classes of :mod:`tgvkit.widgets`: those in its ``__all__`` that have a ``widget`` method."""
    from . import widgets

    found = []
    for name in widgets.__all__:
        obj = getattr(widgets, name)
        if inspect.isclass(obj) and callable(getattr(obj, "widget", None)):
            found.append(obj)
    return found


def _title(cls) -> str:
    """``TrackExplorer`` -> ``Track explorer``."""
    words = re.findall(r"[A-Z][a-z0-9]*|[a-z0-9]+", cls.__name__)
    return " ".join([words[0]] + [w.lower() for w in words[1:]]) if words else cls.__name__


def _summary(cls) -> str:
    """The first paragraph of the class docstring, on one line."""
    doc = inspect.getdoc(cls) or ""
    return " ".join(doc.split("\n\n")[0].split())


def notebook():
    """The notebook the app serves (an ``nbformat`` v4 notebook): a heading and a ``widget()`` cell per explorer."""
    import nbformat
    from nbformat import v4

    cells = [
        v4.new_markdown_cell(
            "# tgvkit explorers\n\n"
            "Each figure is redrawn when a slider is released (or a choice is made in a list). The first draw of "
            "an explorer builds what its later updates share, such as a ground table, so the page takes some "
            "seconds to fill."
        )
    ]
    cells.append(v4.new_code_cell("import tgvkit as tg\nimport tgvkit.widgets"))
    for cls in explorers():
        cells.append(v4.new_markdown_cell(f"## {_title(cls)}\n\n{_summary(cls)}"))
        cells.append(v4.new_code_cell(f"tg.widgets.{cls.__name__}().widget()"))
    nb = v4.new_notebook(cells=cells)
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nbformat.validate(nb)
    return nb


def _port_free(port: int) -> bool:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        try:
            s.bind((HOST, port))
        except OSError:
            return False
    return True


def _choose_port(port: int | None) -> int:
    """``port`` if given and free; else the first free port from :data:`DEFAULT_PORT` on."""
    if port is not None:
        port = int(port)
        if not 1 <= port <= 65535:
            raise ValueError(f"port must lie in 1 ... 65535; got {port}")
        if not _port_free(port):
            raise OSError(f"port {port} on {HOST} is in use; give another with --port")
        return port
    for candidate in range(DEFAULT_PORT, DEFAULT_PORT + 50):
        if _port_free(candidate):
            return candidate
    raise OSError(f"no free port in {DEFAULT_PORT} ... {DEFAULT_PORT + 49} on {HOST}; give one with --port")


def _answers(port: int) -> bool:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.settimeout(0.5)
        return s.connect_ex((HOST, port)) == 0


def _stop(proc: subprocess.Popen, timeout: float = 20.0):
    """SIGTERM, on which Voila shuts its kernels down and exits; SIGKILL to its process group if it does not."""
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout)
        except subprocess.TimeoutExpired:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()


def _interrupt(signum, frame):
    raise KeyboardInterrupt


@contextlib.contextmanager
def _signals(handler, names=("SIGINT", "SIGTERM", "SIGHUP")):
    """Handle these signals with ``handler`` inside (where this thread may: the main thread only).

    Set, not inherited: a shell starting the app in the background hands it SIGINT ignored, and SIGTERM's
    default would end this process with Voila, in its own session, still running.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {}
    for name in names:
        if hasattr(signal, name):
            number = getattr(signal, name)
            previous[number] = signal.signal(number, handler)
    try:
        yield
    finally:
        for number, old in previous.items():
            signal.signal(number, old)


def serve(port: int | None = None, open_browser: bool = False, *, startup_timeout: float = 120.0) -> int:
    """Serve the explorers with Voila on ``http://127.0.0.1:<port>/`` until Ctrl-C; returns 0 then.

    Parameters
    ----------
    port : int, optional
        Default: the first free port from 8866 on.
    open_browser : bool
        Open the page in the default web browser once the server answers.
    startup_timeout : float
        Seconds to wait for the server to answer [s].

    Raises
    ------
    ValueError
        A port outside 1 ... 65535.
    OSError
        The port is in use (or no free port near 8866).
    ModuleNotFoundError
        Voila is not installed.
    RuntimeError
        Voila exited, or did not answer within ``startup_timeout``.
    """
    if importlib.util.find_spec("voila") is None:  # found, not imported: it runs in the child
        raise ModuleNotFoundError("tgvkit app needs voila: python -m pip install voila")
    import nbformat

    port = _choose_port(port)
    url = f"http://{HOST}:{port}/"
    with tempfile.TemporaryDirectory(prefix="tgvkit-app-") as folder:
        path = Path(folder) / _NOTEBOOK_NAME
        nbformat.write(notebook(), str(path))
        # allow_errors: an explorer that fails shows its traceback and the others still run
        command = [
            sys.executable,
            "-m",
            "tgvkit._jupyter",
            str(path),
            f"--port={port}",
            f"--Voila.ip={HOST}",
            "--Voila.port_retries=0",
            "--no-browser",
            "--show_tracebacks=True",
            "--VoilaExecutor.allow_errors=True",
            "--Voila.log_level=WARN",
            # a page gets a kernel that has already run the cells (imports, the explorers' first draws, the
            # ground tables), started with the server and refilled after each page; a page opened before it is
            # done gets what it has drawn so far and the rest as it comes, as without preheating
            "--preheat_kernel=True",
            "--pool_size=1",
            f"--VoilaKernelManager.fill_delay={REFILL_DELAY:g}",
        ]
        env = dict(os.environ, MPLBACKEND=_INLINE_BACKEND)
        proc = None
        with _signals(_interrupt):
            try:
                # its own session: a Ctrl-C in the terminal reaches this process only, which then stops Voila
                proc = subprocess.Popen(command, cwd=folder, env=env, stdin=subprocess.DEVNULL, start_new_session=True)
                deadline = time.monotonic() + startup_timeout
                while not _answers(port):
                    if proc.poll() is not None:
                        raise RuntimeError(f"voila exited with status {proc.returncode} before serving {url}")
                    if time.monotonic() > deadline:
                        raise RuntimeError(f"voila did not answer on {url} within {startup_timeout:g} s")
                    time.sleep(0.2)
                print(f"tgvkit app: {url}", flush=True)
                print("(Ctrl-C stops it)", flush=True)
                if open_browser:
                    import webbrowser

                    webbrowser.open(url)
                status = proc.wait()
                raise RuntimeError(f"voila exited with status {status}")
            except KeyboardInterrupt:  # Ctrl-C (or SIGTERM, SIGHUP): the way to stop the app, not an error
                pass
            finally:
                with _signals(signal.SIG_IGN):  # a second Ctrl-C must not leave Voila or its kernels running
                    if proc is not None:
                        _stop(proc)
    print("tgvkit app: stopped", flush=True)
    return 0
