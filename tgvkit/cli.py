"""Command line: ``python -m tgvkit reproduce [--fast] [--out DIR]`` runs every notebook through papermill;
``python -m tgvkit sweep NOTEBOOK --param NAME=v1,v2 ... [--out DIR] [--scheduler ADDRESS] [--jobs N]`` runs one
notebook over a grid of its parameters (:func:`tgvkit.sweep.notebook`); ``python -m tgvkit app [--port N]``
serves the explorers with Voila (:func:`tgvkit.app.serve`).

Each notebook runs with its ``parameters`` cell set to ``fast`` and to an
``out_path`` inside ``DIR/<notebook name>/`` (the file name of the
notebook's own default), so the executed notebook, its figures (PNG), results
(netCDF) and tables (CSV) land together. ``DIR`` is made absolute first: the
kernels run inside ``DIR/<notebook name>/``, where a relative path would
point elsewhere. A notebook that fails (an error in a cell, or a file that is
not a notebook) is reported with its error, its traceback goes to
``DIR/<notebook name>/error.txt``, and the others still run; ``DIR/index.md``
lists what was written. ``--jobs N`` notebooks run at once (default: the
cores), each in its own kernel, the cores shared out between the kernels
(``NUMBA_NUM_THREADS``, unless set); the report keeps the notebooks' order.

Exit status: 0 when every notebook ran; 1 when one failed (a one-line summary
on stderr) or the command itself failed; 2 for a usage error (a bad option,
no notebooks, an unknown ``--only``, an ``--out`` that cannot be written),
found before anything runs. Errors are one line on stderr; ``--debug`` adds
the Python tracebacks.

The notebooks leave the backend to Jupyter, where figures show inline. The
kernels this command starts get matplotlib's inline backend through the
environment (``MPLBACKEND=module://matplotlib_inline.backend_inline``, over an
``MPLBACKEND=Agg`` of the shell), so the executed notebooks hold their
figures as PNG outputs; the notebooks write the figure files as well. Their
progress bars are off (``TQDM_DISABLE=1``, and ``TQDM_DELAY``: see
:func:`_environment`): a notebook saves a bar as it stood when drawn, 0 %.
"""

from __future__ import annotations

import argparse
import ast
import contextlib
import os
import re
import sys
import time
import traceback
from pathlib import Path

from ._files import unwritable
from ._jupyter import BATCH_ENVIRONMENT, sliced_replies

__all__ = ["main", "reproduce", "notebook_folder", "UsageError"]

PROG = "python -m tgvkit"


class UsageError(ValueError):
    """A bad argument to :func:`reproduce` (the notebooks folder, ``only``, ``out``), found before anything runs."""


def notebook_folder() -> Path:
    """The notebooks: shipped in the package (a wheel) or in the repository (a checkout)."""
    here = Path(__file__).resolve().parent
    for candidate in (here / "notebooks", here.parent / "notebooks"):
        if candidate.is_dir() and any(candidate.glob("*.ipynb")):
            return candidate
    raise FileNotFoundError("no notebooks found next to the package or in the repository")


def _default_out_name(path: Path, params=None) -> str | None:
    import papermill

    params = papermill.inspect_notebook(str(path)) if params is None else params
    if "out_path" not in params:
        return None
    try:
        return Path(ast.literal_eval(params["out_path"]["default"])).name
    except (ValueError, SyntaxError):
        return None


@contextlib.contextmanager
def _environment(**variables):
    """Set environment variables for the kernels started inside (they inherit os.environ), then restore it.

    Without arguments, those of a batch run's kernels: figures inline, so that
    the executed notebook holds them (the ``MPLBACKEND`` of the shell, often
    ``Agg``, is overridden), and no progress bars. ``TQDM_DISABLE=1`` turns
    off tqdm's console bars; its notebook bars ignore it (tqdm 4.70.1's
    ``tqdm.notebook`` passes ``disable`` itself, which outranks the
    environment), so ``TQDM_DELAY`` is set as well: a bar would first show
    after 1e9 s, that is never in a run, and the computation is unchanged.
    """
    variables = variables or BATCH_ENVIRONMENT
    saved = {name: os.environ.get(name) for name in variables}
    os.environ.update(variables)
    try:
        yield
    finally:
        for name, value in saved.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value


def _resolve(path) -> Path:
    return Path(path).expanduser().resolve()


def _notebooks(notebooks, only) -> list[Path]:
    """The notebooks to run, or a :class:`UsageError` saying why there are none."""
    if notebooks is None:
        try:
            folder = notebook_folder()
        except FileNotFoundError as exc:
            raise UsageError(f"{exc}; give the folder with --notebooks") from exc
    else:
        folder = _resolve(notebooks)
        if not folder.exists():
            raise UsageError(f"notebooks folder {str(folder)!r} does not exist")
        if not folder.is_dir():
            raise UsageError(f"notebooks folder {str(folder)!r} is a file, not a folder")
    paths = sorted(p for p in folder.glob("*.ipynb") if p.is_file())
    if not paths:
        raise UsageError(f"no notebooks (*.ipynb) in {str(folder)!r}")
    if isinstance(only, str):
        only = [only]
    if only:
        unknown = [o for o in only if not any(p.stem.startswith(o) for p in paths)]
        if unknown:
            raise UsageError(
                f"only {unknown!r}: no notebook in {str(folder)!r} starts with "
                f"{'this' if len(unknown) == 1 else 'these'}; the notebooks are " + ", ".join(p.stem for p in paths)
            )
        paths = [p for p in paths if any(p.stem.startswith(o) for o in only)]
    return paths


def _out_folder(out, what: str = "out folder") -> Path:
    """``out`` as an absolute folder, made and checked writable, or a :class:`UsageError` naming it ``what``."""
    out = _resolve(out)
    if out.exists() and not out.is_dir():
        raise UsageError(f"{what} {str(out)!r} is an existing file, not a folder")
    exc = unwritable(out)
    if exc is not None:
        raise UsageError(
            f"{what} {str(out)!r} cannot be written: {exc.strerror or exc}; give a folder you can write to"
        ) from exc
    return out


def reproduce(
    out: Path,
    *,
    fast: bool = False,
    notebooks: Path | None = None,
    only=None,
    kernel="python3",
    checks: str | None = None,
    jobs: int | None = None,
) -> list:
    """Run the notebooks; returns one dict per notebook (name, status, seconds, files, error, traceback).

    ``jobs``: notebooks run at once (default: the cores, at most the notebooks), each in its own kernel; the
    report keeps the notebooks' order. A notebook's kernel spends much of its time in Python, plotting and
    starting up, so two kernels on two cores finish sooner than one after the other.

    ``checks`` (``"report"`` or ``"strict"``) goes to the notebooks that take a ``checks`` parameter
    (:class:`tgvkit.checks.Checks`): with ``"strict"`` a notebook whose checks do not all hold fails.

    ``out`` and ``notebooks`` may be relative (to the current folder). A
    notebook that fails, or a file that is not a notebook, gets status
    ``"failed"``, a one-line ``error`` and its ``traceback``; the others still
    run, and ``out/index.md`` lists them all. The kernels run with
    the inline backend (the executed notebooks hold their figures) and no progress bars (:func:`_environment`).

    Raises
    ------
    UsageError
        No notebooks in the folder (or no such folder), a prefix in ``only``
        that no notebook starts with, or an ``out`` that is a file or cannot
        be written; nothing has run.
    """
    from tqdm.auto import tqdm

    from .checks import MODES

    if checks is not None and checks not in MODES:
        raise UsageError(f"checks must be one of {', '.join(MODES)}; got {checks!r}")
    if jobs is not None and (not isinstance(jobs, int) or jobs < 1):
        raise UsageError(f"jobs must be a whole number, at least 1; got {jobs!r}")
    paths = _notebooks(notebooks, only)
    out = _out_folder(out)
    try:
        import papermill  # noqa: F401
    except ImportError as exc:
        raise ModuleNotFoundError("reproduce needs papermill: pip install 'tgvkit[notebooks]'") from exc
    cores = os.cpu_count() or 1
    jobs = min(cores if jobs is None else jobs, len(paths))
    variables = dict(BATCH_ENVIRONMENT)
    if jobs > 1 and "NUMBA_NUM_THREADS" not in os.environ:
        # the cores shared out between the kernels running at once (as tgvkit.sweep does for its workers)
        variables["NUMBA_NUM_THREADS"] = str(max(1, cores // jobs))

    # disable=None: a progress bar on a terminal, none in a log
    bar = tqdm(total=len(paths), desc="notebooks", unit="notebook", disable=None)
    # the kernels' environment set once around them all: each _run sets the same values again and restores
    # them on leaving, so a notebook that ends leaves the others' kernels' environment as it was
    with _environment(**variables), bar:
        if jobs == 1:
            report = []
            for path in paths:
                report.append(_run(path, out, fast=fast, kernel=kernel, checks=checks))
                bar.update(1)
        else:
            import multiprocessing
            from concurrent.futures import ProcessPoolExecutor

            # processes, not threads: papermill runs a notebook inside os.chdir(its folder), which is the
            # process's; spawned, they inherit the environment set here
            context = multiprocessing.get_context("spawn")
            with ProcessPoolExecutor(max_workers=jobs, mp_context=context) as pool:
                futures = [pool.submit(_run, path, out, fast=fast, kernel=kernel, checks=checks) for path in paths]
                for future in futures:
                    future.add_done_callback(lambda _: bar.update(1))
                report = [future.result() for future in futures]
    _write_index(out, report, fast)
    return report


def _run(path: Path, out: Path, *, fast: bool, kernel: str, checks: str | None = None) -> dict:
    """Run one notebook into ``out/<stem>/``; every failure is recorded in the entry, none raised."""
    import papermill

    target = out / path.stem
    entry = {"name": path.name, "status": "ok", "error": "", "traceback": ""}
    t0 = time.perf_counter()
    stage = "cannot read the notebook"
    try:
        target.mkdir(parents=True, exist_ok=True)
        known = papermill.inspect_notebook(str(path))
        params = {"fast": bool(fast)}
        if checks is not None and "checks" in known:
            params["checks"] = checks
        name = _default_out_name(path, known)
        if name is not None:
            params["out_path"] = str(target / name)
        stage = ""
        # papermill starts each kernel as a subprocess, which inherits this process's environment
        sliced_replies()  # (a notebook with Output widgets could otherwise wait forever: see tgvkit._jupyter)
        with _environment():
            papermill.execute_notebook(
                str(path),
                str(target / path.name),
                parameters=params,
                kernel_name=kernel,
                progress_bar=False,
                cwd=str(target),
            )
    except Exception as exc:  # a failing notebook must not stop the others
        entry["status"] = "failed"
        entry["error"] = f"{stage}: {_summary(exc)}" if stage else _summary(exc)
        entry["traceback"] = "".join(traceback.format_exception(exc))
        with contextlib.suppress(OSError):
            (target / "error.txt").write_text(entry["traceback"])
    entry["seconds"] = time.perf_counter() - t0
    entry["files"] = sorted(str(p.relative_to(out)) for p in target.rglob("*") if p.is_file())
    return entry


_ANSI = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")


def _summary(exc: BaseException, limit: int = 300) -> str:
    """One line: the exception's type and message (for an error in a notebook's cell, that cell's)."""
    if hasattr(exc, "ename") and hasattr(exc, "evalue"):  # papermill.PapermillExecutionError
        text = f"{exc.ename}: {exc.evalue}" if exc.evalue else str(exc.ename)
        where = f" (cell [{exc.exec_count}])" if getattr(exc, "exec_count", None) is not None else ""
    else:
        message = str(exc)
        text = f"{type(exc).__name__}: {message}" if message.strip() else type(exc).__name__
        where = ""
    line = " ".join(part.strip() for part in _ANSI.sub("", text).splitlines() if part.strip())
    if len(line) > limit:
        line = line[: limit - 3] + "..."
    return line + where


def _write_index(out: Path, report: list, fast: bool):
    lines = [f"# tgvkit reproduce{' --fast' if fast else ''}", ""]
    for entry in report:
        lines.append(f"## {entry['name']}: {entry['status']} ({entry['seconds']:.0f} s)")
        if entry["error"]:
            lines.append(f"error: {entry['error']}")
        lines += [f"- {f}" for f in entry["files"]] + [""]
    (out / "index.md").write_text("\n".join(lines))


class _Parser(argparse.ArgumentParser):
    """Usage errors in one line on stderr (not the usage block), exit status 2."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def _parser() -> _Parser:
    # --debug before or after the command; SUPPRESS so the subcommand's default does not reset the other
    debug = argparse.ArgumentParser(add_help=False)
    debug.add_argument(
        "--debug", action="store_true", default=argparse.SUPPRESS, help="show Python tracebacks of errors"
    )
    parser = _Parser(prog=PROG, description="tgvkit: train-induced ground vibration", parents=[debug])
    sub = parser.add_subparsers(dest="command", required=True)
    rep = sub.add_parser(
        "reproduce", parents=[debug], help="run every notebook through papermill and collect what they write"
    )
    rep.add_argument("--fast", action="store_true", help="the notebooks' fast settings (smaller grids)")
    rep.add_argument("--out", default="reproduced", help="output folder (default: ./reproduced)")
    rep.add_argument("--only", nargs="*", help="run only the notebooks whose names start with these")
    rep.add_argument("--notebooks", help="folder of notebooks (default: the project's)")
    rep.add_argument("--jobs", type=int, help="notebooks run at once, one kernel each (default: the cores)")
    rep.add_argument(
        "--checks",
        choices=("report", "strict"),
        help="the notebooks' checks against their sources: report them (the notebooks' default) or "
        "fail a notebook where one that applies does not hold (strict)",
    )
    swp = sub.add_parser(
        "sweep", parents=[debug], help="run one notebook through papermill over a grid of its parameters"
    )
    swp.add_argument("notebook", help="the notebook (.ipynb)")
    swp.add_argument(
        "--param",
        action="append",
        default=[],
        metavar="NAME=v1,v2,...",
        help="a parameter and its values (repeat for a grid); values are Python literals, true/false, or strings",
    )
    swp.add_argument("--out", default="sweep", help="output folder (default: ./sweep)")
    swp.add_argument("--scheduler", help="a dask.distributed scheduler address: run the cases on that cluster")
    swp.add_argument("--jobs", type=int, help="notebooks run at once on this machine (default: the cores)")
    swp.add_argument(
        "--fresh",
        action="store_true",
        help="compute every case again, replacing the case files in --out (by default the cases of "
        "this notebook's code are reused and a folder holding only other work's is refused)",
    )
    app = sub.add_parser("app", parents=[debug], help="serve the interactive explorers with Voila (Ctrl-C stops it)")
    app.add_argument("--port", type=int, help="local port (default: the first free one from 8866)")
    return parser


def main(argv=None) -> int:
    """``python -m tgvkit``; returns the exit status (0 ok, 1 a notebook or the command failed, 2 usage)."""
    args = _parser().parse_args(argv)  # a usage error exits here with status 2
    debug = getattr(args, "debug", False)
    prog = f"{PROG} {args.command}"
    try:
        if args.command == "sweep":
            return _sweep_command(args, prog)
        if args.command == "app":
            from . import app

            if args.port is not None and not 1 <= args.port <= 65535:
                raise UsageError(f"--port must lie in 1 ... 65535; got {args.port}")
            return app.serve(port=args.port)
        return _reproduce_command(args, prog, debug)
    except UsageError as exc:
        if debug:
            traceback.print_exc()
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # not a notebook's failure (those are in the report): the command's own
        if debug:
            traceback.print_exc()
        print(f"{prog}: error: {_summary(exc)}" + ("" if debug else " (--debug for the traceback)"), file=sys.stderr)
        return 1


def _reproduce_command(args, prog: str, debug: bool) -> int:
    if args.jobs is not None and args.jobs < 1:
        raise UsageError(f"--jobs must be at least 1; got {args.jobs}")
    t0 = time.perf_counter()
    report = reproduce(
        args.out, fast=args.fast, notebooks=args.notebooks, only=args.only, checks=args.checks, jobs=args.jobs
    )
    wall = time.perf_counter() - t0
    index = _resolve(args.out) / "index.md"
    width = max(len(e["name"]) for e in report)
    for e in report:
        print(
            f"{e['name']:{width}s}  {e['status']:6s}  {e['seconds']:6.1f} s  {len(e['files'])} files"
            + (f"  {e['error']}" if e["error"] else "")
        )
    print(f"{len(report)} notebook{'s' if len(report) != 1 else ''} in {wall:.1f} s (wall clock)")
    print(f"index: {index}")
    failed = [e for e in report if e["status"] != "ok"]
    if not failed:
        return 0
    if debug:
        for e in failed:
            print(f"--- {e['name']}\n{e['traceback']}", file=sys.stderr)
    names = ", ".join(e["name"] for e in failed)
    print(
        f"{prog}: {len(failed)} of {len(report)} notebooks failed ({names}); "
        f"tracebacks in {index.parent}/<notebook>/error.txt, summary in {index}",
        file=sys.stderr,
    )
    return 1


def _sweep_command(args, prog: str) -> int:
    import warnings

    from . import sweep

    if not args.param:
        raise UsageError("give at least one --param NAME=v1,v2,...")
    grid, given = {}, {}
    for item in args.param:
        name, sep, values = item.partition("=")
        name = name.strip()
        if not sep or not name.isidentifier():
            raise UsageError(f"--param must read NAME=v1,v2,...; got {item!r}")
        if name in given:
            raise UsageError(
                f"--param {name} is given twice ({given[name]!r} and {item!r}); give each parameter "
                f"once, with all its values: --param {name}=v1,v2,..."
            )
        given[name] = item
        try:
            grid[name] = sweep.parse_values(values)
        except ValueError as exc:
            raise UsageError(f"--param {item!r}: {exc}") from None
    if args.jobs is not None and args.jobs < 1:
        raise UsageError(f"--jobs must be >= 1; got {args.jobs}")
    notebook = _resolve(args.notebook)
    if not notebook.exists():
        raise UsageError(f"no notebook {args.notebook}")
    if not notebook.is_file() or notebook.suffix != ".ipynb":
        raise UsageError(
            f"NOTEBOOK {args.notebook} is {'a folder' if notebook.is_dir() else 'not a notebook'}: "
            "sweep runs a Jupyter notebook (.ipynb) whose parameters cell takes the --param names"
        )
    out = _out_folder(args.out, "--out")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sweep.SweepWarning)  # the failures are reported below
        try:
            ds = sweep.notebook(notebook, grid, out=out, client=args.scheduler, processes=args.jobs, fresh=args.fresh)
        except sweep.SweepStale as exc:
            raise UsageError(str(exc).replace("fresh=True (the command line: --fresh)", "--fresh")) from None
        except ValueError as exc:
            if "has no parameter" in str(exc) or "cannot be read as a Jupyter notebook" in str(exc):
                raise UsageError(str(exc)) from None
            raise
    n = int(ds["failed"].size)
    failed = int(ds["failed"].sum())
    computed, reused = ds.attrs["sweep_cases_computed"], ds.attrs["sweep_cases_reused"]
    replaced = ds.attrs.get("sweep_cases_replaced", 0)
    if replaced:
        print(
            f"{prog}: {replaced} case file{'s' if replaced > 1 else ''} in {out / 'cases'} "
            f"{'were' if replaced > 1 else 'was'} made by other work (another notebook, this one before an edit, "
            "or not by a sweep): computed again",
            file=sys.stderr,
        )
    if computed == 0:
        print(
            f"all {n} cases were finished earlier; nothing to compute; rebuilt {out / 'sweep.nc'} and "
            f"{out / 'sweep.csv'} from {out / 'cases'}"
        )
    else:
        earlier = f" ({computed} computed now, {reused} finished earlier)" if reused else ""
        print(f"{n - failed} of {n} cases ran{earlier}; combined results {out / 'sweep.nc'}, table {out / 'sweep.csv'}")
    if failed:
        for message in sorted({str(m) for m in ds["error"].values.ravel() if m}):
            print(f"  failed: {message}", file=sys.stderr)
        print(f"{prog}: {failed} of {n} cases failed (their errors are in {out / 'sweep.csv'})", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
