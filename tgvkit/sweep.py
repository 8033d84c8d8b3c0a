"""Parameter sweeps: a tgvkit computation over the outer product of parameter values, on this machine's
processes or on a dask.distributed cluster, gathered into one Dataset.

>>> import dataclasses
>>> import tgvkit as tg
>>> def deflection(speed, pad_stiffness):
...     track = dataclasses.replace(tg.examples.seed000_track(), pad_stiffness=pad_stiffness)
...     return tg.track.moving_load(track, None, speed, x=[0.0])["rail"]
>>> ds = tg.sweep.run(deflection, {"speed": [20.0, 40.0], "pad_stiffness": [1e8, 3.5e8]})  # doctest: +SKIP

Two kinds of work:

- a function of named parameters returning an xarray object (or a number),
  called once per grid point with the point's values as keyword arguments;
- a :class:`tgvkit.Scenario` and the name of one of its methods
  (``quantity=``): each grid point is the scenario with the changes of
  :func:`scenario_changes` (a speed, a track field such as ``pad_stiffness``,
  ``vehicle``, a layer's field ``layer1_youngs_modulus``, an irregularity
  parameter ``irregularity_track_class``), and the cases that share a ground run
  one after the other in one task, so that the ground table is built once per
  distinct ground and not once per case (:meth:`Scenario.with_changes` keeps
  it).

Where the cases run: in worker processes of this machine (``processes``,
default the number of cores), not threads: the glue around the compiled
kernels (xarray, NumPy, the quadrature set-up) holds the GIL, so threads
would serialise; each worker's Numba kernels get the machine's cores divided
by the workers, so that they do not fight. With ``client=`` (a
``dask.distributed.Client`` or a scheduler address) the same tasks run on that
cluster, each task's kernels on the cores of its worker's host divided by the
task slots of all the workers there. The work (the function and what it
captures, such as a ground table, or the scenario and its tables) goes to each
worker once, not with every task, and must be picklable for that
(cloudpickle); ``processes=0`` runs the cases here, one after the other,
and pickles nothing.

A case that raises (or calls ``sys.exit``) is recorded (``error``, its
message; ``failed``) with NaN in its cells, and the others go on; so is a case
whose worker process dies under it (``os._exit``, a crash in compiled code,
the out-of-memory killer: ``WorkerLost``), and a new process takes the
other cases. The call ends with one warning that counts and lists the
failures. With ``out=`` every finished case is written
at once (netCDF, one file per case) and a run restarted with the same ``out``
reads the finished cases and computes only the rest; a rerun of a finished
sweep computes nothing and gathers the case files again. A case file is
reused only if it holds the same grid point's case of the same work: each
file carries the fingerprint of the work that made it (the function's code
and what it captures, or the scenario's inputs with ``quantity`` and the
call's arguments, or the notebook's code) and its variables; any other file
in its place (another function's, an edited notebook's, a file not written
by a sweep) is computed again and replaced, with one warning that counts
them.
"""

from __future__ import annotations

import dataclasses
import hashlib
import itertools
import json
import os
import warnings
from pathlib import Path

import numpy as np
import xarray as xr

from . import io as _io
from ._files import unwritable
from ._jupyter import BATCH_ENVIRONMENT

__all__ = ["run", "scenario_changes", "notebook", "parse_values", "SweepWarning", "SweepStale"]


class SweepStale(ValueError):
    """Every case file in a sweep's ``out`` was made by other work (another function, scenario, call, notebook
    or tgvkit version): the sweep refuses rather than replace them all; ``fresh=True`` (``--fresh``) replaces
    them, another ``out`` keeps them."""


class SweepWarning(UserWarning):
    """Some cases of a sweep failed (the result records which and why), or files in its ``out`` folder were not
    this sweep's cases (made by other work: computed again and replaced)."""


# -- the grid ---------------------------------------------------------------------------------------------------------

def _grid(grid) -> tuple[list, list]:
    if not isinstance(grid, dict) or not grid:
        raise TypeError(f"sweep.run: grid must be a non-empty dict of parameter name -> values; got {grid!r}")
    names, values = [], []
    for name, vals in grid.items():
        if not isinstance(name, str) or not name.isidentifier():
            raise ValueError(f"sweep.run: grid names must be identifiers (keyword arguments); got {name!r}")
        if isinstance(vals, (str, bytes)) or np.ndim(vals) == 0:
            vals = [vals]
        vals = list(vals.tolist() if isinstance(vals, np.ndarray) else vals)
        if not vals:
            raise ValueError(f"sweep.run: grid[{name!r}] is empty")
        seen = {}
        for v in vals:
            key = _value_key(v)
            if key in seen:
                same = "" if repr(seen[key]) == repr(v) else f" ({seen[key]!r} and {v!r} are equal)"
                raise ValueError(f"sweep.run: grid[{name!r}] repeats a value{same}: {vals}; give each value once")
            seen[key] = v
        names.append(name)
        values.append(vals)
    return names, values


def _value_key(value):
    """What makes two grid values the same: numbers by their value (1 and 1.0, -0.0 and 0.0), else their JSON."""
    import numbers

    if isinstance(value, (numbers.Real, np.integer, np.floating)) and not isinstance(value, (bool, np.bool_)):
        x = float(value)
        return ("number", "nan" if x != x else x + 0.0)
    return ("json", json.dumps(_plain(value), sort_keys=True))


def _plain(value):
    """A JSON-able form of a parameter value (for file names, attrs and equality)."""
    if isinstance(value, (np.generic,)):
        return value.item()
    if isinstance(value, (int, float, str, bool)) or value is None:
        return value
    if dataclasses.is_dataclass(value):
        from ._labels import to_plain

        return to_plain(value)
    return repr(value)


def _out_folder(owner: str, out) -> Path:
    """``out`` as an absolute folder, made if missing and checked writable, or an error naming it."""
    if not isinstance(out, (str, os.PathLike)) or not str(out).strip():
        raise TypeError(f"{owner}: out must be a folder path (a non-empty str or os.PathLike); got {out!r} "
                        f"({type(out).__name__})")
    path = Path(out).expanduser().resolve()
    if path.exists() and not path.is_dir():
        raise ValueError(f"{owner}: out {str(path)!r} is an existing file, not a folder; give a folder (it is made "
                         "if missing)")
    inside = next((p for p in path.parents if p.exists() and not p.is_dir()), None)
    if inside is not None:
        raise ValueError(f"{owner}: out {str(path)!r} lies inside the file {str(inside)!r}, not a folder; give a "
                         "folder path")
    exc = unwritable(path)
    if exc is not None:
        raise ValueError(f"{owner}: out {str(path)!r} cannot be made or written ({exc.strerror or exc}); give a "
                         "folder you can write to") from None
    return path


def _case_name(names, point) -> str:
    return "case_" + hashlib.sha1(_point_text(names, point).encode()).hexdigest()[:16]


def _point_text(names, point) -> str:
    """The JSON of one grid point (a case file's ``sweep_case``)."""
    return json.dumps({n: _plain(v) for n, v in zip(names, point)}, sort_keys=True)


# -- the fingerprint of a sweep's work ----------------------------------------------------------------------------------
#
# A case file is reused only when it was written for the same grid point by the same work. The work's fingerprint
# must be the same in a new Python session for the same function, so it is not a hash of cloudpickle.dumps (whose
# bytes for a function depend on the session: the order of sets, the memo); it is a hash of a walk over the
# function's code (bytecode, constants, names, recursively, without file names or line numbers), its defaults,
# closure cells and the globals its code names, by value; a function or class found by its name in an importable
# module other than the user's (tgvkit's, NumPy's) by that name. Data is hashed by its pickle.

_FINGERPRINT_VERSION = "tgvkit sweep 1"


class _Fingerprint:
    """A stable digest of Python objects; ``unstable`` lists the types that have no stable form."""

    def __init__(self, home: str | None = None):
        self.hash = hashlib.sha256()
        self.home = home
        self.unstable: list[str] = []
        self._memo: dict[int, int] = {}
        self._keep: list = []  # the memo's objects, alive while their ids are in use

    def hexdigest(self) -> str:
        return self.hash.hexdigest()

    def _write(self, tag: str, data: bytes = b""):
        self.hash.update(f"{tag}:{len(data)}:".encode())
        self.hash.update(data)

    def _seen(self, obj) -> bool:
        key = id(obj)
        if key in self._memo:
            self._write("ref", str(self._memo[key]).encode())
            return True
        self._memo[key] = len(self._memo)
        self._keep.append(obj)
        return False

    def add(self, obj, top: bool = False):
        import functools
        import pickle
        import types

        if obj is None or isinstance(obj, (bool, int, float, complex, str, bytes)):
            self._write(type(obj).__name__, repr(obj).encode())
            return
        if isinstance(obj, np.ndarray) and obj.dtype != object:
            self._write("ndarray", f"{obj.dtype.str}{obj.shape}".encode())
            self._write("data", np.ascontiguousarray(obj).tobytes())
            return
        if isinstance(obj, np.generic):
            self._write("numpy", f"{obj.dtype.str}".encode() + np.asarray(obj).tobytes())
            return
        if isinstance(obj, types.ModuleType):
            self._write("module", obj.__name__.encode())
            return
        # (immutable containers and code are not memoised: whether two equal ones are one object may differ
        # between sessions, and they hold no cycle that does not pass through a memoised object)
        if not isinstance(obj, (tuple, frozenset, types.CodeType)) and self._seen(obj):
            return
        from .study import Scenario

        if isinstance(obj, (list, tuple)):
            self._write(type(obj).__name__, str(len(obj)).encode())
            for item in obj:
                self.add(item)
        elif isinstance(obj, dict):
            self._write("dict", str(len(obj)).encode())
            items = list(obj.items())
            if all(isinstance(k, str) for k in obj):
                items.sort(key=lambda kv: kv[0])
            for key, value in items:
                self.add(key)
                self.add(value)
        elif isinstance(obj, (set, frozenset)):
            self._write(type(obj).__name__, str(len(obj)).encode())
            for digest in sorted(self._digest(item) for item in obj):  # a set's order changes between sessions
                self._write("item", digest.encode())
        elif isinstance(obj, types.CodeType):
            self._code(obj)
        elif isinstance(obj, types.FunctionType):
            self._function(obj, top)
        elif isinstance(obj, types.MethodType):
            self._write("method")
            self.add(obj.__func__)
            self.add(obj.__self__)
        elif isinstance(obj, functools.partial):
            self._write("partial")
            self.add(obj.func)
            self.add(obj.args)
            self.add(obj.keywords)
        elif isinstance(obj, type):
            self._class(obj)
        elif isinstance(obj, (types.BuiltinFunctionType, types.MethodDescriptorType, types.WrapperDescriptorType)):
            self._write("builtin", f"{getattr(obj, '__module__', None)}.{obj.__qualname__}".encode())
        elif isinstance(obj, (staticmethod, classmethod)):
            self._write(type(obj).__name__)
            self.add(obj.__func__)
        elif isinstance(obj, property):
            self._write("property")
            for part in (obj.fget, obj.fset, obj.fdel):
                self.add(part)
        elif isinstance(obj, Scenario):
            self._write("Scenario")
            self.add(_scenario_inputs(obj))
        elif dataclasses.is_dataclass(obj) and not self._by_value(type(obj)):
            self._write("dataclass")
            self.add(type(obj))
            for field in dataclasses.fields(obj):
                self.add(field.name)
                self.add(getattr(obj, field.name))
        else:
            data = None
            if not self._by_value(type(obj)):
                try:
                    data = pickle.dumps(obj, protocol=4)
                except Exception:  # noqa: BLE001 - a local function inside, say: walked below
                    data = None
            if data is not None:
                self._write("pickle", data)
            else:
                self._reduced(obj)

    def _digest(self, obj) -> str:
        sub = _Fingerprint(self.home)
        sub.add(obj)
        self.unstable += sub.unstable
        return sub.hexdigest()

    def _reduced(self, obj):
        """An object through its pickle protocol (``__reduce_ex__``), its parts walked."""
        try:
            reduced = obj.__reduce_ex__(4)
        except Exception:  # noqa: BLE001 - no stable form (a lock, an open file): this session's object
            name = f"{type(obj).__module__}.{type(obj).__qualname__}"
            self.unstable.append(name)
            self._write("unstable", f"{name} {id(obj)} {os.getpid()}".encode())
            return
        if isinstance(reduced, str):
            self._write("global", f"{type(obj).__module__}.{reduced}".encode())
            return
        self._write("reduce", str(len(reduced)).encode())
        for k, part in enumerate(reduced):
            self.add(list(part) if k >= 3 and part is not None else part)

    @staticmethod
    def _importable(obj) -> bool:
        import sys

        module = sys.modules.get(getattr(obj, "__module__", None) or "")
        found = module
        for part in getattr(obj, "__qualname__", "<>").split("."):
            found = getattr(found, part, None)
        return module is not None and found is obj

    def _by_value(self, obj) -> bool:
        """Whether a function or class is the user's own (walked by value) rather than a library's (by name)."""
        module = getattr(obj, "__module__", None)
        return module in ("__main__", None, self.home) or not self._importable(obj)

    def _function(self, fn, top: bool):
        if not top and not self._by_value(fn):
            self._write("function", f"{fn.__module__}.{fn.__qualname__}".encode())
            return
        self._write("function by value", fn.__name__.encode())
        self.add(fn.__code__)
        self.add(fn.__defaults__)
        self.add(fn.__kwdefaults__)
        cells = []
        for cell in fn.__closure__ or ():
            try:
                cells.append(cell.cell_contents)
            except ValueError:  # a cell not yet filled
                cells.append("<empty cell>")
        self.add(cells)
        names = set()
        stack = [fn.__code__]
        while stack:
            code = stack.pop()
            names.update(code.co_names)
            stack += [c for c in code.co_consts if hasattr(c, "co_code")]
        for name in sorted(names):
            if name in fn.__globals__:
                self.add(name)
                self.add(fn.__globals__[name])

    def _code(self, code):
        self._write("code", code.co_name.encode())
        self._write("bytecode", code.co_code)
        self._write("exceptions", getattr(code, "co_exceptiontable", b""))
        self._write("shape", repr((code.co_argcount, code.co_posonlyargcount, code.co_kwonlyargcount,
                                   code.co_flags, code.co_names, code.co_varnames, code.co_freevars,
                                   code.co_cellvars)).encode())
        self.add(code.co_consts)

    def _class(self, cls):
        if not self._by_value(cls):
            self._write("class", f"{cls.__module__}.{cls.__qualname__}".encode())
            return
        self._write("class by value", cls.__qualname__.encode())
        self.add(list(cls.__bases__))
        for key, value in sorted(vars(cls).items()):
            if key not in ("__dict__", "__weakref__", "__module__", "__doc__", "__qualname__"):
                self.add(key)
                self.add(value)


def _scenario_inputs(scenario) -> dict:
    """A scenario's inputs as plain data (:meth:`Scenario.to_dict`), its train, track and ground as their
    parameters even where they were given by name (a database entry may change under its name)."""
    from ._labels import to_plain

    inputs = scenario.to_dict()
    inputs["train"] = to_plain(scenario.train)
    inputs["track"] = to_plain(scenario.track)
    inputs["ground"] = None if scenario.ground is None else to_plain(scenario.ground)
    return inputs


def _fingerprint(work) -> tuple[str, list]:
    """The fingerprint of a sweep's work ``(kind, function or scenario, quantity, call)`` (a hex digest) and the
    types in it that have no stable form (their objects make the fingerprint this session's own)."""
    import functools
    import types

    kind, target, quantity, call = work
    core = target  # the user's function inside a partial or a method: its module's functions are the user's
    while isinstance(core, functools.partial):
        core = core.func
    core = core.__func__ if isinstance(core, types.MethodType) else core
    home = getattr(core, "__module__", None) if isinstance(core, (types.FunctionType, type)) \
        else type(core).__module__
    from ._version import __version__

    fp = _Fingerprint(home=home if kind == "function" else None)
    fp.add(_FINGERPRINT_VERSION)
    fp.add(__version__)  # another tgvkit may compute other numbers: its cases are not reused
    fp.add("function" if kind == "function" else "scenario")
    fp.add(target, top=True)
    fp.add(quantity)
    fp.add(dict(call))
    return fp.hexdigest(), sorted(set(fp.unstable))


# -- scenarios --------------------------------------------------------------------------------------------------------

def _speed(value) -> float:
    """A grid's speed [m s-1]: a real number > 0, not a string that reads as one (float('25') would)."""
    import math
    import numbers

    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Real, np.integer, np.floating)):
        raise TypeError(f"sweep: speed must be a real number [m s-1]; got {value!r} ({type(value).__name__}); give "
                        "numbers, e.g. 25.0, not strings")
    speed = float(value)
    if not (math.isfinite(speed) and speed > 0):
        raise ValueError(f"sweep: speed must be a finite number > 0 [m s-1]; got {value!r}")
    return speed


def scenario_changes(scenario, **parameters):
    """The scenario of one grid point: ``scenario`` with ``parameters`` applied, and the speed to call with.

    Names understood:

    - ``speed`` [m s-1]: the speed of the call (the scenario's speeds become that one), a real number > 0 (a
      string, even ``"25"``, is refused: a TypeError);
    - ``vehicle`` or ``train``: a database name or object (:class:`tgvkit.Scenario`'s ``train``);
    - ``ground``: an example's name or a :class:`tgvkit.Ground`;
    - any field of the scenario's track (``pad_stiffness``, ``ballast_stiffness``, ``rail_bending_stiffness``...);
    - ``layer<N>_<field>``: a field of layer N of the ground (1 the top; ``base_<field>`` the half-space),
      e.g. ``layer1_youngs_modulus``, ``layer1_thickness``;
    - ``irregularity_<parameter>``: a parameter of the scenario's irregularity (``irregularity_track_class``),
      or ``irregularity`` a whole dict ``{"model": ..., ...}``.

    Returns
    -------
    (Scenario, float or None)
    """
    from .params import Ground

    changes, speed = {}, None
    track = scenario.track
    ground = scenario.ground
    irregularity = None if scenario.irregularity is None else dict(scenario.irregularity)
    layers = None
    for name, value in parameters.items():
        if name == "speed":
            speed = _speed(value)
            changes["speeds"] = [speed]
        elif name in ("vehicle", "train"):
            changes["train"] = value
        elif name == "ground":
            ground = value
        elif name == "irregularity":
            irregularity = dict(value)
        elif name.startswith("irregularity_"):
            if irregularity is None:
                raise ValueError(f"sweep: {name} needs a scenario with an irregularity")
            irregularity[name[len("irregularity_"):]] = value
        elif name.startswith("layer") or name.startswith("base_"):
            if not isinstance(ground, Ground):
                raise ValueError(f"sweep: {name} needs a scenario on a layered ground; got ground {ground!r}")
            head, _, field = name.partition("_")
            if layers is None:
                layers = list(ground.layers) + [ground.base]
            index = len(layers) - 1 if head == "base" else int(head[len("layer"):]) - 1 if head[5:].isdigit() else -2
            if not 0 <= index < len(layers) or field not in {f.name for f in dataclasses.fields(layers[index])}:
                raise ValueError(f"sweep: unknown ground parameter {name!r} (layer1_... layer{len(layers) - 1}_..., "
                                 "base_..., with a Layer field)")
            layers[index] = dataclasses.replace(layers[index], **{field: value})
        elif dataclasses.is_dataclass(track) and name in {f.name for f in dataclasses.fields(track)}:
            track = dataclasses.replace(track, **{name: value})
        else:
            raise ValueError(f"sweep: unknown scenario parameter {name!r}: speed, vehicle, train, ground, a track "
                             f"field ({', '.join(f.name for f in dataclasses.fields(track))}), layer<N>_<field>, "
                             "base_<field>, irregularity or irregularity_<parameter>")
    if layers is not None:
        ground = dataclasses.replace(ground, layers=tuple(layers[:-1]), base=layers[-1])
    if track is not scenario.track:
        changes["track"] = track
    if ground is not scenario.ground:
        changes["ground"] = ground
    if irregularity != scenario.irregularity:
        changes["irregularity"] = irregularity
    return scenario.with_changes(**changes) if changes else scenario, speed


# -- running the cases ------------------------------------------------------------------------------------------------

def _as_dataset(result) -> xr.Dataset:
    if isinstance(result, xr.Dataset):
        return result
    if isinstance(result, xr.DataArray):
        return result.to_dataset(name=result.name or "result")
    if np.ndim(result) == 0 and np.isscalar(result) or isinstance(result, np.generic):
        return xr.Dataset({"result": ((), result)})
    raise TypeError(f"sweep: the computation must return an xarray Dataset or DataArray, or a number; got "
                    f"{type(result).__name__}")


def _cover(target, cases, names):
    """Extend the target scenario's ground tables once to what the cases on its ground need (their tracks and
    speeds), so that the cases, which inherit them (Scenario.with_changes), build none of their own."""
    others = []
    for _, point in cases:
        try:
            case, speed = scenario_changes(target, **dict(zip(names, point)))
        except Exception:  # noqa: BLE001 - the case records its own error when it runs
            continue
        if case.ground == target.ground:
            others.append(case.with_changes(speeds=[speed]) if speed is not None else case)
    if others:
        for depth in {0.0, target.depth}:
            target.table(depth, others=others)


def _dask_threads(client) -> dict:
    """The Numba threads of a task on each worker of a dask cluster ``{address: n}``: the cores of the
    worker's host divided by the task slots (threads) of all the workers on that host, at least 1, so that
    the kernels of concurrent tasks do not fight (each worker's Numba would otherwise take every core of
    its host). Workers that join later keep their own setting."""
    workers = client.scheduler_info(n_workers=-1)["workers"]
    cores = client.run(os.cpu_count)
    slots = {}
    for w in workers.values():
        slots[w["host"]] = slots.get(w["host"], 0) + int(w["nthreads"])
    return {address: max(1, int(cores[address]) // max(slots[w["host"]], 1))
            for address, w in workers.items() if cores.get(address)}


def _numba_threads(threads: int):
    """Give this process's Numba kernels ``threads`` threads (0: keep its setting)."""
    if threads:
        try:
            import numba

            numba.set_num_threads(max(1, min(threads, numba.config.NUMBA_NUM_THREADS)))
        except Exception:  # noqa: BLE001 - a worker without numba threads keeps its own setting
            pass


def _error(err: BaseException) -> str:
    """A failed case's message (``error``)."""
    if isinstance(err, SystemExit):
        return f"SystemExit: {err.code!r} (the case called sys.exit; recorded as its failure, the sweep went on)"
    return f"{type(err).__name__}: {err}"


def _run_cases(work, cases, names, out, marks, report) -> int:
    """The cases of one task, one after the other, here: ``report(index, Dataset or None, error or None)`` for
    each as it ends; returns the ground tables built. A case that raises (or calls sys.exit) is reported as
    failed and the next one runs. ``marks``: the work's fingerprint and its words, written into each case file."""
    kind, target, quantity, call = work
    scenario = target
    before = 0 if kind == "function" else target.table_builds
    if kind != "function" and target.ground is not None:
        try:
            _cover(target, cases, names)
        except Exception:  # noqa: BLE001 - only a shortcut: each case builds what it needs, or fails with its error
            pass
    for index, point in cases:
        params = dict(zip(names, point))
        try:
            if kind == "function":
                ds = _as_dataset(target(**params))
            else:
                scenario, speed = scenario_changes(scenario if kind == "scenario-chain" else target, **params)
                method = getattr(scenario, quantity)
                ds = _as_dataset(method(speed, **call) if speed is not None else method(**call))
            if out is not None:
                _write_case(ds, Path(out), names, point, *marks)
        except (Exception, SystemExit) as err:  # noqa: BLE001 - a failed case is recorded, not raised
            report(index, None, _error(err))
            continue
        report(index, ds, None)
    return scenario.table_builds - before if kind != "function" else 0


def _held(work: bytes) -> bytes:
    """The pickled work as a dask task's result (see :func:`_on_cluster`)."""
    return work


def _task(payload: bytes, work: bytes):
    """One task on a dask worker: the cases of one group; ``([(index, Dataset or None, error)], builds)``.
    ``payload``: the pickled ``(cases, names, out, fingerprint, threads)``; ``work``: the pickled work, sent
    to each worker of the cluster once."""
    import cloudpickle

    work = cloudpickle.loads(work)
    cases, names, out, fingerprint, threads = cloudpickle.loads(payload)
    if isinstance(threads, dict):  # this worker's share (_dask_threads)
        from distributed import get_worker

        threads = threads.get(get_worker().address, 0)
    _numba_threads(threads)
    results = []
    builds = _run_cases(work, cases, names, out, fingerprint, lambda *case: results.append(case))
    return results, builds


def _worker(conn, work: bytes, threads: int):
    """A local worker process: the work unpickled once, then the tasks the parent sends (``b""``: stop), each
    case's result sent back as it ends (so that a worker that dies loses only the case it was computing)."""
    import pickle
    import signal

    import cloudpickle

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C reaches the parent, which stops the workers
    _numba_threads(threads)
    broken = None
    try:
        work = cloudpickle.loads(work)
    except BaseException as exc:  # noqa: BLE001 - every case of this worker reports it
        broken = f"the work could not be unpickled in a worker process: {type(exc).__name__}: {exc}"

    def report(index, ds, error):
        try:
            message = pickle.dumps(("case", index, ds, error), protocol=pickle.HIGHEST_PROTOCOL)
        except Exception as exc:  # noqa: BLE001
            message = pickle.dumps(("case", index, None, f"the case's result cannot be pickled back from its "
                                                         f"worker process: {type(exc).__name__}: {exc}"))
        conn.send_bytes(message)

    while True:
        try:
            payload = conn.recv_bytes()
        except (EOFError, OSError):
            return
        if not payload:
            return
        cases, names, out, fingerprint = cloudpickle.loads(payload)
        if broken:
            for index, _ in cases:
                report(index, None, broken)
            builds = 0
        else:
            builds = _run_cases(work, cases, names, out, fingerprint, report)
        conn.send_bytes(pickle.dumps(("done", builds)))


def _lost(exitcode) -> str:
    """The error of a case whose worker process ended while computing it."""
    import signal

    if exitcode is not None and exitcode < 0:
        try:
            how = f"was killed by {signal.Signals(-exitcode).name}"
        except ValueError:
            how = f"was killed by signal {-exitcode}"
    else:
        how = f"ended with exit status {exitcode}"
    return (f"WorkerLost: the worker process computing this case {how} (os._exit, a crash in compiled code, or "
            "the system's out-of-memory killer); the other cases went on")


def _local_pool(work: bytes, tasks, names, out, fingerprint, n_proc: int, threads: int, report) -> int:
    """The tasks on ``n_proc`` spawned worker processes of this machine; ``report`` per case as it ends; returns
    the ground tables built. The work goes to each process once, when it starts. A process that dies takes
    only the case it was computing (reported as failed); the rest of its task goes back to the queue and a new
    process takes its place."""
    import collections
    import multiprocessing
    import pickle
    from multiprocessing.connection import wait

    import cloudpickle

    context = multiprocessing.get_context("spawn")
    queue = collections.deque(tasks)
    busy = {}  # connection -> [process, the cases of its task not yet reported]
    builds = 0

    def give(conn):
        task = queue.popleft() if queue else []
        busy[conn][1] = list(task)
        try:
            conn.send_bytes(cloudpickle.dumps((task, names, out, fingerprint)) if task else b"")
        except OSError:  # the process has died: found by the loop, which blames its task's first case
            pass

    def start():
        here, there = context.Pipe()
        # not a daemon: a case may start processes of its own
        process = context.Process(target=_worker, args=(there, work, threads), name="tgvkit sweep worker")
        process.start()
        there.close()
        busy[here] = [process, []]
        give(here)

    try:
        for _ in range(min(n_proc, len(queue))):
            start()
        while busy:
            for conn in wait(list(busy)):
                process, left = busy[conn]
                try:
                    message = pickle.loads(conn.recv_bytes())
                except (EOFError, OSError):  # the process ended: when told to, or died
                    del busy[conn]
                    conn.close()
                    process.join()
                    if left:
                        report(left[0][0], None, _lost(process.exitcode))
                        if left[1:]:
                            queue.appendleft(left[1:])
                    if queue and len(busy) < n_proc:
                        start()
                    continue
                except Exception as exc:  # noqa: BLE001 - a result that cannot be unpickled here
                    message = ("case", left[0][0], None, f"the case's result cannot be read back from its worker "
                                                         f"process: {type(exc).__name__}: {exc}")
                if message[0] == "case":
                    _, index, ds, error = message
                    busy[conn][1] = [c for c in left if c[0] != index]
                    report(index, ds, error)
                else:
                    builds += message[1]
                    give(conn)
    finally:
        for conn, (process, _) in busy.items():  # stopped early (an error here, Ctrl-C)
            process.terminate()
            conn.close()
        for process, _ in busy.values():
            process.join(10)
    return builds


def _on_cluster(client, work, tasks, names, out, fingerprint, report, owner) -> int:
    """The tasks on a dask.distributed cluster (a Client, or a scheduler's address connected to here); ``report``
    per case; returns the ground tables built. A task that fails as a whole (its worker died more often than
    the scheduler allows, KilledWorker) reports its cases failed with that error."""
    import cloudpickle
    from distributed import Client, as_completed

    if not isinstance(client, (str, Client)):
        raise TypeError(f"{owner}: client must be a dask.distributed.Client or a scheduler address such as "
                        f"'tcp://10.0.0.1:8786'; got {client!r} ({type(client).__name__})")
    work = _pickled(work, owner, "a dask cluster")
    own = isinstance(client, str)
    cl = Client(client) if own else client
    builds = 0
    try:
        threads = _dask_threads(cl)
        # the work (the function and what it captures, such as a ground table, or the scenario and its
        # tables) goes to each worker once, not with every task: the result of a task of its own, which the
        # workers fetch from the one that holds it; not scattered, since scattered data dies with the workers
        # that hold it (a case that kills its worker would take the work, and so every case, with it), while
        # the scheduler computes a task's result again
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", message=".*[Ll]arge graph")
            shared = cl.submit(_held, work, pure=False)
        futures = {cl.submit(_task, cloudpickle.dumps((todo, names, out, fingerprint, threads)), shared,
                             pure=False): todo for todo in tasks}
        for future in as_completed(futures):
            try:
                batch, n_built = future.result()
            except Exception as exc:  # noqa: BLE001 - KilledWorker, or a worker that cannot unpickle the work
                if type(exc).__name__ == "KilledWorker":
                    error = ("WorkerLost: every dask worker that ran the task of this case died while running it "
                             "(KilledWorker: os._exit, a crash in compiled code, or out of memory); the other "
                             "tasks went on")
                else:
                    error = f"the dask task of this case failed: {type(exc).__name__}: {exc}"
                for index, _ in futures[future]:
                    report(index, None, error)
                continue
            builds += n_built
            for case in batch:
                report(*case)
    finally:
        if own:
            cl.close()
    return builds


def _pickled(work, owner: str, where: str) -> bytes:
    """The work pickled for workers, or an error saying that it must be picklable and what to do instead."""
    import cloudpickle

    what = "function (and what it captures)" if work[0] == "function" else "scenario (and the call's arguments)"
    try:
        return cloudpickle.dumps(work)
    except Exception as exc:  # noqa: BLE001 - cloudpickle and pickle raise many kinds
        raise TypeError(f"{owner}: the {what} must be picklable to run on {where}: cloudpickle cannot pickle it "
                        f"({type(exc).__name__}: {exc}); run the cases in this process with processes=0 (nothing is "
                        "pickled then), or have the function open what it needs (files, locks, connections) "
                        "itself instead of capturing it") from None


#: the attributes of a case file that say which case of which work it holds (:func:`_write_case`)
_CASE_ATTRS = ("sweep_case", "sweep_fingerprint", "sweep_variables", "sweep_work")


def _work_summary(work) -> str:
    """What made a case, in words, for the message of a rerun that finds other work's cases: the function's
    name, or the scenario's method and call, or the notebook, and the tgvkit version."""
    from ._version import __version__

    kind, target, quantity, call = work
    if kind == "notebook":
        what = f"notebook {target}"
    elif kind == "function":
        what = f"function {getattr(target, '__module__', '?')}.{getattr(target, '__qualname__', type(target).__name__)}"
    else:
        args = ", ".join(f"{k}={v!r}" for k, v in sorted(call.items()))
        what = f"Scenario.{quantity}({args}) of {getattr(target.train, 'name', None) or 'a train'}"
    return f"{what}, tgvkit {__version__}"


def _write_case(ds, out: Path, names, point, fingerprint: str, summary: str = ""):
    """Write one finished case into ``out``, marked with its grid point, the work's fingerprint and its
    variables; written under another name and renamed, so that a run cut while writing leaves no case file."""
    path = out / f"{_case_name(names, point)}.nc"
    marked = ds.copy()
    marked.attrs = dict(ds.attrs, sweep_case=_point_text(names, point), sweep_fingerprint=fingerprint,
                        sweep_variables=json.dumps([str(v) for v in ds.data_vars]), sweep_work=summary)
    part = out / f".{path.name}.{os.getpid()}.part"
    try:
        _io.save(marked, part)
        os.replace(part, path)
    finally:
        part.unlink(missing_ok=True)


def _read_case(path: Path, names, point, fingerprint: str):
    """``(case, maker)``: the case in ``path`` if it is this point's case of this work (its marks and variables
    match), else None and what made the file (its work in words, or why it is not a case of a sweep)."""
    try:
        ds = _io.load(path)
        variables = json.loads(ds.attrs.get("sweep_variables", "null"))
    except Exception:  # noqa: BLE001 - unreadable (not a netCDF file, or cut): not a case of this sweep
        return None, "not a tgvkit sweep case (unreadable)"
    if "sweep_fingerprint" not in ds.attrs:
        return None, "not a tgvkit sweep case"
    if (ds.attrs.get("sweep_fingerprint") != fingerprint or ds.attrs.get("sweep_case") != _point_text(names, point)
            or not isinstance(variables, list) or sorted(variables) != sorted(map(str, ds.data_vars))):
        return None, str(ds.attrs.get("sweep_work") or "other work")
    for key in _CASE_ATTRS:
        ds.attrs.pop(key, None)
    return ds, ""


def run(function, grid, *, client=None, out=None, processes=None, quantity=None, progress=True, fresh=False,
        **call) -> xr.Dataset:
    """Evaluate a computation over the outer product of ``grid`` and gather one Dataset.

    Parameters
    ----------
    function : callable or Scenario
        A function of the grid's names (keyword arguments) returning an
        xarray Dataset, a DataArray or a number; or a :class:`tgvkit.Scenario`
        with ``quantity`` the name of the method to call (``"moving_load"``,
        ``"power_spectra"``, ``"wheel_rail_forces"``...), ``call`` its keyword
        arguments, and the grid's names those of :func:`scenario_changes`.
    grid : dict
        Parameter name -> values (a sequence; a single value is one value).
        The result has one dimension per name, in this order, with the
        values as coordinates (numbers as they are; other values, such as
        vehicle names, as strings).
    client : dask.distributed.Client or str, optional
        Run the tasks on that cluster (a scheduler address such as
        ``"tcp://10.0.0.1:8786"`` is connected to, and the connection closed
        at the end).
    out : path, optional
        Folder for one netCDF file per finished case; a restarted run reads those of the same work (see the
        module) and computes only the rest.
    processes : int, optional
        Worker processes on this machine (default: the number of cores); 0 runs the cases in this process.
    progress : bool
        A progress bar over the cases this call computes (:func:`tgvkit._progress.bar`: drawn after 2 s of
        work, none with ``TGVKIT_PROGRESS=0``); False for none.
    fresh : bool
        Compute every case, replacing the case files in ``out``. Without it, a case file is reused when it
        holds this work's case, other files are computed again (with a :class:`SweepWarning` naming them),
        and if no file in ``out`` holds this work's case, the call refuses (:class:`SweepStale`, saying what
        made them) rather than replace a whole earlier sweep.

    Returns
    -------
    xarray.Dataset
        The computation's variables with the grid's dimensions first; ``error`` (the message of a failed
        case, "" otherwise) and ``failed`` over the grid; ``attrs["sweep_grid"]`` (JSON of the grid), the
        attributes common to every case, ``attrs["sweep_failures"]``, ``attrs["sweep_cases_computed"]`` (the
        cases run by this call) and ``attrs["sweep_cases_reused"]`` (those read from ``out``, finished by an
        earlier run: a rerun of a finished sweep computes nothing and only gathers them); with ``out``,
        ``attrs["sweep_cases_replaced"]`` (files in ``out`` of other work, computed again) and
        ``attrs["sweep_fingerprint"]``; for a Scenario, ``attrs["table_builds"]`` (the ground tables built by
        this run, all workers together).
    """
    return _run(function, grid, client=client, out=out, processes=processes, quantity=quantity,
                progress=progress, call=call, fresh=fresh)


def _run(function, grid, *, client, out, processes, quantity, progress, call, fingerprint=None,
         owner="sweep.run", fresh=False, summary=None) -> xr.Dataset:
    """:func:`run`; ``fingerprint``: the work's (:func:`notebook` gives its notebook's), else computed here."""
    from . import _progress
    from .study import Scenario

    names, values = _grid(grid)
    if processes is not None and (isinstance(processes, bool) or not isinstance(processes, (int, np.integer))
                                  or processes < 0):
        raise ValueError(f"sweep.run: processes must be None (the cores), 0 (the cases in this process) or a "
                         f"number of worker processes >= 1; got {processes!r}")
    processes = None if processes is None else int(processes)
    if out is not None:
        out = _out_folder(owner, out)
    shape = tuple(len(v) for v in values)
    points = list(itertools.product(*values))
    if isinstance(function, Scenario):
        if not isinstance(quantity, str) or not callable(getattr(function, quantity, None)) \
                or quantity.startswith("_"):
            raise ValueError(f"sweep.run: a Scenario needs quantity= the name of one of its methods "
                             f"(moving_load, wheel_rail_forces, displacement_spectra, power_spectra); got {quantity!r}")
        for name, vals in zip(names, values):  # check every name and value before any work
            for value in vals:
                try:
                    scenario_changes(function, **{name: value})
                except (TypeError, ValueError, KeyError) as exc:
                    message = str(exc.args[0]) if exc.args else str(exc)
                    message = message[len("sweep: "):] if message.startswith("sweep: ") else message
                    raise type(exc)(f"{owner}: grid[{name!r}] value {value!r}: {message}") from None
        # the cases that share a ground run in one task: one table per distinct ground
        ground_keys = [n for n in names if n == "ground" or n.startswith("layer") or n.startswith("base_")]
        groups = {}
        for i, point in enumerate(points):
            key = json.dumps([_plain(point[names.index(n)]) for n in ground_keys])
            groups.setdefault(key, []).append((i, point))
        work = ("scenario-chain", function, quantity, call)
    elif callable(function):
        if quantity is not None or call:
            raise TypeError("sweep.run: quantity and extra keyword arguments are for a Scenario")
        groups = {str(i): [(i, p)] for i, p in enumerate(points)}
        work = ("function", function, None, {})
    else:
        raise TypeError(f"sweep.run: function must be callable or a tgvkit.Scenario; got {type(function).__name__}")

    results = [None] * len(points)
    errors = [""] * len(points)
    done = set()
    replaced = 0
    summary = _work_summary(work) if summary is None else summary
    if out is not None:
        if fingerprint is None:
            fingerprint, unstable = _fingerprint(work)
            if unstable:
                warnings.warn(f"{owner}: the function holds {', '.join(unstable)}, which has no form that stays "
                              f"the same in another session, so a later run cannot tell its case files in {str(out)!r} "
                              "from another function's and computes them again; capture plain data instead to "
                              "resume", SweepWarning, stacklevel=3)
        # a case file is reused only if it holds this grid point's case of this work (any other file in its
        # place, such as one of another function or notebook, is computed again and replaced)
        others = {}
        for i, point in enumerate(points):
            path = out / f"{_case_name(names, point)}.nc"
            if path.exists() and not fresh:
                results[i], maker = _read_case(path, names, point, fingerprint)
                if results[i] is None:
                    replaced += 1
                    others.setdefault(maker, []).append(path.name)
                else:
                    done.add(i)
            elif path.exists():
                replaced += 1
        made = "; ".join(f"{len(files)} by {maker} ({', '.join(files[:3])}{' ...' if len(files) > 3 else ''})"
                         for maker, files in others.items())
        if others and not done:
            raise SweepStale(f"{owner}: no case file in {str(out)!r} is one of this sweep's ({summary}): "
                             f"{made}; give fresh=True (the command line: --fresh) to compute them again and "
                             "replace them, or another out to keep them")
        if others:
            warnings.warn(f"{owner}: {replaced} case file{'s' if replaced > 1 else ''} in {str(out)!r} "
                          f"{'were' if replaced > 1 else 'was'} made by other work: {made}; not reused, computed "
                          "again and replaced", SweepWarning, stacklevel=3)
    tasks = []
    for members in groups.values():
        todo = [(i, p) for i, p in members if i not in done]
        if todo:
            tasks.append(todo)
    n_todo = sum(len(t) for t in tasks)
    bar = _progress.bar(n_todo, desc="sweep", unit="case", disable=not progress or not n_todo)

    builds = [0]

    def report(index, ds, error):
        results[index] = ds
        errors[index] = error or ""
        bar.update(1)

    out_str = None if out is None else str(out)
    marks = (fingerprint, summary)  # what each case file written carries (_write_case)
    try:
        if not tasks:
            pass  # every case was finished earlier (read from out): no worker is started, no cluster connected
        elif client is None and (processes == 0 or len(tasks) <= 1 and processes is None):
            for todo in tasks:  # here: nothing pickled
                builds[0] += _run_cases(work, todo, names, out_str, marks, report)
        elif client is None:
            n_proc = min((os.cpu_count() or 1) if processes is None else processes, len(tasks))
            shared = _pickled(work, owner, f"{n_proc} worker processes (processes={processes})")
            builds[0] += _local_pool(shared, tasks, names, out_str, marks, n_proc,
                                     max(1, (os.cpu_count() or 1) // n_proc), report)
        else:
            builds[0] += _on_cluster(client, work, tasks, names, out_str, marks, report, owner)
    finally:
        bar.close()
    _conform(names, points, results, errors)
    if isinstance(function, Scenario):
        labels = {n: _parameter_label(n, function.track) for n in names}
    else:  # a function's or a notebook's own names: labelled only where they are quantities tgvkit knows
        labels = {n: label for n in names if (label := _parameter_label(n)) is not None and label[0]}
    ds = _assemble(names, values, shape, results, errors, {n: v for n, v in labels.items() if v is not None})
    if not callable(function) or isinstance(function, Scenario):
        ds.attrs["table_builds"] = builds[0]
    ds.attrs["sweep_cases_computed"] = n_todo
    ds.attrs["sweep_cases_reused"] = len(done)
    if out is not None:
        ds.attrs["sweep_cases_replaced"] = replaced
        ds.attrs["sweep_fingerprint"] = fingerprint
    failures = [(dict(zip(names, points[i])), errors[i]) for i in range(len(points)) if errors[i]]
    if failures:
        listed = "; ".join(f"{p}: {e}" for p, e in failures[:5]) + (" ..." if len(failures) > 5 else "")
        warnings.warn(f"{owner}: {len(failures)} of {len(points)} cases failed: {listed}", SweepWarning,
                      stacklevel=3)
    return ds


def _parameter_label(name: str, track=None) -> tuple[str | None, str] | None:
    """(units or None, long_name) of a swept parameter that tgvkit knows, from the project's labels
    (:mod:`tgvkit._labels`: the fixed coordinates, the parameter classes' documented fields, the irregularity
    parameters): ``speed``, a track field (of ``track``'s class, else of the first track class that has it),
    ``layer<N>_<field>`` and ``base_<field>`` (a :class:`tgvkit.Layer` field), ``irregularity_<parameter>``.
    None for other names."""
    import re

    from . import params
    from ._labels import COORDS, IRREGULARITY_PARAMETERS, field_label

    if name == "speed":
        return COORDS["speed"]
    if name.startswith("irregularity_"):
        return IRREGULARITY_PARAMETERS.get(name[len("irregularity_"):])
    layer = re.fullmatch(r"(?:layer(\d+)|base)_(\w+)", name)
    if layer:
        label = field_label(params.Layer, layer.group(2))
        where = f"ground layer {int(layer.group(1))}" if layer.group(1) else "the half-space under the layers"
        return None if label is None else (label[0], f"{label[1]} of {where}")
    classes = [type(track)] if dataclasses.is_dataclass(track) else [getattr(params, n) for n in params.track.__all__]
    for cls in classes:
        if name in {f.name for f in dataclasses.fields(cls)}:
            return field_label(cls, name)
    return None


def _coordinate(name, vals, label=None):
    """A grid's coordinate, labelled with the parameter's units (numbers only) and long_name where known."""
    arr = np.asarray([_plain(v) for v in vals])
    if arr.dtype == object or arr.dtype.kind not in "iufbU":
        arr = np.asarray([str(_plain(v)) for v in vals])
    attrs = {"long_name": f"swept parameter {name}"}
    if label is not None:
        units, long_name = label
        attrs = {"long_name": long_name}
        if units and arr.dtype.kind in "iuf":
            attrs["units"] = units
    return xr.Variable((name,), arr, attrs=attrs)


def _mismatch(case: xr.Dataset, first: xr.Dataset) -> str | None:
    """How a case's result differs from the first case's in what one Dataset over the grid needs (the same
    variables, each with the same dims and shape, and the same dimension coordinates), or None."""
    if set(case.data_vars) != set(first.data_vars):
        return f"variables {sorted(map(str, case.data_vars))} where the first case has {sorted(map(str, first.data_vars))}"
    for var in first.data_vars:
        if case[var].dims != first[var].dims or case[var].shape != first[var].shape:
            return (f"variable {var!r} has shape {case[var].shape} over {case[var].dims} where the first case's has "
                    f"{first[var].shape} over {first[var].dims}")
    for dim in first.dims:
        if dim in first.coords and (dim not in case.coords or not _same(case[dim].values, first[dim].values)):
            got = case[dim].values.tolist() if dim in case.coords else "none"
            return f"coordinate {dim!r} is {got} where the first case's is {first[dim].values.tolist()}"
    return None


def _conform(names, points, results, errors):
    """Record as failed the cases whose results cannot go into one Dataset with the first finished case's (in
    the grid's order): a result whose length depends on the parameter, or other variables, would otherwise be
    cut to the first case's shape and filled with NaN without a word."""
    first = next((i for i, r in enumerate(results) if r is not None), None)
    if first is None:
        return
    for i, r in enumerate(results):
        why = None if r is None or i == first else _mismatch(r, results[first])
        if why:
            results[i] = None
            errors[i] = (f"SweepMismatch: its result does not fit the sweep's first case "
                         f"{dict(zip(names, points[first]))}: {why}; every case must return the same variables with "
                         "the same dimensions, shapes and coordinates (pad or split the results)")


def _assemble(names, values, shape, results, errors, labels=None) -> xr.Dataset:
    """One Dataset over the grid's dims from the cases' Datasets (NaN where a case failed); ``labels``: the
    (units, long_name) of the grid's names that have them."""
    good = [r for r in results if r is not None]
    labels = labels or {}
    coords = {n: _coordinate(n, v, labels.get(n)) for n, v in zip(names, values)}
    failed = np.array([bool(e) for e in errors]).reshape(shape)
    messages = np.array(errors, dtype=object).reshape(shape).astype(str)
    data = {"error": (tuple(names), messages, {"long_name": "error of a failed case ('' for none)"}),
            "failed": (tuple(names), failed, {"long_name": "the case raised"})}
    attrs = {}
    if good:
        template = good[0]
        for var in template.data_vars:
            arrays = []
            for r in results:
                if r is not None and var in r.data_vars and r[var].shape == template[var].shape:
                    arrays.append(np.asarray(r[var].values))
                else:
                    fill = np.full(template[var].shape, np.nan, dtype=np.result_type(template[var].dtype, float))
                    arrays.append(fill)
            dtype = np.result_type(*[a.dtype for a in arrays])
            stacked = np.stack([a.astype(dtype) for a in arrays]).reshape(shape + template[var].shape)
            data[var] = (tuple(names) + template[var].dims, stacked, dict(template[var].attrs))
        for name, c in template.coords.items():
            if name in coords:
                continue
            same = all(name in r.coords and r[name].shape == c.shape and _same(r[name].values, c.values)
                       for r in good)
            if same:
                coords[name] = c.variable
            elif all(name in r.coords and r[name].shape == c.shape for r in good):
                # a coordinate that differs between the cases (a speed the function sets) goes over the grid
                arrays = [np.asarray(r[name].values) if r is not None else
                          np.full(c.shape, np.nan, dtype=np.result_type(c.dtype, float)) for r in results]
                dtype = np.result_type(*[a.dtype for a in arrays])
                coords[name] = xr.Variable(tuple(names) + c.dims, np.stack([a.astype(dtype) for a in arrays])
                                           .reshape(shape + c.shape), dict(c.attrs))
        for key, value in template.attrs.items():
            if all(r.attrs.get(key) is not None and _same(r.attrs.get(key), value) for r in good):
                attrs[key] = value
    ds = xr.Dataset(data, coords=coords)
    ds.attrs.update(attrs)
    ds.attrs["sweep_grid"] = json.dumps({n: [_plain(x) for x in v] for n, v in zip(names, values)})
    ds.attrs["sweep_failures"] = int(failed.sum())
    return ds


def _same(a, b) -> bool:
    try:
        return bool(np.all(np.asarray(a) == np.asarray(b))) and np.shape(a) == np.shape(b)
    except Exception:  # noqa: BLE001
        return False


# -- notebooks ----------------------------------------------------------------------------------------------------------

def parse_values(text: str) -> list:
    """The values of ``--param NAME=v1,v2,...``: comma-separated (not inside brackets or quotes), each a Python
    literal where it reads as one (``1e8``, ``3``, ``[5.0, 10.0]``, ``'Mk3 coach'``, ``'a,b'``), ``true``/``false``
    as booleans, anything else a string (``Mk3 coach``).

    Raises
    ------
    ValueError
        An empty value, a bracket or quote left open (or closed without being opened), or a value that starts
        like a literal (a bracket or a quote) and is not one.
    """
    import ast

    if not isinstance(text, str):
        raise TypeError(f"parse_values: text must be a str; got {text!r} ({type(text).__name__})")
    pairs = {"]": "[", ")": "(", "}": "{"}
    parts, current, stack, quote = [], "", [], None
    for ch in text:
        if quote:  # inside a quoted string: everything is its text, up to the same quote (not escaped)
            current += ch
            if ch == quote and not current[:-1].endswith("\\"):
                quote = None
            continue
        if ch in "'\"" and (stack or not current.strip()):  # a quote opens a string at a value's start or inside []
            quote = ch
        elif ch in "[({":
            stack.append(ch)
        elif ch in "])}":
            if not stack or stack[-1] != pairs[ch]:
                raise ValueError(f"{ch!r} without its opening {pairs[ch]!r} in {text!r}")
            stack.pop()
        if ch == "," and not stack:
            parts.append(current)
            current = ""
        else:
            current += ch
    if quote:
        raise ValueError(f"unbalanced quote {quote} in {text!r}: close it ({quote}...{quote})")
    if stack:
        closing = {v: k for k, v in pairs.items()}[stack[-1]]
        raise ValueError(f"unbalanced {stack[-1]!r} in {text!r}: close it with {closing!r}, e.g. "
                         f"{text + closing * len(stack)!r}")
    parts.append(current)
    values = []
    for part in (p.strip() for p in parts):
        if not part:
            raise ValueError(f"empty value in {text!r}")
        if part.lower() in ("true", "false"):
            values.append(part.lower() == "true")
            continue
        try:
            values.append(ast.literal_eval(part))
        except (ValueError, SyntaxError, MemoryError, RecursionError) as exc:
            if part[0] in "[({'\"":
                raise ValueError(f"{part!r} in {text!r} starts like a Python literal but is not one "
                                 f"({type(exc).__name__}); write it as one, e.g. [5.0, 10.0] or 'a text'") from None
            values.append(part)
    return values


def _case_folder(names, point) -> str:
    """A readable, file-safe folder name for one grid point (with the case's hash, for uniqueness)."""
    import re

    text = ",".join(f"{n}={_plain(v)}" for n, v in zip(names, point))
    safe = re.sub(r"[^A-Za-z0-9_.=,+-]", "_", text)[:80]
    return f"{safe}-{_case_name(names, point)[5:13]}"


def _notebook_results(path: Path) -> xr.Dataset:
    """A notebook's results file as a Dataset: netCDF as it is, a CSV table as columns (one row: scalars)."""
    if path.suffix == ".nc":
        return _io.load(path)
    if path.suffix == ".csv":
        import pandas as pd

        frame = pd.read_csv(path)
        if len(frame) == 1:
            return xr.Dataset({c: ((), frame[c].iloc[0]) for c in frame.columns})
        return xr.Dataset.from_dataframe(frame)
    raise ValueError(f"sweep: cannot read the notebook's results file {path.name} (netCDF or CSV)")


def notebook(path, grid, *, out, client=None, processes=None, kernel: str = "python3", progress=True,
             fresh: bool = False):
    """Run a notebook through papermill once per point of ``grid`` and gather what it writes.

    Each point runs in its own kernel with the notebook's ``parameters`` cell
    set to the point's values and ``out_path`` to a file (the notebook's
    default file name) in ``out/<case>/``, where the executed notebook goes
    too. The results file of each case (netCDF, or a CSV table) is read back;
    :func:`run` gathers them (failures recorded, finished cases skipped on a
    restart with the same ``out``, unless the notebook's code changed since)
    into ``out/sweep.nc``, and the variables with the grid's dimensions only
    (the scalar results) with each case's error into ``out/sweep.csv``. The
    notebook is read once, when the call starts: every case runs that code.
    ``fresh``: as :func:`run` (a rerun after the notebook changed refuses
    without it when no case of this code is in ``out``).

    Returns
    -------
    xarray.Dataset
        The combined results (also in ``out/sweep.nc``).
    """
    import papermill

    if not isinstance(path, (str, os.PathLike)):
        raise TypeError(f"sweep.notebook: path must be a notebook's path (a str or os.PathLike); got {path!r} "
                        f"({type(path).__name__})")
    nb = Path(path).expanduser().resolve()
    if not nb.exists():
        raise FileNotFoundError(f"sweep.notebook: no notebook {str(nb)!r}")
    if not nb.is_file() or nb.suffix != ".ipynb":
        what = "a folder" if nb.is_dir() else f"a {nb.suffix or 'suffix-less'} file"
        raise ValueError(f"sweep.notebook: path {str(nb)!r} is {what}, not a Jupyter notebook (.ipynb); give the "
                         "notebook to run (a script can be wrapped in a function for tg.sweep.run)")
    import nbformat

    try:
        node = nbformat.read(nb, as_version=4)
    except Exception as exc:  # noqa: BLE001 - nbformat's many kinds: not JSON, not a notebook
        raise ValueError(f"sweep.notebook: path {str(nb)!r} cannot be read as a Jupyter notebook: "
                         f"{type(exc).__name__}: {exc}") from None
    params = papermill.inspect_notebook(node)
    unknown = [n for n in grid if n not in params]
    if unknown:
        raise ValueError(f"sweep: {nb.name} has no parameter {', '.join(map(repr, unknown))}; its parameters: "
                         f"{', '.join(params)}")
    default = params.get("out_path", {}).get("default")
    out_name = Path(default.strip("'\"")).name if default else None
    out = _out_folder("sweep.notebook", out)
    names = list(grid)

    def case(**point):
        import papermill as pm

        from ._jupyter import sliced_replies

        sliced_replies()  # a notebook with Output widgets could otherwise wait forever (tgvkit._jupyter)

        folder = out / _case_folder(names, [point[n] for n in names])
        folder.mkdir(parents=True, exist_ok=True)
        values = dict(point)
        if out_name is not None:
            values["out_path"] = str(folder / out_name)
        env = dict(os.environ, **BATCH_ENVIRONMENT)  # figures inline in the executed notebooks, no progress bars
        old = os.environ.copy()
        os.environ.update(env)
        try:
            # the notebook as read when the sweep started (its fingerprint's), not as it may be edited meanwhile
            pm.execute_notebook(node, str(folder / nb.name), parameters=values, kernel_name=kernel,
                                progress_bar=False, cwd=str(folder))
        finally:
            os.environ.clear()
            os.environ.update(old)
        if out_name is None:
            return xr.Dataset()
        return _notebook_results(folder / out_name)

    # the work of a case is the notebook's code (its parameters cell with the defaults of the parameters not
    # swept), its kernel and the name of its results file: case files of another notebook are not reused
    from ._version import __version__

    code = [cell.source for cell in node.cells if cell.cell_type == "code"]
    fingerprint = hashlib.sha256(json.dumps({"version": _FINGERPRINT_VERSION, "tgvkit": __version__, "notebook": code,
                                             "kernel": kernel, "out_name": out_name}).encode()).hexdigest()
    ds = _run(case, grid, client=client, out=out / "cases", processes=processes, quantity=None, progress=progress,
              call={}, fingerprint=fingerprint, owner="sweep.notebook", fresh=fresh,
              summary=f"notebook {nb.name} as it was then, tgvkit {__version__}")
    _io.save(ds, out / "sweep.nc")
    scalars = [v for v in ds.data_vars if set(ds[v].dims) <= set(names) and v not in ("error", "failed")
               and ds[v].dtype.kind in "iufb"]
    table = ds[scalars + ["error"]].to_dataframe().reset_index()
    table.to_csv(out / "sweep.csv", index=False)
    return ds
