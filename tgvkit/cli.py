"""Command line: ``python -m tgvkit reproduce [--fast] [--out DIR]`` runs every notebook through papermill.

Each notebook runs with its ``parameters`` cell set to ``fast`` and to an
``out_path`` inside ``DIR/<notebook name>/`` (the file name of the
notebook's own default), so the executed notebook, its figures (PNG), results
(netCDF) and tables (CSV) land together. A notebook that fails is reported
with its error and the others still run; ``DIR/index.md`` lists what was
written. The exit status is 1 if any notebook failed.

The kernels it starts draw with matplotlib's ``Agg`` backend (``MPLBACKEND=Agg``):
the figures go to files, and the notebooks themselves leave the backend to
Jupyter, where they show inline.
"""

from __future__ import annotations

import argparse
import ast
import contextlib
import os
import sys
import time
import traceback
from pathlib import Path

__all__ = ["main", "reproduce", "notebook_folder"]


def notebook_folder() -> Path:
    """The notebooks: shipped in the package (a wheel) or in the repository (a checkout)."""
    here = Path(__file__).resolve().parent
    for candidate in (here / "notebooks", here.parent / "notebooks"):
        if candidate.is_dir() and any(candidate.glob("*.ipynb")):
            return candidate
    raise FileNotFoundError("no notebooks found next to the package or in the repository")


def _default_out_name(path: Path) -> str | None:
    import papermill

    params = papermill.inspect_notebook(str(path))
    if "out_path" not in params:
        return None
    try:
        return Path(ast.literal_eval(params["out_path"]["default"])).name
    except (ValueError, SyntaxError):
        return None


@contextlib.contextmanager
def _environment(**variables):
    """Set environment variables for the kernels started inside (they inherit os.environ), then restore it."""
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


def reproduce(out: Path, *, fast: bool = False, notebooks: Path | None = None, only=None, kernel="python3") -> list:
    """Run the notebooks; returns one dict per notebook (name, status, seconds, files, error).

    The kernels run with ``MPLBACKEND=Agg`` (figures to files, none displayed).
    """
    import papermill
    from tqdm.auto import tqdm

    folder = Path(notebooks) if notebooks is not None else notebook_folder()
    paths = sorted(folder.glob("*.ipynb"))
    if only:
        paths = [p for p in paths if any(p.stem.startswith(o) for o in only)]
        if not paths:
            raise ValueError(f"no notebook in {folder} starts with {only!r}")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    report = []
    for path in tqdm(paths, desc="notebooks", unit="notebook"):
        target = out / path.stem
        target.mkdir(parents=True, exist_ok=True)
        params = {"fast": bool(fast)}
        name = _default_out_name(path)
        if name is not None:
            params["out_path"] = str(target / name)
        t0 = time.perf_counter()
        entry = {"name": path.name, "status": "ok", "error": ""}
        try:
            # papermill starts each kernel as a subprocess, which inherits this process's environment
            with _environment(MPLBACKEND="Agg"):
                papermill.execute_notebook(str(path), str(target / path.name), parameters=params,
                                           kernel_name=kernel, progress_bar=False, cwd=str(target))
        except Exception as exc:  # a failing notebook must not stop the others
            entry["status"] = "failed"
            entry["error"] = f"{type(exc).__name__}: {str(exc).strip().splitlines()[-1] if str(exc).strip() else ''}"
            (target / "error.txt").write_text("".join(traceback.format_exception(exc)))
        entry["seconds"] = time.perf_counter() - t0
        entry["files"] = sorted(str(p.relative_to(out)) for p in target.rglob("*") if p.is_file())
        report.append(entry)
    _write_index(out, report, fast)
    return report


def _write_index(out: Path, report: list, fast: bool):
    lines = [f"# tgvkit reproduce{' --fast' if fast else ''}", ""]
    for entry in report:
        lines.append(f"## {entry['name']}: {entry['status']} ({entry['seconds']:.0f} s)")
        if entry["error"]:
            lines.append(f"error: {entry['error']}")
        lines += [f"- {f}" for f in entry["files"]] + [""]
    (out / "index.md").write_text("\n".join(lines))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m tgvkit", description="tgvkit: train-induced ground vibration")
    sub = parser.add_subparsers(dest="command", required=True)
    rep = sub.add_parser("reproduce", help="run every notebook through papermill and collect what they write")
    rep.add_argument("--fast", action="store_true", help="the notebooks' fast settings (smaller grids)")
    rep.add_argument("--out", default="reproduced", help="output folder (default: ./reproduced)")
    rep.add_argument("--only", nargs="*", help="run only the notebooks whose names start with these")
    rep.add_argument("--notebooks", help="folder of notebooks (default: the project's)")
    args = parser.parse_args(argv)
    report = reproduce(Path(args.out), fast=args.fast, notebooks=args.notebooks, only=args.only)
    width = max(len(e["name"]) for e in report)
    for e in report:
        print(f"{e['name']:{width}s}  {e['status']:6s}  {e['seconds']:6.1f} s  {len(e['files'])} files"
              + (f"  {e['error']}" if e["error"] else ""))
    print(f"index: {Path(args.out) / 'index.md'}")
    return 1 if any(e["status"] != "ok" for e in report) else 0


if __name__ == "__main__":
    sys.exit(main())
