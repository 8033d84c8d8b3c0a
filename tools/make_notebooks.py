"""Write every notebook from its jupytext source: ``notebooks/src/<name>.py`` -> ``notebooks/<name>.ipynb``.

The sources are in jupytext's percent format (``# %%`` code cells,
``# %% [markdown]`` markdown cells, ``# %% tags=["parameters"]`` for the cell
papermill sets). The notebooks are written without outputs (papermill fills
them), with a python3 kernelspec, cell tags as the only cell metadata and cell
ids from the cell's position, so the same source always gives the same file::

    python tools/make_notebooks.py           # write notebooks/*.ipynb from notebooks/src/*.py
    python tools/make_notebooks.py --check   # write nothing; exit 1 naming each notebook that differs
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import jupytext
import nbformat

NOTEBOOKS = Path(__file__).resolve().parent.parent / "notebooks"
KERNELSPEC = {"name": "python3", "display_name": "Python 3", "language": "python"}
_NEW_CELL = {
    "code": nbformat.v4.new_code_cell,
    "markdown": nbformat.v4.new_markdown_cell,
    "raw": nbformat.v4.new_raw_cell,
}


def sources(folder: Path = NOTEBOOKS) -> list[Path]:
    """The notebook sources, ``folder/src/*.py``, sorted by name."""
    return sorted((Path(folder) / "src").glob("*.py"))


def build(source: Path) -> nbformat.NotebookNode:
    """The notebook of one percent-format source, without outputs and without jupytext's metadata."""
    text = jupytext.read(source, fmt="py:percent")
    nb = nbformat.v4.new_notebook()
    nb.metadata = nbformat.NotebookNode({"kernelspec": dict(KERNELSPEC)})
    for i, cell in enumerate(text.cells):
        # a fresh cell: no execution count, no outputs, no jupytext cell metadata (lines_to_next_cell, ...)
        new = _NEW_CELL[cell.cell_type](cell.source)
        new.id = f"cell-{i:02d}"
        tags = list(cell.metadata.get("tags", []))
        if tags:
            new.metadata["tags"] = tags
        nb.cells.append(new)
    nbformat.validate(nb)
    return nb


def render(nb: nbformat.NotebookNode) -> str:
    """The text of a notebook file, as :func:`nbformat.write` writes it."""
    text = nbformat.writes(nb)
    return text if text.endswith("\n") else text + "\n"


def target(source: Path) -> Path:
    """``notebooks/src/<name>.py`` -> ``notebooks/<name>.ipynb``."""
    return source.parent.parent / f"{source.stem}.ipynb"


def write(folder: Path = NOTEBOOKS) -> list[Path]:
    """Write every notebook of ``folder`` from its source; returns the notebooks written."""
    written = []
    for source in sources(folder):
        path = target(source)
        path.write_text(render(build(source)), encoding="utf-8", newline="\n")
        written.append(path)
    return written


def check(folder: Path = NOTEBOOKS) -> list[str]:
    """The problems found: one line per notebook that is missing, differs from its source or has none."""
    problems = []
    made = set()
    for source in sources(folder):
        path = target(source)
        made.add(path.name)
        if not path.exists():
            problems.append(f"{path.name}: missing (its source is {source.relative_to(folder)})")
        elif path.read_text(encoding="utf-8") != render(build(source)):
            problems.append(f"{path.name}: differs from {source.relative_to(folder)}")
    for path in sorted(Path(folder).glob("*.ipynb")):
        if path.name not in made:
            problems.append(f"{path.name}: has no source in src/")
    return problems


def main(argv=None, folder: Path = NOTEBOOKS) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--check", action="store_true", help="write nothing; exit 1 if a committed notebook does not match its source"
    )
    args = parser.parse_args(argv)
    if not sources(folder):
        print(f"no notebook sources in {Path(folder) / 'src'}", file=sys.stderr)
        return 1
    if args.check:
        problems = check(folder)
        for line in problems:
            print(line)
        if problems:
            print("run: python tools/make_notebooks.py", file=sys.stderr)
        return 1 if problems else 0
    for path in write(folder):
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
