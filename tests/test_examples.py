"""The named examples: tg.examples.track(name) and tg.examples.ground(name)."""

import pytest

import tgvkit as tg
from tgvkit import examples


@pytest.mark.parametrize(
    "name, function",
    [
        ("seed000", examples.seed000_track),
        ("lateral", examples.lateral_track),
        ("torsional", examples.torsional_track),
        ("seed000_track", examples.seed000_track),
        ("lateral_track", examples.lateral_track),
        ("torsional_track", examples.torsional_track),
        ("Seed 000", examples.seed000_track),
        ("  LATERAL ", examples.lateral_track),
        ("Torsional Track", examples.torsional_track),
    ],
)
def test_track_by_name(name, function):
    track = tg.examples.track(name)
    assert type(track) is type(function())
    assert track == function()


@pytest.mark.parametrize("name", ["seed000", "seed000_ground", "SEED 000", " Seed000_Ground"])
def test_ground_by_name(name):
    assert tg.examples.ground(name) == examples.seed000_ground()


def test_the_examples_differ():
    # each name gives its own example, not the first one
    assert len({type(tg.examples.track(n)) for n in ("seed000", "lateral", "torsional")}) == 3


@pytest.mark.parametrize(
    "function, name, listed",
    [
        (tg.examples.track, "slab", ["'seed000'", "'lateral'", "'torsional'", "seed000_track", "torsional_track"]),
        (tg.examples.track, "seed000_ground", ["'seed000'", "lateral_track"]),
        (tg.examples.track, "winkler", ["'seed000'"]),
        (tg.examples.ground, "lateral", ["'seed000'", "seed000_ground"]),
        (tg.examples.ground, "", ["'seed000'"]),
    ],
)
def test_unknown_name_lists_the_available_ones(function, name, listed):
    with pytest.raises(ValueError, match="unknown example") as info:
        function(name)
    message = str(info.value)
    assert repr(name) in message
    for item in listed:
        assert item in message


def test_name_must_be_a_string():
    with pytest.raises(TypeError, match="track name must be a string"):
        tg.examples.track(None)
    with pytest.raises(TypeError, match="ground name must be a string"):
        tg.examples.ground(0)
