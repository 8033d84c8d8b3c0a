"""Interactive explorers (issue 14, item 3): the callbacks driven from pytest, the figures they hold."""

from __future__ import annotations

import numpy as np
import pytest

import tgvkit as tg

pytest.importorskip("ipywidgets")


@pytest.fixture(autouse=True)
def agg(monkeypatch):
    import matplotlib

    matplotlib.use("Agg")


def test_track_explorer_sliders_redraw_and_follow_the_physics():
    explorer = tg.widgets.TrackExplorer()
    box = explorer.widget()
    assert len(box.children) == 5 and set(explorer.sliders) == {"speed", "pad_stiffness", "ballast_stiffness"}
    before = explorer.data["rail"].copy()
    first_figure = explorer.figure
    explorer.sliders["ballast_stiffness"].value = 1e8  # a softer ballast: more rail deflection
    assert explorer.figure is not first_figure and explorer.values["ballast_stiffness"] == 1e8
    assert explorer.data["rail"].max() > before.max()
    # the same as the plain call on the changed track (the explorer's table is only an interpolation of it)
    import dataclasses

    track = dataclasses.replace(tg.examples.seed000_track(), ballast_stiffness=1e8)
    ref = tg.track.moving_load(track, tg.examples.seed000_ground(), 40.0, x=[0.0])["rail"].values[0].real
    i0 = int(np.argmin(np.abs(explorer.data["x"])))
    assert explorer.data["rail"][i0] == pytest.approx(ref, rel=1e-2)
    line = explorer.figure.axes[0].lines[0].get_ydata()
    np.testing.assert_allclose(line, explorer.data["rail"] * 1e9)
    assert np.isfinite(explorer.last_update_seconds)


def test_soil_explorer_stiffer_top_layer_raises_the_critical_speed():
    explorer = tg.widgets.SoilExplorer()
    explorer.widget()
    soft = explorer.data["critical_speed"]
    explorer.sliders["youngs_modulus"].value = 60e6
    assert explorer.data["critical_speed"] > soft
    assert explorer.data["phase_velocity"].shape == (40, 3)
    assert explorer.figure.axes[0].get_ylabel() == "phase velocity [m/s]"


def test_bad_slider_values_are_refused():
    with pytest.raises(ValueError, match="speed must lie in"):
        tg.widgets.TrackExplorer().update(speed=1e4)
    with pytest.raises(ValueError, match="unknown parameters"):
        tg.widgets.SoilExplorer().update(depth=3.0)
