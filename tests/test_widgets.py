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
    i0 = int(np.argmin(np.abs(explorer.data["x"].values)))
    assert explorer.data["rail"][i0] == pytest.approx(ref, rel=1e-2)
    line = explorer.figure.axes[0].lines[0].get_ydata()
    np.testing.assert_allclose(line, explorer.data["rail"] * 1e9)
    assert np.isfinite(explorer.last_update_seconds)


def test_track_explorer_kept_transfer_equals_the_direct_path():
    # the ground transfer kept per speed (it does not depend on the stiffnesses) against the plain
    # wavenumber_ground_response on the same grid, which computes it at every update
    kept = tg.widgets.TrackExplorer()
    kept.update(speed=60.0)
    direct = tg.widgets.TrackExplorer(cache_transfer=False)
    direct._table = kept._table  # the same table: the two paths differ only in the transfer
    computed = kept.transfer_rows_computed
    assert computed == kept.data["rows"]  # the first visit of 60 m/s: every row of its grid
    assert kept.pending(**{**kept.values, "pad_stiffness": 2e8}) is None
    # a softer pad: a grid within the kept one (no new rows); a stiffer pad: a grid reaching farther (only its
    # new rows computed); a soft ballast near the critical speeds: a finer step (a new set of rows)
    for change in ({"pad_stiffness": 2e8}, {"pad_stiffness": 1e9}, {"ballast_stiffness": 1e8}):
        a = kept.update(**change)
        b = direct.update(**kept.values)
        assert a["rows"] == b["rows"]
        for name in ("rail", "ground"):
            np.testing.assert_allclose(a[name], b[name], rtol=0, atol=1e-12 * np.abs(b[name]).max())
        if change == {"pad_stiffness": 2e8}:
            assert kept.transfer_rows_computed == computed
        if change == {"pad_stiffness": 1e9}:
            assert 0 < kept.transfer_rows_computed - computed < a["rows"] / 4
    assert direct.transfer_rows_computed == 0
    # at 20 m/s (far below the critical speeds) the grid is tgvkit.track.default_wavenumbers' own
    import dataclasses

    track = dataclasses.replace(tg.examples.seed000_track(), pad_stiffness=1e9)
    beta, weights, level, _ = kept.grid(track, 20.0)
    ref_beta, ref_weights = tg.track.default_wavenumbers(track, kept.ground, 20.0, x_extent=30.0)
    assert level == 0
    np.testing.assert_array_equal(beta, ref_beta)
    np.testing.assert_array_equal(weights, ref_weights)


def test_track_explorer_status_line_says_what_a_new_speed_costs():
    explorer = tg.widgets.TrackExplorer()
    explorer.widget()
    seen = []
    explorer.status.observe(lambda change: seen.append(change["new"]), names="value")
    explorer.sliders["speed"].value = 60.0  # not visited: the transfer of its rows
    assert seen[0].startswith("computing the ground transfer of") and "at 60 m/s (about" in seen[0]
    assert seen[-1].startswith("updated in")
    seen.clear()
    explorer.sliders["pad_stiffness"].value = 2e8  # its rows are kept: the track solve only
    assert seen[0] == "computing ..." and seen[-1].startswith("updated in")


T2000 = ("T2000 front/rear car", "T2000 front/rear car (trailer wheels)")
QUARTER = "Quarter car 1 (Brussels tram)"


def test_vehicle_explorer_dropdown_redraws_and_a_heavier_wheelset_gives_larger_forces():
    # a small grid and a short list keep the test quick; the physics does not depend on it
    explorer = tg.widgets.VehicleExplorer(
        T2000[1],
        vehicles=T2000 + (QUARTER,),
        pass_by_time=2.0,
        excitation_frequencies=np.linspace(10, 80, 8),
        frequencies=np.linspace(5, 80, 16),
    )
    assert explorer.pending(**explorer.values).startswith(
        "building the ground table and preparing 25 m/s for 3 vehicles (about"
    )
    box = explorer.widget()
    assert set(explorer.sliders) == {"vehicle", "speed"} and len(box.children) == 4
    assert explorer.prepared_speeds == [25.0] and len(explorer.preparation_seconds) == 1
    dropdown = explorer.sliders["vehicle"]
    assert list(dropdown.options) == list(T2000) + [QUARTER] and dropdown.value == T2000[1]
    light = explorer.data
    first_figure = explorer.figure
    seen = []
    explorer.status.observe(lambda change: seen.append(change["new"]), names="value")
    dropdown.value = T2000[0]  # the motor wheels: 1025 kg wheelsets against the trailer's 160 kg
    assert seen[0] == "computing ..." and explorer.prepared_speeds == [25.0]  # a prepared speed: no preparation
    heavy = explorer.data
    assert explorer.figure is not first_figure and heavy["vehicle"] == T2000[0]
    # the same car on other wheelsets: above the wheelset's resonance on the track the force per unit
    # irregularity grows with the unsprung mass, and the ground vibration with it
    high = light["excitation_frequency"] >= 50
    assert np.all(heavy["force_rms"][high] > 2 * light["force_rms"][high])
    assert (
        heavy["ground_velocity_psd"][light["frequency"] >= 50].sum()
        > light["ground_velocity_psd"][light["frequency"] >= 50].sum()
    )
    assert heavy["table_builds"] == 1  # the vehicles share the first ground table
    assert float(heavy["pass_by_time"]) == pytest.approx(float(light["pass_by_time"]))  # the same car: the same span
    force_axis, _, ground_axis = explorer.figure.axes
    np.testing.assert_allclose(force_axis.lines[0].get_ydata(), heavy["force_rms"])
    np.testing.assert_allclose(ground_axis.lines[0].get_ydata(), heavy["ground_velocity_psd"])
    assert force_axis.get_ylabel() == "|P| per unit irregularity [N/m]"
    assert ground_axis.get_xlabel() == "frequency [Hz]" and "[(m/s)2/Hz]" in ground_axis.get_ylabel()
    assert np.isfinite(explorer.last_update_seconds)
    # the result of the scenario's own call, which the explorer only plots
    direct = explorer.scenario.wheel_rail_forces(explorer.values["speed"])
    np.testing.assert_allclose(heavy["force_per_irregularity"], np.abs(direct.values))
    # a quarter car (one wheelset, no span) takes the explorer's pass-by time
    quarter = explorer.update(vehicle=QUARTER)
    assert quarter["wheelsets"] == 1 and quarter["pass_by_time"] == 2.0
    # a new speed: prepared once, for every vehicle of the list, with the status line saying so
    seen.clear()
    explorer.sliders["speed"].value = 45.0
    assert seen[0].startswith("preparing 45 m/s for 3 vehicles (about") and seen[-1].startswith("updated in")
    assert explorer.prepared_speeds == [25.0, 45.0] and len(explorer.preparation_seconds) == 2
    deflections = [k for k in explorer.base._shared if k[0] == "deflection" and k[1] == 45.0]
    stored = explorer.base._shared[deflections[0]]
    for name in T2000:  # the other vehicles at 45 m/s: on the prepared deflections, not recomputed
        explorer.update(vehicle=name)
        assert explorer.base._shared[deflections[0]] is stored
    assert explorer.prepared_speeds == [25.0, 45.0] and explorer.data["table_builds"] == 1


def test_vehicle_explorer_names_come_from_the_database_and_bad_names_list_them():
    explorer = tg.widgets.VehicleExplorer()
    names = explorer.parameters["vehicle"].options
    # the vehicles, then the trains (the consists), in the database's order
    assert names == tuple(tg.database.vehicles()["name"]) + tuple(tg.database.trains()["name"])
    assert "Thalys traction car" in names and "Thalys" in names and explorer.values["vehicle"] == "Mk3 coach"
    with pytest.raises(ValueError, match="unknown vehicle 'Eurostr'; known: .*'Mk3 coach'.*'Thalys traction car'"):
        explorer.update(vehicle="Eurostr")
    with pytest.raises(ValueError, match="unknown vehicle"):
        tg.widgets.VehicleExplorer("no such train")
    assert tg.widgets.VehicleExplorer(vehicles=["Thalys", "Mk3 coach"]).parameters["vehicle"].options == (
        "Thalys",
        "Mk3 coach",
    )
    with pytest.raises(ValueError, match="speed must lie in"):
        explorer.update(speed=500.0)
    assert explorer.data is None and explorer.base is None  # nothing was computed for the refused values


def test_vehicle_explorer_shows_a_train_with_its_wheelsets_and_status_line():
    # a small grid keeps the test quick; the list: a vehicle and the Thalys set
    explorer = tg.widgets.VehicleExplorer(
        "Mk3 coach",
        vehicles=["Mk3 coach", "Thalys"],
        excitation_frequencies=np.linspace(10, 80, 8),
        frequencies=np.linspace(5, 80, 16),
    )
    explorer.widget()
    coach = explorer.data
    assert int(coach["wheelsets"]) == 4 and not bool(coach["train"])
    assert explorer.pending("Thalys", 25.0).startswith("preparing 25 m/s for the train Thalys (26 wheelsets) (about")
    seen = []
    explorer.status.observe(lambda change: seen.append(change["new"]), names="value")
    explorer.sliders["vehicle"].value = "Thalys"
    assert seen[0].startswith("preparing 25 m/s for the train Thalys (26 wheelsets)") and seen[-1].startswith(
        "updated in"
    )
    data = explorer.data
    assert data["vehicle"] == "Thalys" and bool(data["train"]) and int(data["wheelsets"]) == 26
    assert data["force_per_irregularity"].shape == (8, 26) and np.all(data["force_rms"] > 0)
    psd = data["ground_velocity_psd"].values
    assert psd.shape == (16,) and np.all(np.isfinite(psd)) and np.all(psd > 0)
    # the train's pass-by time: its wheelset span over the speed
    train = tg.database.train("Thalys")
    assert float(data["pass_by_time"]) == pytest.approx(train.length / 25.0)
    # the figure shows the train: its rms force and its ground PSD
    force_axis, _, ground_axis = explorer.figure.axes
    assert force_axis.get_title().startswith("the train Thalys at 25 m/s (rms over 26 wheelsets)")
    np.testing.assert_allclose(force_axis.lines[0].get_ydata(), data["force_rms"])
    np.testing.assert_allclose(ground_axis.lines[0].get_ydata(), psd)
    # the explorer plots the train's own scenario's results
    direct = explorer.scenario.wheel_rail_forces(25.0)
    np.testing.assert_allclose(data["force_per_irregularity"], np.abs(direct.values))
    assert explorer.scenario.train.number_of_wheelsets == 26
    # back to the coach: its speed is prepared (the train's preparation did not touch the vehicles')
    assert explorer.pending("Mk3 coach", 25.0) is None and explorer.prepared == [("vehicles", 25.0), ("Thalys", 25.0)]
    again = explorer.update(vehicle="Mk3 coach")
    np.testing.assert_allclose(again["ground_velocity_psd"], coach["ground_velocity_psd"], rtol=1e-12)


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
    with pytest.raises(ValueError, match="must be a number"):
        tg.widgets.SoilExplorer().update(thickness="deep")


def test_an_explorer_keeps_what_it_shows(tmp_path):
    """After update(): the figure drawn (the one the widget shows), its file at 150 dpi, the slider values, and
    the data behind the figure as a labelled Dataset."""
    import xarray as xr
    from PIL import Image

    explorer = tg.widgets.SoilExplorer()
    assert explorer.figure is None
    data = explorer.update(youngs_modulus=60e6, thickness=3.0)
    assert isinstance(data, xr.Dataset) and data is explorer.data
    assert explorer.values == {"youngs_modulus": 60e6, "thickness": 3.0}
    assert data.attrs["explorer_youngs_modulus"] == 60e6
    assert data["phase_velocity"].attrs["units"] == "m s-1" and data["frequency"].attrs["units"] == "Hz"
    lines = explorer.figure.axes[0].lines
    np.testing.assert_allclose(lines[0].get_ydata(), data["phase_velocity"].isel(mode=0))
    assert tg.plotting.problems(explorer.figure) == []
    path = explorer.savefig(tmp_path / "soil.png")
    with Image.open(path) as im:
        assert im.info["dpi"][0] == pytest.approx(150, abs=0.5)
    first = explorer.figure
    explorer.update(thickness=4.0)
    assert explorer.figure is not first and "4 m thick" in explorer.figure.axes[0].get_title()
    # the widget draws with an update of its own
    shown = explorer.figure
    explorer.widget()
    assert explorer.figure is not shown and explorer.values["thickness"] == 4.0
    # an explorer saved before any update draws its defaults first
    track = tg.widgets.TrackExplorer()
    track.savefig(tmp_path / "track.png")
    assert track.data["rail"].attrs["units"] == "m N-1" and track.data["x"].attrs["units"] == "m"
    assert tg.plotting.problems(track.figure) == []
