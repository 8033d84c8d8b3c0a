"""tgvkit._yaml, the one YAML loader of the inputs: YAML 1.2 scalars, plain data only, no duplicate keys, aliases
within a budget, one-line messages that say where."""

from __future__ import annotations

import math

import pytest

from tgvkit import _yaml


def bomb(levels: int, leaf: str = "1") -> str:
    """A "billion laughs" text: ``levels`` lists of nine aliases of the list before (9**levels values)."""
    names = "abcdefghijklmnop"
    lines = [f"  - &a [{', '.join([leaf] * 9)}]"]
    lines += [f"  - &{names[i]} [{', '.join([f'*{names[i - 1]}'] * 9)}]" for i in range(1, levels)]
    return "speeds:\n" + "\n".join(lines) + "\n"


@pytest.mark.parametrize(
    "text, expected",
    [
        ("3.5e8", 3.5e8),
        ("1e6", 1e6),
        ("-2.5E-3", -2.5e-3),
        (".5", 0.5),
        ("+12", 12),
        ("010", 10),
        ("0o17", 15),
        ("0x1F", 31),
        ("1:30", "1:30"),
        ("yes", "yes"),
        ("off", "off"),
        ("True", True),
        ("false", False),
        ("~", None),
        ("null", None),
        ("", None),
        ("2026-12-21", "2026-12-21"),
        ("1_000", "1_000"),
        ("'3.5e8'", "3.5e8"),
    ],
)
def test_scalars_follow_the_yaml_1_2_core_schema(text, expected):
    got = _yaml.load(f"value: {text}", "test")["value"]
    assert got == expected and type(got) is type(expected)


def test_infinities_and_nan():
    got = _yaml.load("[.inf, -.Inf, .nan]", "test")
    assert got[:2] == [math.inf, -math.inf] and math.isnan(got[2])


@pytest.mark.parametrize(
    "data",
    [
        {
            "name": "3.5e8",
            "other": "1e6",
            "yes": "yes",
            "time": "1:30",
            "n": 3.5e8,
            "small": 1e-9,
            "inf": math.inf,
            "flag": True,
            "none": None,
            "list": [1, 2.5, "010"],
        },
    ],
)
def test_dump_writes_what_load_reads_back(data):
    text = _yaml.dump(data)
    assert "'3.5e8'" in text and "'1e6'" in text and "'yes'" in text  # quoted for YAML 1.2 and 1.1 readers
    assert _yaml.load(text, "test") == data


@pytest.mark.parametrize(
    "text, match",
    [
        (
            "a: 1\nb: 2\na: 3\n",
            r"^where: line 3: key 'a' appears twice in one mapping \(first on line 1\); YAML forbids",
        ),
        ("a: [1, 2\n", r"^where: not valid YAML: line 2, column 1: while parsing a flow sequence; expected ',' or ']'"),
        (
            "a: !!python/object/apply:os.getcwd []\n",
            r"^where: line 1: the tag '!!python/object/apply:os.getcwd' is not allowed: tgvkit reads plain data",
        ),
        ("a: !!python/name:os.system\n", r"the tag '!!python/name:os.system' is not allowed"),
        ("a: !!binary aGVsbG8=\n", r"the tag '!!binary' is not allowed"),
        ("a: !!set {x: null}\n", r"the tag '!!set' is not allowed"),
        ("a: !local 5\n", r"the tag '!local' is not allowed"),
        ("a: !!timestamp 2026-12-21\n", r"the tag '!!timestamp' is not allowed"),
        ("a: &x [1, *x]\n", r"^where: line 1: the alias \*x lies inside the value it refers to"),
        ("a: *nowhere\n", r"not valid YAML: line 1, column 4: found undefined alias 'nowhere'"),
        ("a: 1\n---\nb: 2\n", r"not valid YAML: .*expected a single document"),
        ("a: \x00\n", r"^where: not valid YAML: line 1: the character U\+0000 is not allowed in YAML"),
        ("a: " + "[" * 3000 + "]" * 3000, r"^where: the YAML is nested too deeply"),
        ("a: !!int 0b101\n", r"'0b101' is not an integer tgvkit can read"),
        ("a: " + "1" * 5000 + "\n", r"is not an integer tgvkit can read .*at most 4300 digits"),
    ],
)
def test_refusals_say_where_and_what(text, match):
    with pytest.raises(ValueError, match=match) as info:
        _yaml.load(text, "where")
    assert "\n" not in str(info.value)


def test_aliases_within_the_budget_are_read():
    text = "pad: &k 3.5e8\nrail: {k: *k}\nlayer: &l {E: 1e7, nu: 0.3}\nlayers: [*l, *l, {<<: *l, E: 2e7}]\n"
    got = _yaml.load(text, "test")
    assert got["rail"]["k"] == 3.5e8 and got["layers"][2] == {"E": 2e7, "nu": 0.3}


@pytest.mark.parametrize("levels", [4, 5, 9])
def test_an_alias_bomb_is_refused_while_it_is_composed(levels):
    # 9 levels: 440 bytes, 3.9e8 values once expanded. Refused at the first alias past the budget, before
    # anything is built (the refusal is measured in milliseconds; no timing is asserted here)
    text = bomb(levels)
    assert len(text) < 450
    with pytest.raises(ValueError, match=r"^where: line \d+: the YAML aliases expand to more than 1000 values"):
        _yaml.load(text, "where")
    # three levels add 909 values: within the budget (what reads them then refuses nested lists of numbers)
    assert len(_yaml.load(bomb(3), "where")["speeds"]) == 3


def test_a_budget_of_zero_refuses_every_alias():
    with pytest.raises(ValueError, match=r"^f: line 2: YAML aliases are not allowed here \(found \*k\); write"):
        _yaml.load("a: &k 1\nb: *k\n", "f", aliases=0, refused_aliases=" here")
    assert _yaml.load("a: 1\n", "f", aliases=0) == {"a": 1}


def test_the_caller_chooses_the_error_class():
    class Mine(ValueError):
        pass

    with pytest.raises(Mine, match="key 'a' appears twice"):
        _yaml.load("{a: 1, a: 2}", "f", error=Mine)
    with pytest.raises(TypeError, match="must be YAML text"):
        _yaml.load(b"a: 1", "f")


def test_read_names_the_file(tmp_path):
    binary = tmp_path / "x.yaml"
    binary.write_bytes(b"a: \xff\xfe\x00\n")
    with pytest.raises(ValueError, match=r"^owner must be a UTF-8 text file; got '.*x\.yaml' \(byte 0xff at offset 3"):
        _yaml.read(binary, "owner")
    with pytest.raises(ValueError, match=r"^owner must be a YAML file, not a folder"):
        _yaml.read(tmp_path, "owner")
    with pytest.raises(FileNotFoundError, match=r"^owner must be an existing YAML file"):
        _yaml.read(tmp_path / "missing.yaml", "owner")
