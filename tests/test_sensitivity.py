"""tg.sensitivity: the trend symbols of [Kouroussis2012] Table 9, their directions and a recomputed table."""

from __future__ import annotations

import pandas as pd
import pytest

import tgvkit as tg

S = tg.sensitivity


def test_trend_thresholds():
    # |r - 1| <= 5 %: no effect; up to 25 %: light; beyond: high (the edges belong to the lower class: 1.25 and 0.75
    # are exact in binary, 1.05 is not)
    cases = {
        1.0: "–",
        1.049: "–",
        0.951: "–",
        1.06: "↑",
        1.25: "↑",
        1.26: "⇑",
        0.94: "↓",
        0.75: "↓",
        0.74: "⇓",
        0.0: "⇓",
    }
    for ratio, symbol in cases.items():
        assert S.trend(ratio) == symbol, ratio
    assert S.trend(1.08, threshold=0.1) == "–" and S.trend(1.3, high=0.5) == "↑"
    assert S.trend(0.75, threshold=0.25, high=0.5) == "–"
    assert [S.trend_sign(r) for r in (0.9, 1.02, 1.3)] == [-1, 0, 1]
    with pytest.raises(ValueError, match="threshold must be below high"):
        S.trend(1.1, threshold=0.3, high=0.2)
    with pytest.raises(ValueError, match="ratio must be >= 0"):
        S.trend(-1.0)


def test_symbol_sign_and_agreement():
    assert [S.symbol_sign(s) for s in ("⇑", "↑ (+40 %, text)", "–", "∼", "↓", "⇓", "?(up)", "?(down)", "?", "")] == [
        1,
        1,
        0,
        0,
        -1,
        -1,
        1,
        -1,
        None,
        None,
    ]
    assert S.agreement(1.5, "?(up)") == "yes" and S.agreement(0.8, "↑") == "no"
    # no effect against a lost glyph that carries a direction: possibly the paper's "poor sensibility"
    assert S.agreement(1.01, "?(up)") == "possibly" and S.agreement(1.01, "↑") == "no"
    assert S.agreement(1.3, "?") == "" and S.agreement(1.0, "∼") == "yes"


def test_trend_table_by_hand():
    results = pd.DataFrame(
        {"ppv": [1.0, 1.6, 2.0, 1.95], "deflection": [1.0, 0.5, 1.0, 1.02]},
        index=pd.MultiIndex.from_tuples(
            [("pad", "soft"), ("pad", "stiff"), ("mass", "light"), ("mass", "heavy")], names=["parameter", "case"]
        ),
    )
    table = S.trend_table(
        results,
        {"pad": ("soft", "stiff"), "mass": ("light", "heavy")},
        {"PPV": "ppv", "rail deflection": "deflection"},
        reference={"pad": {"PPV": "?(up)", "rail deflection": "↓"}, "mass": {"PPV": "–"}},
    )
    assert list(table.columns) == [
        "low",
        "high",
        "PPV ratio",
        "PPV trend",
        "PPV reference",
        "PPV agrees",
        "rail deflection ratio",
        "rail deflection trend",
        "rail deflection reference",
        "rail deflection agrees",
    ]
    assert table.loc["pad", "PPV ratio"] == pytest.approx(1.6) and table.loc["pad", "PPV trend"] == "⇑"
    assert table.loc["pad", "rail deflection trend"] == "⇓" and table.loc["pad", "rail deflection agrees"] == "yes"
    assert table.loc["mass", "PPV ratio"] == pytest.approx(0.975) and table.loc["mass", "PPV agrees"] == "yes"
    assert table.loc["mass", "rail deflection reference"] == "" and table.loc["mass", "rail deflection agrees"] == ""
    with pytest.raises(ValueError, match=r"no row \('pad', 'medium'\)"):
        S.trend_table(results, {"pad": ("soft", "medium")}, {"PPV": "ppv"})
    with pytest.raises(ValueError, match="no column"):
        S.trend_table(results, {"pad": ("soft", "stiff")}, {"PPV": "kb"})
