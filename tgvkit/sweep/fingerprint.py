"""The fingerprint of a sweep's work: a digest of the function (its code and what it captures, by value) or of
the scenario's inputs with the call, the same in a new Python session, that marks each case file so that a
restarted sweep reuses only the cases of the same work."""

from __future__ import annotations

import dataclasses
import hashlib
import os

import numpy as np

# -- the fingerprint of a sweep's work -------------------------------------------------------------------------------
#
# A case file is reused only when it was written for the same grid point by the same work. The work's fingerprint
# must be the same in a new Python session for the same function, so it is not a hash of cloudpickle.dumps (whose
# bytes for a function depend on the session: the order of sets, the memo); it is a hash of a walk over the
# function's code (bytecode, constants, names, recursively, without file names or line numbers), its defaults,
# closure cells and the globals its code names, by value; a function or class found by its name in an importable
# module other than the user's (tgvkit's, NumPy's) by that name. Data is hashed by its pickle.

FINGERPRINT_VERSION = "tgvkit sweep 1"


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
        from ..study import Scenario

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
        self._write(
            "shape",
            repr(
                (
                    code.co_argcount,
                    code.co_posonlyargcount,
                    code.co_kwonlyargcount,
                    code.co_flags,
                    code.co_names,
                    code.co_varnames,
                    code.co_freevars,
                    code.co_cellvars,
                )
            ).encode(),
        )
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
    from .._labels import to_plain

    inputs = scenario.to_dict()
    inputs["train"] = to_plain(scenario.train)
    inputs["track"] = to_plain(scenario.track)
    inputs["ground"] = None if scenario.ground is None else to_plain(scenario.ground)
    return inputs


def work_fingerprint(work) -> tuple[str, list]:
    """The fingerprint of a sweep's work ``(kind, function or scenario, quantity, call)`` (a hex digest) and the
    types in it that have no stable form (their objects make the fingerprint this session's own)."""
    import functools
    import types

    kind, target, quantity, call = work
    core = target  # the user's function inside a partial or a method: its module's functions are the user's
    while isinstance(core, functools.partial):
        core = core.func
    core = core.__func__ if isinstance(core, types.MethodType) else core
    home = getattr(core, "__module__", None) if isinstance(core, (types.FunctionType, type)) else type(core).__module__
    from .._version import __version__

    fp = _Fingerprint(home=home if kind == "function" else None)
    fp.add(FINGERPRINT_VERSION)
    fp.add(__version__)  # another tgvkit may compute other numbers: its cases are not reused
    fp.add("function" if kind == "function" else "scenario")
    fp.add(target, top=True)
    fp.add(quantity)
    fp.add(dict(call))
    return fp.hexdigest(), sorted(set(fp.unstable))
