"""Mutation testing of the physics modules with cosmic-ray: plant small bugs, run the module's tests, count the kills.

Each physics module (``MODULES`` below) is copied with the tests into a scratch folder; cosmic-ray enumerates
its mutants (an operator swapped, a number changed, a comparison turned, a loop skipped, ...), this script
keeps the operators that can make a *plausible* wrong result (not the bitwise and shift swaps, which raise a
``TypeError`` on floats and would inflate the score) and a random sample of them (fixed seed), and cosmic-ray
runs the module's tests on each mutant in the copy, ``pytest -x`` so that a killed mutant costs one failing
test. A mutant whose tests time out is killed (an endless loop is a caught bug). Not run by CI: it is slow
(a mutant of a Numba kernel recompiles its file), see CONTRIBUTING.md::

    python tools/mutation.py                         # every module, 40 mutants each, 2 workers
    python tools/mutation.py ground track -n 100     # two modules, 100 mutants each
    python tools/mutation.py --all coupling          # every mutant of one module (hours)
    python tools/mutation.py --report                # the table and the survivors of an earlier run
    python tools/mutation.py --rerun indicators      # its survivors again, on the current tests and WIDER_TESTS

The results go to ``--out`` (``mutation/`` by default): ``<module>.sqlite`` (cosmic-ray's session: ``cr-report``
reads it), ``summary.csv`` (the score per module) and ``survivors.md`` (each surviving mutant's diff, to kill
with a new test or to explain as an equivalent mutant). A survivor listed in ``tools/equivalent_mutants.yaml``
(its module, source line and mutated line, with the reason it changes no result) is counted apart from the
killed ones and the survivors, and left out of the score.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import csv
import os
import random
import shlex
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# sub-model -> the tests that exercise it: those of its own sub-model and of the modules built on it that check
# its numbers, without the ``slow`` ones (as ``pytest -m "not slow"``); a package (tgvkit/ground/, ...) is
# mutated file by file, each file under the name ``<package>.<file>``
_GROUND = ["tests/test_ground.py", "tests/test_coupling.py", "tests/test_elastic_costs.py"]
_TRACK = ["tests/test_track.py", "tests/test_critical_speed.py"]
_TIMEDOMAIN = [
    "tests/test_timedomain_simulate.py",
    "tests/test_timedomain_track.py",
    "tests/test_timedomain_properties.py",
]
SUBMODELS = {
    "ground": ("tgvkit/ground", _GROUND),
    "kernels.ground": ("tgvkit/_kernels/ground.py", _GROUND),
    "kernels.linalg": ("tgvkit/_kernels/linalg.py", ["tests/test_kernels_linalg.py", *_GROUND]),
    "kernels.dispersion": ("tgvkit/_kernels/dispersion.py", ["tests/test_dispersion.py", "tests/test_ground.py"]),
    "coupling": ("tgvkit/coupling", ["tests/test_coupling.py", "tests/test_elastic_costs.py"]),
    "kernels.coupling": ("tgvkit/_kernels/coupling.py", ["tests/test_coupling.py", "tests/test_elastic_costs.py"]),
    "kernels.table": ("tgvkit/_kernels/table.py", ["tests/test_kernels_table.py", "tests/test_track.py"]),
    "track": ("tgvkit/track", _TRACK),
    "interaction": ("tgvkit/interaction.py", ["tests/test_interaction.py", "tests/test_defects.py"]),
    "spectra": ("tgvkit/spectra.py", ["tests/test_spectra.py"]),
    "freefield": ("tgvkit/freefield", ["tests/test_freefield.py", "tests/test_freefield_properties.py"]),
    "indicators": ("tgvkit/indicators.py", ["tests/test_indicators.py"]),
    "timedomain.simulation": (
        "tgvkit/timedomain/simulation.py",
        [
            "tests/test_timedomain_simulate.py",
            "tests/test_timedomain_robustness.py",
            "tests/test_timedomain_properties.py",
        ],
    ),
    "timedomain.system": (
        "tgvkit/timedomain/system.py",
        [
            "tests/test_timedomain_simulate.py",
            "tests/test_timedomain_robustness.py",
            "tests/test_timedomain_properties.py",
        ],
    ),
    "timedomain.track": (
        "tgvkit/timedomain/track.py",
        ["tests/test_timedomain_track.py", "tests/test_timedomain_simulate.py"],
    ),
    "kernels.timedomain": ("tgvkit/_kernels/timedomain.py", _TIMEDOMAIN),
}


def _files(submodels: dict) -> dict[str, tuple[str, list[str]]]:
    """``module -> (its file, its tests)``: a package's files each under ``<package>.<file>``."""
    out = {}
    for name, (path, tests) in submodels.items():
        if path.endswith(".py"):
            out[name] = (path, tests)
        else:
            for file in sorted((ROOT / path).glob("*.py")):
                if file.name != "__init__.py":
                    out[f"{name}.{file.stem}"] = (f"{path}/{file.name}", tests)
    return out


MODULES = _files(SUBMODELS)

# the survivors of a first pass meet these too on --rerun (the validity probes, the robustness cases and the
# properties check every module; too slow to run on every mutant); keyed by sub-model (a package's files share it)
WIDER_TESTS = ["tests/test_validity_doc.py", "tests/test_robustness.py", "tests/test_properties.py"]
WIDER_FOR = {
    "track": ["tests/test_trackgrid.py"],
    "coupling": ["tests/test_track.py", "tests/test_trackgrid.py"],
    "ground": ["tests/test_track.py"],
    "kernels.coupling": ["tests/test_track.py"],
    "kernels.table": ["tests/test_ground.py"],
    "spectra": ["tests/test_study.py"],
    "interaction": ["tests/test_vehicle.py", "tests/test_timedomain_simulate.py"],
    "freefield": ["tests/test_timedomain_simulate.py"],
}


def _submodel(name: str) -> str:
    """The sub-model a module belongs to: ``track.loads`` -> ``track``; ``kernels.ground`` stays itself."""
    return name if name in SUBMODELS else name.rpartition(".")[0]


# swaps that on float code only raise (TypeError) or are not plausible slips; RemoveDecorator takes the Numba
# decorator off a kernel, which gives the same numbers in pure Python (an equivalent mutant by construction)
EXCLUDED_OPERATORS = [
    r"core/ReplaceBinaryOperator_.*_(BitAnd|BitOr|BitXor|LShift|RShift|Mod|FloorDiv)$",
    r"core/ReplaceBinaryOperator_(BitAnd|BitOr|BitXor|LShift|RShift|Mod|FloorDiv)_.*",
    r"core/ReplaceComparisonOperator_.*_(Is|IsNot)$",
    r"core/ReplaceUnaryOperator_.*_(Invert|Not)$",
    r"core/ReplaceUnaryOperator_Invert_.*",
    r"core/RemoveDecorator",
]

EQUIVALENTS = ROOT / "tools" / "equivalent_mutants.yaml"


def _copy_repository(destination: Path) -> None:
    """The package, its data, documents and tests, without caches, into ``destination``."""
    # Numba's cache (*.nbi, *.nbc) is kept: copy2 keeps the sources' times, so the copy loads the kernels
    # instead of compiling them again; only the mutated file's kernels compile
    ignore = shutil.ignore_patterns("*.pyc", ".pytest_cache")
    for name in ("tgvkit", "tests", "data", "docs", "notebooks"):
        shutil.copytree(ROOT / name, destination / name, ignore=ignore)
    for name in ("pyproject.toml", "README.md"):
        shutil.copy2(ROOT / name, destination / name)


def _pytest(tests: list[str]) -> list[str]:
    return [
        sys.executable,
        "-m",
        "pytest",
        "-x",
        "-q",
        "-p",
        "no:cacheprovider",
        "-o",
        "addopts=",
        "-m",
        "not slow",
        *tests,
    ]


def _kernel_dependents(source: str) -> list[str]:
    """The kernel files that call into ``source`` (directly or through another kernel file), as paths.

    Numba checks a kernel's cache against its own file only: a kernel that calls a mutated function of another
    file would run its cached, unmutated copy. The tests of such a mutant touch these files first, so that
    their kernels compile again with the mutant (``_TOUCH_AND_TEST``)."""
    import re

    kernels = ROOT / "tgvkit" / "_kernels"
    imports = {
        f.stem: set(re.findall(r"^from \.(\w+) import", f.read_text(), re.MULTILINE)) for f in kernels.glob("*.py")
    }
    target = Path(source).stem if Path(source).parent == Path("tgvkit/_kernels") else None
    found, frontier = set(), {target} if target else set()
    while frontier:
        frontier = {m for m, deps in imports.items() if deps & frontier} - found
        found |= frontier
    return sorted(f"tgvkit/_kernels/{m}.py" for m in found)


# the test command of a mutant: touch the kernel files that call into the mutated one, then run pytest
_TOUCH_AND_TEST = """import os, subprocess, sys
for path in sys.argv[1].split(os.pathsep) if sys.argv[1] else []:
    os.utime(path)
sys.exit(subprocess.call(sys.argv[2:]))
"""


def _config(copy: Path, source: str, tests: list[str], timeout: float) -> Path:
    (copy / "_touch_and_test.py").write_text(_TOUCH_AND_TEST)
    touched = os.pathsep.join(str(copy / d) for d in _kernel_dependents(source))
    command = " ".join(
        shlex.quote(a) for a in [sys.executable, str(copy / "_touch_and_test.py"), touched, *_pytest(tests)]
    )
    excluded = ", ".join(f"'{e}'" for e in EXCLUDED_OPERATORS)
    text = (
        f'[cosmic-ray]\nmodule-path = "{copy / source}"\ntimeout = {timeout}\nexcluded-modules = []\n'
        f'test-command = "{command}"\n[cosmic-ray.distributor]\nname = "local"\n'
        f"[cosmic-ray.filters.operators-filter]\nexclude-operators = [{excluded}]\n"
    )
    path = copy / "cosmic-ray.toml"
    path.write_text(text)
    return path


def _sample(session: Path, size: int | None, seed: int) -> int:
    """Mark all but a random sample of ``size`` of the pending mutants skipped; returns the number kept."""
    from cosmic_ray.work_db import WorkDB, use_db
    from cosmic_ray.work_item import WorkerOutcome, WorkResult

    with use_db(str(session), WorkDB.Mode.open) as db:
        pending = sorted(item.job_id for item in db.pending_work_items)
        if size is None or size >= len(pending):
            return len(pending)
        keep = set(random.Random(seed).sample(pending, size))
        db.set_multiple_results(
            [j for j in pending if j not in keep],
            WorkResult(output="not in the sample", worker_outcome=WorkerOutcome.SKIPPED),
        )
        return size


def _reopen(session: Path, copy: Path, name: str) -> int:
    """Point an earlier session at a new copy and mark its unexplained survivors pending again (to run them
    on the tests as they are now); returns how many."""
    import sqlite3

    equivalent = _equivalents()
    again = [job for job, diff in _survivor_jobs(session) if (name, *_lines(diff)) not in equivalent]
    with sqlite3.connect(session) as db:
        db.execute("UPDATE mutation_specs SET module_path = ?", (str(copy / MODULES[name][0]),))
        db.executemany("DELETE FROM work_results WHERE job_id = ?", [(j,) for j in again])
    return len(again)


def _survivor_jobs(session: Path):
    from cosmic_ray.work_db import WorkDB, use_db
    from cosmic_ray.work_item import TestOutcome

    with use_db(str(session), WorkDB.Mode.open) as db:
        return [
            (item.job_id, result.diff or "")
            for item, result in db.completed_work_items
            if result.test_outcome == TestOutcome.SURVIVED
        ]


def run_module(name: str, out: Path, size: int | None, seed: int, rerun: bool = False) -> dict:
    """Run one module's mutation session in a scratch copy; returns its summary row. ``rerun``: only the
    unexplained survivors of the session in ``out``, on the current tests."""
    source, tests = MODULES[name]
    if rerun:
        tests = tests + [t for t in WIDER_FOR.get(_submodel(name), []) + WIDER_TESTS if t not in tests]
    session = out / f"{name}.sqlite"
    if not rerun:
        session.unlink(missing_ok=True)
    elif not session.exists():
        raise FileNotFoundError(f"{name}: no earlier session {session} to run the survivors of")
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix=f"mutation-{name}-") as scratch:
        copy = Path(scratch)
        _copy_repository(copy)
        env = dict(os.environ, PYTHONPATH=str(copy), MPLBACKEND="Agg", NUMBA_NUM_THREADS="1")
        # the unmutated tests first: a failure here makes the scores void; their time sets the timeout (three
        # times it, and a minute for the kernels of a mutated Numba file, and of those calling it, to compile)
        tick = time.perf_counter()
        baseline = subprocess.run(_pytest(tests), check=False, cwd=copy, env=env, capture_output=True, text=True)
        if baseline.returncode != 0:
            raise RuntimeError(f"{name}: the unmutated tests fail:\n{baseline.stdout[-3000:]}")
        config = _config(
            copy, source, tests, timeout=3 * (time.perf_counter() - tick) + 60 + 90 * len(_kernel_dependents(source))
        )
        crt = Path(sys.executable).parent
        if rerun:
            kept = _reopen(session, copy, name)
        else:
            subprocess.run(
                [crt / "cosmic-ray", "init", config, session], cwd=copy, env=env, check=True, capture_output=True
            )
            subprocess.run(
                [crt / "cr-filter-operators", session, config], cwd=copy, env=env, check=True, capture_output=True
            )
            kept = _sample(session, size, seed)
        subprocess.run(
            [crt / "cosmic-ray", "exec", config, session], cwd=copy, env=env, check=True, capture_output=True
        )
    row = summarise(name, session)
    row["seconds"] = round(time.perf_counter() - start)
    row["sampled"] = row["killed"] + row["survived"] + row["equivalent"] + row["pending"]
    row["ran"] = kept
    return row


def _equivalents() -> dict[tuple[str, str, str], str]:
    """``tools/equivalent_mutants.yaml``: per module, the mutants shown to change no result, each as the source
    line, the mutated line and the reason; keyed by the lines' text (not line numbers, which move)."""
    import yaml

    found = {}
    if EQUIVALENTS.exists():
        for module, entries in (yaml.safe_load(EQUIVALENTS.read_text()) or {}).items():
            for e in entries:
                found[(module, e["line"].strip(), e["mutant"].strip())] = e["reason"]
    return found


def _lines(diff: str) -> tuple[str, str]:
    """The source line and the mutated line of a one-line mutation diff."""
    old = next((x[1:] for x in diff.splitlines() if x.startswith("-") and not x.startswith("---")), "")
    new = next((x[1:] for x in diff.splitlines() if x.startswith("+") and not x.startswith("+++")), "")
    return old.strip(), new.strip()


def _results(session: Path):
    from cosmic_ray.work_db import WorkDB, use_db
    from cosmic_ray.work_item import TestOutcome, WorkerOutcome

    with use_db(str(session), WorkDB.Mode.open) as db:
        for item, result in db.completed_work_items:
            if result.worker_outcome == WorkerOutcome.SKIPPED:
                continue
            mutation = item.mutations[0]
            yield (
                mutation.operator_name,
                mutation.start_pos[0],
                mutation.occurrence,
                result.test_outcome == TestOutcome.SURVIVED,
                result.diff or "",
            )


def _pending(session: Path) -> int:
    """Mutants of the session without a result: not run yet (an interrupted pass, or survivors reopened by
    ``--rerun`` and not run again)."""
    from cosmic_ray.work_db import WorkDB, use_db

    with use_db(str(session), WorkDB.Mode.open) as db:
        return len(list(db.pending_work_items))


def summarise(name: str, session: Path) -> dict:
    equivalent = _equivalents()
    killed = survived = explained = 0
    for _, _, _, alive, diff in _results(session):
        if not alive:
            killed += 1
        elif (name, *_lines(diff)) in equivalent:
            explained += 1
        else:
            survived += 1
    judged = killed + survived
    return {
        "module": name,
        "killed": killed,
        "survived": survived,
        "equivalent": explained,
        "pending": _pending(session),
        "score": round(killed / judged, 3) if judged else float("nan"),
    }


def survivors_markdown(names: list[str], out: Path) -> str:
    equivalent = _equivalents()
    lines = ["# Surviving mutants", ""]
    for name in names:
        session = out / f"{name}.sqlite"
        if not session.exists():
            continue
        for operator, line, occurrence, alive, diff in _results(session):
            if alive:
                reason = equivalent.get((name, *_lines(diff)))
                lines += [
                    f"## {name} line {line}: {operator} ({occurrence})"
                    + (f" -- equivalent: {reason}" if reason else ""),
                    "",
                    "```diff",
                    diff.strip(),
                    "```",
                    "",
                ]
    return "\n".join(lines)


def report(names: list[str], out: Path, rows: list[dict] | None = None) -> None:
    rows = rows or [
        dict(summarise(n, out / f"{n}.sqlite"), seconds="", sampled="") for n in names if (out / f"{n}.sqlite").exists()
    ]
    with open(out / "summary.csv", "w", newline="") as f:
        writer = csv.DictWriter(
            f, fieldnames=["module", "sampled", "killed", "survived", "equivalent", "pending", "score", "seconds"]
        )
        writer.writeheader()
        writer.writerows(rows)
    (out / "survivors.md").write_text(survivors_markdown([r["module"] for r in rows], out))
    killed = sum(r["killed"] for r in rows)
    judged = killed + sum(r["survived"] for r in rows)
    pending = sum(r["pending"] for r in rows)
    print(f"{'module':24s} {'killed':>7s} {'survived':>9s} {'equiv.':>7s} {'not run':>8s} {'score':>7s}")
    for r in rows:
        print(
            f"{r['module']:24s} {r['killed']:7d} {r['survived']:9d} {r['equivalent']:7d} {r['pending']:8d} "
            f"{r['score']:7.1%}"
        )
    if judged:
        print(
            f"{'all':24s} {killed:7d} {judged - killed:9d} {'':7s} {pending:8d} {killed / judged:7.1%}   "
            f"(target 90 %; {killed / (judged + pending):.1%} if every mutant not run survived)"
        )
    print(f"survivors' diffs: {out / 'survivors.md'}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "modules",
        nargs="*",
        help=f"modules to mutate (default all; a package stands for its files): {', '.join(MODULES)}",
    )
    parser.add_argument("-n", "--sample", type=int, default=40, help="mutants per module (random, fixed seed)")
    parser.add_argument("--all", action="store_true", help="every mutant, not a sample")
    parser.add_argument("--seed", type=int, default=2026)
    parser.add_argument("--workers", type=int, default=2, help="modules run at once, one per core")
    parser.add_argument("--out", type=Path, default=ROOT / "mutation")
    parser.add_argument("--report", action="store_true", help="only print the results of an earlier run")
    parser.add_argument(
        "--rerun",
        action="store_true",
        help="run the unexplained survivors of an earlier run again, on the tests as they are now",
    )
    args = parser.parse_args(argv)
    # a package's name (ground, coupling, track) stands for each of its files
    names = [
        m
        for n in (args.modules or list(MODULES))
        for m in ([n] if n in MODULES else [k for k in MODULES if _submodel(k) == n] or [n])
    ]
    unknown = [n for n in names if n not in MODULES]
    if unknown:
        parser.error(f"unknown module(s) {unknown}; choose from {list(MODULES)}")
    args.out.mkdir(parents=True, exist_ok=True)
    if args.report:
        report(names, args.out)
        return 0
    size = None if args.all else args.sample
    rows = []
    with concurrent.futures.ThreadPoolExecutor(args.workers) as pool:
        futures = {pool.submit(run_module, n, args.out, size, args.seed, args.rerun): n for n in names}
        for future in concurrent.futures.as_completed(futures):
            row = future.result()
            rows.append(row)
            print(
                f"{row['module']}: {row['killed']} killed, {row['survived']} survived, "
                f"{row['equivalent']} equivalent of {row['sampled']} ({row.pop('ran')} run in {row['seconds']} s)",
                flush=True,
            )
    rows.sort(key=lambda r: names.index(r["module"]))
    report(names, args.out, rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
