"""Reading and writing the YAML of tgvkit's inputs: one loader for the study's files and texts, the vehicle database
and the helpers that read papermill's parameters.

The loader is PyYAML's safe loader with four changes:

- the YAML 1.2 core schema for plain scalars: ``3.5e8`` and ``1e6`` are floats (YAML 1.1, PyYAML's default,
  keeps them strings), ``010`` is ten (not eight), ``1:30`` and ``yes``/``no``/``on``/``off`` are strings
  (not 90 and booleans), dates stay strings;
- only the tags of plain data (strings, numbers, ``true``/``false``, ``null``, lists, mappings and the ``<<``
  merge key): ``!!python/...``, ``!!binary``, ``!!set``, local ``!tags`` are refused before anything is built;
- a key twice in one mapping is refused (YAML forbids it; PyYAML keeps the later value silently);
- aliases may add at most :data:`ALIAS_BUDGET` values in all: a "billion laughs" text of a few hundred bytes
  (nine levels of nine aliases, 3.9e8 values) is refused while it is composed, before anything walks it.
  A caller may allow none (the database does).

Every refusal is a ``ValueError`` (or the caller's subclass) whose message starts with where the text came from
(a file's name, or what the text is for) and gives the line.
"""

from __future__ import annotations

import re
import reprlib
from pathlib import Path

import yaml

#: how many values (scalars, lists and mappings) the aliases of one text may add in all once expanded
ALIAS_BUDGET = 1000

_TAG = "tag:yaml.org,2002:"
_PLAIN_TAGS = {_TAG + t for t in ("str", "int", "float", "bool", "null", "seq", "map", "merge")}

# the YAML 1.2 core schema (https://yaml.org/spec/1.2.2/#1032-tag-resolution), ints before floats
_CORE = (
    ("bool", r"true|True|TRUE|false|False|FALSE", "tTfF"),
    ("int", r"[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+", "-+0123456789"),
    (
        "float",
        r"[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN)",
        "-+0123456789.",
    ),
    ("null", r"~|null|Null|NULL|", ["~", "n", "N", ""]),
    ("merge", r"<<", "<"),
)

_repr = reprlib.Repr()
_repr.maxstring = _repr.maxother = 60
_repr.maxlist = _repr.maxdict = 6
_repr.maxlevel = 2


def show(value) -> str:
    """``value`` for an error message: at most 60 characters, 6 items, 2 levels."""
    return _repr.repr(value)


class _Refused(yaml.MarkedYAMLError):
    """Valid YAML that tgvkit does not accept (an alias over the budget, a key twice, a tag that is not data)."""


def _tag_text(tag: str) -> str:
    return "!!" + tag[len(_TAG) :] if tag.startswith(_TAG) else tag


class _Loader(yaml.SafeLoader):
    """The loader of :func:`load` (one instance per text: it counts the values its aliases add)."""

    yaml_implicit_resolvers: dict = {}  # the core schema only (filled below), not YAML 1.1's
    alias_budget = ALIAS_BUDGET
    refused_aliases = ""  # with a budget of 0: the sentence end "are not allowed ..." says where

    def __init__(self, stream):
        super().__init__(stream)
        self._alias_values = 0
        self._sizes = {}  # id(node) -> values in the node once its aliases are expanded
        self._open = []  # anchors of the collections being composed (an alias to one of them is recursive)

    def compose_node(self, parent, index):
        if self.check_event(yaml.AliasEvent):
            event = self.peek_event()
            if self.alias_budget <= 0:
                raise _Refused(
                    None,
                    None,
                    f"YAML aliases are not allowed{self.refused_aliases} (found *{event.anchor}); write the values out",
                    event.start_mark,
                )
            if event.anchor in self._open:
                raise _Refused(
                    None,
                    None,
                    f"the alias *{event.anchor} lies inside the value it refers to (a "
                    "structure that contains itself); write the values out",
                    event.start_mark,
                )
            node = super().compose_node(parent, index)
            self._alias_values += self._size(node)
            if self._alias_values > self.alias_budget:
                raise _Refused(
                    None,
                    None,
                    f"the YAML aliases expand to more than {self.alias_budget} values (an "
                    f"alias bomb?), reached at *{event.anchor}; write the values out or use fewer "
                    "aliases",
                    event.start_mark,
                )
            return node
        event = self.peek_event()
        self._open.append(event.anchor)
        try:
            node = super().compose_node(parent, index)
        finally:
            self._open.pop()
        if node.tag not in _PLAIN_TAGS:
            raise _Refused(
                None,
                None,
                f"the tag {_tag_text(node.tag)!r} is not allowed: tgvkit reads plain data "
                "(numbers, strings, true/false, null, lists and mappings); remove the tag",
                node.start_mark,
            )
        return node

    def _size(self, node) -> int:
        key = id(node)
        if key not in self._sizes:
            if isinstance(node, yaml.SequenceNode):
                size = 1 + sum(self._size(item) for item in node.value)
            elif isinstance(node, yaml.MappingNode):
                size = 1 + sum(self._size(k) + self._size(v) for k, v in node.value)
            else:
                size = 1
            self._sizes[key] = size
        return self._sizes[key]

    def construct_mapping(self, node, deep=False):
        if isinstance(node, yaml.MappingNode):
            seen = {}
            for key_node, _ in node.value:
                if not isinstance(key_node, yaml.ScalarNode) or key_node.tag == _TAG + "merge":
                    continue  # complex keys: SafeConstructor reports them; merged keys may be overridden
                key = self.construct_object(key_node)
                line = key_node.start_mark.line + 1
                if key in seen:
                    raise _Refused(
                        None,
                        None,
                        f"key {show(key)} appears twice in one mapping (first on line "
                        f"{seen[key]}); YAML forbids duplicate keys, keep one",
                        key_node.start_mark,
                    )
                seen[key] = line
        return super().construct_mapping(node, deep)

    def construct_yaml_int(self, node):
        text = self.construct_scalar(node).replace("_", "")
        try:
            if text.startswith(("0o", "0x")):
                return int(text[2:], 8 if text[1] == "o" else 16)
            return int(text)
        except ValueError:  # Python's limit of 4300 digits, or an explicit !!int of something else
            raise _Refused(
                None,
                None,
                f"{show(text)} is not an integer tgvkit can read (decimal, 0o octal "
                "or 0x hexadecimal, at most 4300 digits)",
                node.start_mark,
            ) from None


_Loader.add_constructor(_TAG + "int", _Loader.construct_yaml_int)
for _name, _pattern, _first in _CORE:
    _Loader.add_implicit_resolver(_TAG + _name, re.compile(rf"^(?:{_pattern})$"), list(_first))


class _Dumper(yaml.SafeDumper):
    """PyYAML's safe dumper that also quotes the strings YAML 1.2 would read as something else (``'3.5e8'``):
    what it writes reads back the same with :func:`load` and with YAML 1.1 readers."""


for _name, _pattern, _first in _CORE:
    _Dumper.add_implicit_resolver(_TAG + _name, re.compile(rf"^(?:{_pattern})$"), list(_first))


def _message(err: yaml.YAMLError, text: str) -> str:
    """A YAML error on one line: where (line and column) and what is wrong."""
    if isinstance(err, _Refused):
        return f"line {err.problem_mark.line + 1}: {err.problem}"
    if isinstance(err, yaml.MarkedYAMLError):
        mark = err.problem_mark or err.context_mark
        where = f"line {mark.line + 1}, column {mark.column + 1}: " if mark is not None else ""
        what = "; ".join(" ".join(str(part).split()) for part in (err.context, err.problem) if part)
        return f"{where}{what}"
    if isinstance(err, yaml.reader.ReaderError):
        line = text.count("\n", 0, err.position) + 1
        return (
            f"line {line}: the character U+{err.character:04X} is not allowed in YAML (a binary file, or a "
            "control character)"
        )
    return " ".join(str(err).split())


def load(text: str, where: str, *, aliases: int = ALIAS_BUDGET, error: type = ValueError, refused_aliases: str = ""):
    """The data of one YAML document ``text``, read as described in the module's docstring.

    Parameters
    ----------
    text : str
        The YAML text.
    where : str
        What the text is (a file's name, or ``"Scenario.from_yaml: YAML text"``): every message starts with it.
    aliases : int
        How many values aliases may add in all; 0 refuses every alias.
    error : type
        The exception class raised (a ``ValueError`` subclass).
    refused_aliases : str
        With ``aliases=0``: where aliases are refused, as the message's sentence goes on (``" in the database"``).

    Raises
    ------
    ValueError (or ``error``)
        Invalid YAML, a duplicate key, a tag that is not plain data, aliases over the budget, a text nested
        too deeply: ``"{where}: ... line N ..."``.
    """
    if not isinstance(text, str):
        raise TypeError(f"{where} must be YAML text (a str); got {type(text).__name__}")
    loader = None
    try:
        loader = _Loader(text)  # the reader checks the characters here
        loader.alias_budget = aliases
        loader.refused_aliases = refused_aliases
        return loader.get_single_data()
    except _Refused as err:
        raise error(f"{where}: {_message(err, text)}") from None
    except yaml.YAMLError as err:
        raise error(f"{where}: not valid YAML: {_message(err, text)}") from None
    except RecursionError:
        raise error(
            f"{where}: the YAML is nested too deeply to read (lists or mappings inside one another "
            "hundreds of levels deep)"
        ) from None
    finally:
        if loader is not None:
            loader.dispose()


def read(path, owner: str, *, error: type = ValueError) -> str:
    """The text of the YAML file ``path``: UTF-8 (a file that is not, a folder, a file that cannot be read raise
    ``error`` naming ``owner`` and the file; a missing file FileNotFoundError)."""
    path = Path(path)
    if path.is_dir():
        raise error(f"{owner} must be a YAML file, not a folder; got '{path}'")
    if not path.is_file():
        raise FileNotFoundError(f"{owner} must be an existing YAML file; got '{path}'")
    try:
        raw = path.read_bytes()
    except OSError as err:
        raise error(f"{owner}: cannot read '{path}': {err.strerror or err}") from None
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as err:
        raise error(
            f"{owner} must be a UTF-8 text file; got '{path}' (byte 0x{raw[err.start]:02x} at offset "
            f"{err.start} is not UTF-8: a binary file, or text saved in another encoding; save it as "
            "UTF-8)"
        ) from None


def dump(data) -> str:
    """``data`` (plain: dicts, lists, strings, numbers, None) as YAML text that :func:`load` reads back."""
    return yaml.dump(data, Dumper=_Dumper, sort_keys=False)
