"""Every public name that the README, the docs, the notebooks and the benchmarks use still imports from there.

The modules were split into packages by sub-model (issue 26); a user's code written against the names these
documents show must keep working. The names are read from the text (``tg.<module>.<name>`` and
``tgvkit.<module>.<name>``, and ``from tgvkit... import ...``), then resolved attribute by attribute.
"""

from __future__ import annotations

import importlib
import re
from pathlib import Path

import tgvkit

ROOT = Path(__file__).resolve().parent.parent
SOURCES = [
    ROOT / "README.md",
    *sorted((ROOT / "docs").glob("*.md")),
    *sorted((ROOT / "notebooks" / "src").glob("*.py")),
    *sorted((ROOT / "benchmarks").glob("*.py")),
]

_DOTTED = re.compile(r"\b(?:tg|tgvkit)((?:\.[A-Za-z_][A-Za-z_0-9]*)+)")
_FROM = re.compile(r"^\s*from (tgvkit(?:\.[A-Za-z_0-9]+)*) import \(?([A-Za-z_0-9, ]+)\)?", re.MULTILINE)


def _names() -> set[str]:
    found = set()
    for path in SOURCES:
        text = path.read_text()
        for match in _DOTTED.finditer(text):
            found.add("tgvkit" + match.group(1))
        for module, names in _FROM.findall(text):
            for name in names.split(","):
                name = name.split(" as ")[0].strip()
                if name:
                    found.add(f"{module}.{name}")
    return found


def _resolve(dotted: str):
    """The object a dotted name gives, importing a submodule where an attribute is missing (as Python does)."""
    parts = dotted.split(".")
    obj = tgvkit
    for i, part in enumerate(parts[1:], start=1):
        if not hasattr(obj, part):
            obj = importlib.import_module(".".join(parts[: i + 1]))
        else:
            obj = getattr(obj, part)
    return obj


NAMES = sorted(_names())


def test_the_documents_name_the_package():
    # the reader finds names in every kind of document (a regex that matched nothing would pass below)
    assert len(NAMES) > 150
    assert "tgvkit.track.critical_speed" in NAMES or "tgvkit.track.moving_loads" in NAMES


def test_every_documented_name_imports():
    # attribute access past a callable or a class (tg.x.Foo.method) is checked as far as it goes
    missing = []
    for dotted in NAMES:
        try:
            _resolve(dotted)
        except (AttributeError, ModuleNotFoundError) as error:
            missing.append(f"{dotted}: {error}")
    assert missing == [], "named in the README, docs, notebooks or benchmarks but not importable"
