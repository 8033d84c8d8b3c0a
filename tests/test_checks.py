"""tg.checks: a study's checks as a table, which checks apply to which inputs, and the strict mode."""

import dataclasses

import numpy as np
import pandas as pd
import pytest

import tgvkit as tg


def test_table_says_what_applies_to_other_inputs(tmp_path):
    checks = tg.checks.Checks("own site", source_inputs=False)
    assert not checks.add(
        "the paper's trend", False, computed=[1.0, 2.0], expected="falls", source="[Kouroussis2012] Fig. 5"
    )
    assert checks.add("static equilibrium", True, computed=79223.0, expected="m g", source="Newton", scope="model")
    assert checks.within("a tolerance", 1.005, 1.0, rel=0.01, source="closed form", scope="model")
    assert not checks.within("outside it", 1.02, 1.0, rel=0.01, source="closed form", scope="model")
    table = checks.finish(tmp_path / "checks.csv")  # report mode: no error, though a check fails
    assert list(table["applies"]) == [False, True, True, True]
    assert list(table["holds"]) == [False, True, True, False]
    assert list(checks.failed()["check"]) == ["outside it"]
    back = pd.read_csv(tmp_path / "checks.csv")
    assert list(back.columns) == ["check", "expected", "source", "computed", "holds", "scope", "applies"]
    assert back.loc[0, "computed"] == "[1, 2]" and back.loc[1, "computed"] == "7.922e+04"
    assert back.loc[2, "expected"] == "1 within 0.01 relative"


def test_strict_mode_lists_the_checks_that_fail():
    checks = tg.checks.Checks("source", source_inputs=True, mode="strict")
    checks.add("holds", True, computed=1, expected=1, source="s")
    checks.add("PPV falls with distance", False, computed=[3.0, 4.0], expected="falls", source="[Kouroussis2012]")
    with pytest.raises(
        tg.checks.ChecksFailed,
        match=r"1 of 2 checks failed: PPV falls with distance \(computed "
        r"\[3, 4\], expected falls, \[Kouroussis2012\]\)",
    ):
        checks.finish()
    # a source statement that fails on other inputs does not apply there: strict mode passes
    other = tg.checks.Checks("own site", source_inputs=False, mode="strict")
    other.add("PPV falls with distance", False, computed=[3.0, 4.0], expected="falls", source="[Kouroussis2012]")
    assert len(other.finish()) == 1


def test_bad_arguments_are_refused():
    with pytest.raises(ValueError, match="mode must be one of"):
        tg.checks.Checks("x", source_inputs=True, mode="loud")
    checks = tg.checks.Checks("x", source_inputs=True)
    with pytest.raises(ValueError, match="scope must be one of"):
        checks.add("a", True, computed=1, expected=1, source="s", scope="paper")
    with pytest.raises(ValueError, match="non-empty sentence"):
        checks.add(" ", True, computed=1, expected=1, source="s")
    with pytest.raises(ValueError, match="give rel or abs"):
        checks.within("a", 1.0, 1.0, source="s")
    assert not checks.within("shapes that do not broadcast", [1.0, 2.0], [1.0, 2.0, 3.0], abs=1.0, source="s")


def test_is_source_compares_parameters_not_identity():
    track = tg.examples.seed000_track()
    assert tg.checks.is_source(tg.study.track("seed000"), track)
    assert tg.checks.is_source(tg.study.track(tg.study.to_plain(track)), track)  # the same track as a dict
    assert not tg.checks.is_source(dataclasses.replace(track, pad_stiffness=1e8), track)
    assert tg.checks.is_source([25.0, 83.0], [25.0, 83.0 * (1 + 1e-12)])
    assert not tg.checks.is_source([25.0], [25.0, 83.0])
    assert not tg.checks.is_source(None, track) and tg.checks.is_source(None, None)
    assert tg.checks.is_source("report", "report") and not tg.checks.is_source("a", "b")


def test_long_arrays_are_summarised():
    checks = tg.checks.Checks("x", source_inputs=True)
    checks.within("many values", np.linspace(1.0, 2.0, 50), np.linspace(1.0, 2.0, 50), rel=1e-9, source="s")
    row = checks.table().iloc[0]
    assert row["computed"] == "50 values in [1, 2]" and row["expected"] == "50 values in [1, 2] within 1e-09 relative"
