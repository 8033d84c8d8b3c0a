"""Parameter sweeps (issue 14, item 1): the grid's order, failures, resuming, one ground table per ground,
and the same result from local processes, this process and a dask.distributed cluster."""

from __future__ import annotations

import dataclasses
import os

import numpy as np
import pytest

import tgvkit as tg
from tgvkit import sweep


def deflection_function():
    """A sweepable function (defined here, so that it is pickled by value for the workers)."""

    def deflection(speed, pad_stiffness):
        if speed > 100:
            raise ValueError(f"no such train: {speed} m/s")
        track = dataclasses.replace(tg.examples.seed000_track(), pad_stiffness=pad_stiffness)
        return tg.track.moving_load(track, None, speed, x=[0.0, 1.0])["rail"]

    return deflection


def numba_threads_function():
    """A case that reports the Numba threads its task runs with (pickled by value, as above)."""

    def threads(case):
        import numba

        return float(numba.get_num_threads())

    return threads


GRID = {"pad_stiffness": [3.5e8, 1e8], "speed": [40.0, 20.0, 200.0]}


def direct(pad, speed):
    track = dataclasses.replace(tg.examples.seed000_track(), pad_stiffness=pad)
    return tg.track.moving_load(track, None, speed, x=[0.0, 1.0])["rail"].values


@pytest.fixture(scope="module")
def local():
    with pytest.warns(sweep.SweepWarning, match="2 of 6 cases failed"):
        return sweep.run(deflection_function(), GRID, processes=2, progress=False)


def test_grid_order_and_values(local):
    assert local["rail"].dims == ("pad_stiffness", "speed", "x")
    assert list(local.pad_stiffness.values) == GRID["pad_stiffness"]  # the grid's order, not sorted
    assert list(local.speed.values) == GRID["speed"]
    for i, pad in enumerate(GRID["pad_stiffness"]):
        for j, speed in enumerate(GRID["speed"][:2]):
            np.testing.assert_array_equal(local["rail"].values[i, j], direct(pad, speed))


def test_failures_are_recorded(local):
    assert local.failed.values.tolist() == [[False, False, True], [False, False, True]]
    assert "no such train: 200.0 m/s" in str(local.error.values[0, 2])
    assert local.error.values[0, 0] == ""
    assert np.isnan(local["rail"].values[:, 2]).all()
    assert local.attrs["sweep_failures"] == 2


def test_in_process_and_on_a_dask_cluster_agree(local, tmp_path):
    distributed = pytest.importorskip("distributed")
    with pytest.warns(sweep.SweepWarning):
        here = sweep.run(deflection_function(), GRID, processes=0, progress=False)
    np.testing.assert_array_equal(here["rail"].values, local["rail"].values)
    with (
        distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster,
        distributed.Client(cluster) as client,
    ):
        with pytest.warns(sweep.SweepWarning):
            remote = sweep.run(deflection_function(), GRID, client=client, progress=False)
        # a scheduler address works as well
        with pytest.warns(sweep.SweepWarning):
            by_address = sweep.run(deflection_function(), GRID, client=cluster.scheduler_address, progress=False)
        # each task's kernels get its host's cores divided by the task slots there (two workers, one each)
        threads = sweep.run(numba_threads_function(), {"case": [0, 1, 2, 3]}, client=client, progress=False)
        # a finished sweep run again on the cluster computes nothing; an interrupted one only what is missing
        calls = tmp_path / "calls"
        calls.mkdir()
        grid = {"speed": [10.0, 20.0], "pad_stiffness": [1e8]}
        first = sweep.run(counting_function(calls), grid, client=client, out=tmp_path / "out", progress=False)
        again = sweep.run(counting_function(calls), grid, client=client, out=tmp_path / "out", progress=False)
        (tmp_path / "out" / f"{sweep.case_name(['speed', 'pad_stiffness'], [20.0, 1e8])}.nc").unlink()
        third = sweep.run(
            counting_function(calls), grid, client=cluster.scheduler_address, out=tmp_path / "out", progress=False
        )
    assert first.attrs["sweep_cases_computed"] == 2 and again.attrs["sweep_cases_computed"] == 0
    assert third.attrs["sweep_cases_computed"] == 1 and third.attrs["sweep_cases_reused"] == 1
    assert sorted(p.name.rsplit("-", 2)[0] for p in calls.iterdir()) == [
        "10.0-100000000.0",
        "20.0-100000000.0",
        "20.0-100000000.0",
    ]
    np.testing.assert_array_equal(third["value"].values, first["value"].values)
    assert threads["result"].values.tolist() == [max(1, (os.cpu_count() or 1) // 2)] * 4
    np.testing.assert_array_equal(remote["rail"].values, local["rail"].values)
    np.testing.assert_array_equal(by_address["rail"].values, local["rail"].values)
    assert remote.error.values.tolist() == local.error.values.tolist()


def test_restart_computes_only_what_is_missing(tmp_path):
    calls = tmp_path / "calls"
    calls.mkdir()

    def counted(speed, pad_stiffness):
        (calls / f"{speed}-{pad_stiffness}").write_text("x")
        return deflection_function()(speed, pad_stiffness)

    grid = {"speed": [20.0, 30.0], "pad_stiffness": [1e8, 2e8]}
    first = sweep.run(
        counted, {"speed": [20.0], "pad_stiffness": [1e8, 2e8]}, out=tmp_path / "out", processes=0, progress=False
    )
    assert len(list(calls.iterdir())) == 2 and len(list((tmp_path / "out").glob("*.nc"))) == 2
    second = sweep.run(counted, grid, out=tmp_path / "out", processes=0, progress=False)
    assert len(list(calls.iterdir())) == 4  # only the two new cases ran
    np.testing.assert_array_equal(second["rail"].values[0], first["rail"].values[0])
    assert second.attrs["sweep_cases_reused"] == 2 and second.attrs["sweep_cases_computed"] == 2

    def broken(speed, pad_stiffness):
        raise RuntimeError("another function")

    # another function: its cases are not taken from the files of the first (probe sw_resume_changed_function):
    # with no case of its own there, the run refuses, saying what made them; fresh=True computes them; its
    # failures are not written, the files stay the first function's
    with pytest.raises(
        sweep.SweepStale,
        match=r"no case file in .* is one of this sweep's \(function .*broken.*"
        r"4 by function .*counted, tgvkit .*fresh=True",
    ):
        sweep.run(broken, grid, out=tmp_path / "out", processes=0, progress=False)
    assert len(list(calls.iterdir())) == 4
    with pytest.warns(sweep.SweepWarning, match="4 of 4 cases failed"):
        third = sweep.run(broken, grid, out=tmp_path / "out", processes=0, progress=False, fresh=True)
    assert third.failed.values.all() and "another function" in str(third.error.values[0, 0])
    fourth = sweep.run(counted, grid, out=tmp_path / "out", processes=0, progress=False)
    assert len(list(calls.iterdir())) == 4 and fourth.attrs["sweep_cases_reused"] == 4


def test_scenario_sweep_builds_one_table_per_ground():
    study = tg.Scenario("Mk3 coach", "seed000", "seed000", speeds=[25.0])
    grid = {"pad_stiffness": [2e8, 3.5e8], "speed": [20.0, 30.0]}
    ds = sweep.run(study, grid, quantity="moving_load", x=[0.0], processes=0, progress=False)
    assert ds.attrs["table_builds"] == 1
    track = dataclasses.replace(tg.examples.seed000_track(), pad_stiffness=2e8)
    ref = tg.track.moving_load(track, tg.examples.seed000_ground(), 30.0, x=[0.0])["rail"].values
    np.testing.assert_allclose(ds["rail"].values[0, 1], ref, rtol=2e-3)  # the table's interpolation
    # two grounds (the top layer's modulus), in two worker processes: one table each
    two = sweep.run(
        study,
        {"layer1_youngs_modulus": [30e6, 60e6], "speed": [20.0]},
        quantity="moving_load",
        x=[0.0],
        processes=2,
        progress=False,
    )
    assert two.attrs["table_builds"] == 2
    assert not two.failed.any()


def test_scenario_parameters():
    study = tg.Scenario(
        "Mk3 coach", "seed000", "seed000", speeds=[25.0], irregularity={"model": "aar", "track_class": 4}
    )
    changed, speed = sweep.scenario_changes(
        study,
        speed=30.0,
        ballast_stiffness=2e8,
        layer1_thickness=3.0,
        base_loss_factor=0.05,
        irregularity_track_class=5,
        vehicle="Mk3 coach",
    )
    assert speed == 30.0 and changed.track.ballast_stiffness == 2e8
    assert changed.ground.layers[0].thickness == 3.0 and changed.ground.base.loss_factor == 0.05
    assert changed.irregularity == {"model": "aar", "track_class": 5}
    with pytest.raises(ValueError, match="unknown scenario parameter 'pad'"):
        sweep.scenario_changes(study, pad=1.0)
    with pytest.raises(ValueError, match="unknown ground parameter 'layer7_thickness'"):
        sweep.scenario_changes(study, layer7_thickness=1.0)


def test_bad_grids():
    f = deflection_function()
    with pytest.raises(TypeError, match="non-empty dict"):
        sweep.run(f, {}, progress=False)
    with pytest.raises(ValueError, match="repeats a value"):
        sweep.run(f, {"speed": [1.0, 1.0], "pad_stiffness": [1e8]}, progress=False)
    with pytest.raises(ValueError, match="needs quantity="):
        sweep.run(tg.Scenario("Mk3 coach", "seed000", None, speeds=[25.0]), {"speed": [20.0]}, progress=False)
    with pytest.raises(TypeError, match="must be callable"):
        sweep.run(42, {"speed": [20.0]}, progress=False)


def test_notebook_sweep_from_the_command_line(tmp_path, monkeypatch):
    # python -m tgvkit sweep on notebook 02 over three pad stiffnesses (fast): three executed notebooks, one
    # combined netCDF, one CSV of the scalar results; a stiffer pad raises the critical speed
    pytest.importorskip("papermill")
    import pandas as pd

    from tgvkit import cli

    monkeypatch.setenv("MPLBACKEND", "Agg")
    notebook = cli.notebook_folder() / "02_speed_sweep.ipynb"
    status = cli.main(
        [
            "sweep",
            str(notebook),
            "--param",
            "pad_stiffness=1e8,3.5e8,1e9",
            "--param",
            "fast=true",
            "--out",
            str(tmp_path / "out"),
            "--jobs",
            "2",
        ]
    )
    assert status == 0
    executed = sorted((tmp_path / "out").glob("*/02_speed_sweep.ipynb"))
    assert len(executed) == 3
    table = pd.read_csv(tmp_path / "out" / "sweep.csv")
    assert table["pad_stiffness"].tolist() == [1e8, 3.5e8, 1e9]
    assert table["critical_speed"].is_monotonic_increasing and table["error"].isna().all()
    combined = tg.io.load(tmp_path / "out" / "sweep.nc")
    assert combined["amplification"].dims[:2] == ("pad_stiffness", "fast")


def test_notebook_sweep_refuses_unknown_parameters(tmp_path, capsys):
    from tgvkit import cli

    notebook = cli.notebook_folder() / "02_speed_sweep.ipynb"
    assert cli.main(["sweep", str(notebook), "--param", "pad=1,2", "--out", str(tmp_path)]) == 2
    assert "has no parameter 'pad'" in capsys.readouterr().err
    assert cli.main(["sweep", str(notebook), "--param", "pad_stiffness", "--out", str(tmp_path)]) == 2
    assert sweep.parse_values("1e8,3, [5.0, 10.0],true,Mk3 coach") == [1e8, 3, [5.0, 10.0], True, "Mk3 coach"]


def test_a_sweep_killed_midway_resumes_with_the_missing_cases(tmp_path):
    # a case that kills its process (os._exit, as an out-of-memory kill would) ends the run; the cases
    # finished before it are on disk, and a run with the same out computes only the others
    import subprocess
    import sys
    import textwrap

    # the same function in both runs (the same script): the kill is switched off by a file
    calls = tmp_path / "calls"
    calls.mkdir()
    kill = tmp_path / "kill"
    kill.write_text("x")
    script = tmp_path / "study.py"
    script.write_text(
        textwrap.dedent(f"""
        import os, pathlib
        import tgvkit as tg
        from tgvkit import sweep

        def case(speed, pad_stiffness):
            pathlib.Path({str(calls)!r}, f"{{speed}}-{{pad_stiffness}}").write_text("x")
            if speed == 30.0 and pad_stiffness == 2e8 and pathlib.Path({str(kill)!r}).exists():
                os._exit(3)
            return tg.track.moving_load(tg.examples.seed000_track(), None, speed, x=[0.0])["rail"]

        result = sweep.run(case, {{"speed": [20.0, 30.0], "pad_stiffness": [1e8, 2e8]}},
                           out={str(tmp_path / "out")!r}, processes=0, progress=False)
        assert not result.failed.values.any() and result.attrs["sweep_cases_reused"] == 3
    """)
    )
    run = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=300)
    assert run.returncode == 3, run.stderr
    done = sorted(p.name for p in calls.iterdir())
    assert done == ["20.0-100000000.0", "20.0-200000000.0", "30.0-100000000.0", "30.0-200000000.0"]
    assert len(list((tmp_path / "out").glob("*.nc"))) == 3  # the killed case wrote nothing
    for p in calls.iterdir():
        p.unlink()
    kill.unlink()
    run = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    assert sorted(p.name for p in calls.iterdir()) == ["30.0-200000000.0"]  # only the missing case ran


def test_the_study_layer_does_not_import_the_command_line():
    # sweep -> cli was an import cycle (cli imports sweep for its sweep command); the batch kernels'
    # environment lives in tgvkit._jupyter, below both
    import subprocess
    import sys

    code = (
        "import sys, tgvkit.sweep as s, tgvkit._jupyter as j; "
        "assert 'tgvkit.cli' not in sys.modules, 'tgvkit.cli imported'; "
        "assert s.BATCH_ENVIRONMENT is j.BATCH_ENVIRONMENT and j.BATCH_ENVIRONMENT['TGVKIT_PROGRESS'] == '0'"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    from tgvkit import cli

    assert cli.BATCH_ENVIRONMENT is sweep.BATCH_ENVIRONMENT


def test_progress_goes_through_the_project_bar(monkeypatch):
    # the sweep's bar is tgvkit.progress_bars.bar (drawn after 2 s, off with TGVKIT_PROGRESS=0, blanked in a
    # saved notebook), over the cases this call computes; progress=False asks for none
    from tgvkit import progress_bars

    calls = []

    def bar(total=None, *, desc, unit="it", disable=False):
        calls.append({"total": total, "desc": desc, "unit": unit, "disable": disable})
        return progress_bars._Quiet()

    monkeypatch.setattr(progress_bars, "bar", bar)
    sweep.run(lambda case: float(case), {"case": [1, 2, 3]}, processes=0)
    sweep.run(lambda case: float(case), {"case": [1, 2]}, processes=0, progress=False)
    assert calls == [
        {"total": 3, "desc": "sweep", "unit": "case", "disable": False},
        {"total": 2, "desc": "sweep", "unit": "case", "disable": True},
    ]


def counting_function(calls):
    """A cheap case that leaves a file in ``calls`` per call (pickled by value, as above)."""

    def case(speed, pad_stiffness):
        import pathlib
        import uuid

        import xarray as xr

        # one file per call, whichever process makes it (a dask worker may compute a case twice)
        pathlib.Path(calls, f"{speed}-{pad_stiffness}-{os.getpid()}-{uuid.uuid4().hex}").write_text("x")
        return xr.DataArray([speed, pad_stiffness * 1e-8], dims="part", name="value")

    return case


@pytest.mark.parametrize("processes", [2, 0, None])
def test_rerun_of_a_finished_sweep_computes_nothing(tmp_path, processes):
    # probe sw_resume_all_done_processes: processes=2 failed with ZeroDivisionError (min(processes, 0 tasks)
    # worker processes)
    calls = tmp_path / "calls"
    calls.mkdir()
    grid = {"speed": [10.0, 20.0], "pad_stiffness": [1e8, 2e8]}
    first = sweep.run(counting_function(calls), grid, out=tmp_path / "out", processes=processes, progress=False)
    assert len(list(calls.iterdir())) == 4
    assert first.attrs["sweep_cases_computed"] == 4 and first.attrs["sweep_cases_reused"] == 0
    for p in calls.iterdir():
        p.unlink()
    again = sweep.run(counting_function(calls), grid, out=tmp_path / "out", processes=processes, progress=False)
    assert list(calls.iterdir()) == []
    assert again.attrs["sweep_cases_computed"] == 0 and again.attrs["sweep_cases_reused"] == 4
    np.testing.assert_array_equal(again["value"].values, first["value"].values)
    # an interrupted one (a case file lost) computes only the missing case
    (tmp_path / "out" / f"{sweep.case_name(['speed', 'pad_stiffness'], [20.0, 1e8])}.nc").unlink()
    third = sweep.run(counting_function(calls), grid, out=tmp_path / "out", processes=processes, progress=False)
    assert [p.name.rsplit("-", 2)[0] for p in calls.iterdir()] == ["20.0-100000000.0"]
    assert third.attrs["sweep_cases_computed"] == 1 and third.attrs["sweep_cases_reused"] == 3
    np.testing.assert_array_equal(third["value"].values, first["value"].values)


def test_out_must_be_a_folder_that_can_be_written(tmp_path):
    # probe sw_out_int, sw_out_is_file, sw_out_inside_file, sw_out_unwritable: errors from pathlib or mkdir
    # that named neither out nor the rule
    f = counting_function(tmp_path)
    grid = {"speed": [1.0], "pad_stiffness": [1e8]}
    with pytest.raises(TypeError, match=r"sweep.run: out must be a folder path .* got 5 \(int\)"):
        sweep.run(f, grid, out=5, processes=0, progress=False)
    existing = tmp_path / "existing.nc"
    existing.write_text("keep me")
    with pytest.raises(ValueError, match="sweep.run: out .*existing.nc' is an existing file, not a folder"):
        sweep.run(f, grid, out=existing, processes=0, progress=False)
    with pytest.raises(ValueError, match="lies inside the file .*existing.nc'"):
        sweep.run(f, grid, out=existing / "cases", processes=0, progress=False)
    assert existing.read_text() == "keep me"
    if os.path.isdir("/proc/self"):
        with pytest.raises(ValueError, match="out '/proc/sweep-out' cannot be made or written .*; give a folder"):
            sweep.run(f, grid, out="/proc/sweep-out", processes=0, progress=False)
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(("1.0", "case"))]  # nothing ran


# -- never stale results: a case file is reused only for the same work and grid point ---------------------------------


def test_another_function_recomputes(tmp_path):
    # probe sw_resume_changed_function: [2, 4] of the old function returned for [3, 6]
    grid = {"speed": [1.0, 2.0]}
    first = sweep.run(lambda speed: 2 * speed, grid, out=tmp_path, processes=0, progress=False)
    assert first["result"].values.tolist() == [2.0, 4.0]
    with pytest.raises(sweep.SweepStale, match="2 by function .*<lambda>"):
        sweep.run(lambda speed: 3 * speed, grid, out=tmp_path, processes=0, progress=False)
    second = sweep.run(lambda speed: 3 * speed, grid, out=tmp_path, processes=0, progress=False, fresh=True)
    assert second["result"].values.tolist() == [3.0, 6.0]
    assert second.attrs["sweep_cases_computed"] == 2 and second.attrs["sweep_cases_replaced"] == 2
    # what the function captures is its work too
    factor = 3.0
    captured = sweep.run(lambda speed: factor * speed + 1, grid, out=tmp_path, processes=0, progress=False, fresh=True)
    factor = 4.0
    with pytest.raises(sweep.SweepStale):
        sweep.run(lambda speed: factor * speed + 1, grid, out=tmp_path, processes=0, progress=False)
    # one case of this work in out: the others are computed again, with a warning naming them
    sweep.run(lambda speed: factor * speed + 1, {"speed": [1.0]}, out=tmp_path, processes=0, progress=False, fresh=True)
    with pytest.warns(sweep.SweepWarning, match="1 case file in .* was made by other work: 1 by function"):
        changed = sweep.run(lambda speed: factor * speed + 1, grid, out=tmp_path, processes=0, progress=False)
    assert captured["result"].values.tolist() == [4.0, 7.0] and changed["result"].values.tolist() == [5.0, 9.0]
    assert changed.attrs["sweep_cases_reused"] == 1


def test_another_scenario_or_call_recomputes(tmp_path):
    # probe sw_resume_scenario_changed (another track) and sw_resume_call_changed (x=[5.0] for x=[0.0])
    study = tg.Scenario("Mk3 coach", "seed000", None, speeds=[25.0])
    grid = {"speed": [20.0, 30.0]}
    first = sweep.run(study, grid, quantity="moving_load", x=[0.0], out=tmp_path, processes=0, progress=False)
    soft = study.with_changes(track=dataclasses.replace(study.track, pad_stiffness=1e8))
    with pytest.raises(sweep.SweepStale, match=r"2 by Scenario.moving_load\(x=\[0.0\]\) of Mk3 coach"):
        sweep.run(soft, grid, quantity="moving_load", x=[0.0], out=tmp_path, processes=0, progress=False)
    other = sweep.run(
        soft, grid, quantity="moving_load", x=[0.0], out=tmp_path, processes=0, progress=False, fresh=True
    )
    ref = tg.track.moving_load(soft.track, None, 30.0, x=[0.0])["rail"].values
    np.testing.assert_allclose(other["rail"].values[1], ref, rtol=1e-12)
    assert not np.allclose(other["rail"].values, first["rail"].values, rtol=0.1, atol=0)
    with pytest.raises(sweep.SweepStale):
        sweep.run(soft, grid, quantity="moving_load", x=[5.0], out=tmp_path, processes=0, progress=False)
    moved = sweep.run(
        soft, grid, quantity="moving_load", x=[5.0], out=tmp_path, processes=0, progress=False, fresh=True
    )
    assert moved["x"].values.tolist() == [5.0]
    np.testing.assert_allclose(
        moved["rail"].values[1], tg.track.moving_load(soft.track, None, 30.0, x=[5.0])["rail"].values, rtol=1e-12
    )
    # the same scenario built again (a new object, its tables not built) reuses its cases
    again = sweep.run(
        tg.Scenario("Mk3 coach", "seed000", None, speeds=[25.0]).with_changes(track=soft.track),
        grid,
        quantity="moving_load",
        x=[5.0],
        out=tmp_path,
        processes=0,
        progress=False,
    )
    assert again.attrs["sweep_cases_reused"] == 2
    np.testing.assert_array_equal(again["rail"].values, moved["rail"].values)


def test_a_foreign_file_is_never_a_case(tmp_path):
    # probe sw_out_foreign_case: a valid netCDF of other content in a case file's place was taken as the case
    import xarray as xr

    grid = {"speed": [1.0, 2.0]}
    name = sweep.case_name(["speed"], [1.0])
    tg.io.save(xr.Dataset({"other": ((), 5.0)}), tmp_path / f"{name}.nc")
    with pytest.raises(sweep.SweepStale, match=f"1 by not a tgvkit sweep case \\({name}.nc\\)"):
        sweep.run(lambda speed: 2 * speed, grid, out=tmp_path, processes=0, progress=False)
    ds = sweep.run(lambda speed: 2 * speed, grid, out=tmp_path, processes=0, progress=False, fresh=True)
    assert "other" not in ds and ds["result"].values.tolist() == [2.0, 4.0] and not ds.failed.any()
    assert set(tg.io.load(tmp_path / f"{name}.nc").data_vars) == {"result"}  # replaced by the case
    # a case file whose variables were changed after it was written is not taken either
    case = tg.io.load(tmp_path / f"{name}.nc")
    case["extra"] = case["result"] * 0
    tg.io.save(case, tmp_path / f"{name}.nc")
    # a file of the right marks for another point (copied over) is not this point's case
    other = tmp_path / f"{sweep.case_name(['speed'], [2.0])}.nc"
    other.write_bytes((tmp_path / f"{name}.nc").read_bytes())
    with pytest.raises(sweep.SweepStale, match="2 by function"):
        sweep.run(lambda speed: 2 * speed, grid, out=tmp_path, processes=0, progress=False)
    again = sweep.run(lambda speed: 2 * speed, grid, out=tmp_path, processes=0, progress=False, fresh=True)
    assert "extra" not in again and again["result"].values.tolist() == [2.0, 4.0]
    # something that is not netCDF at all
    (tmp_path / f"{name}.nc").write_text("not netCDF")
    with pytest.warns(sweep.SweepWarning, match="1 case file in"):
        third = sweep.run(lambda speed: 2 * speed, grid, out=tmp_path, processes=0, progress=False)
    assert third["result"].values.tolist() == [2.0, 4.0] and third.attrs["sweep_cases_reused"] == 1


FINGERPRINTED = """
import functools
import numpy as np
import tgvkit as tg

SCALE = {"b": 2.0, "a": 1.0}
NAMES = {"north", "south", "east", "west"}


def helper(x):
    return 2 * x


def make(offset):
    table = np.linspace(0.0, 1.0, 5)
    labels = frozenset(["p", "q", "r"])

    def case(speed, mode="fast"):
        track = tg.examples.seed000_track()
        return helper(speed) * table.sum() * SCALE["a"] + offset + len(NAMES) + (mode in labels) + (mode in {"s", "t"})

    return case
"""


def fingerprint_in_a_new_process(module_dir, seed, expression):
    import subprocess
    import sys

    code = (
        f"import sys; sys.path.insert(0, {str(module_dir)!r}); import study; from tgvkit import sweep; "
        f"print(sweep.work_fingerprint(('function', {expression}, None, {{}}))[0])"
    )
    env = dict(os.environ, PYTHONHASHSEED=str(seed))
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300, env=env)
    assert run.returncode == 0, run.stderr
    return run.stdout.strip()


def test_a_function_has_the_same_fingerprint_in_a_new_process(tmp_path, monkeypatch):
    # a hash of cloudpickle.dumps would differ (sets, memo); the fingerprint walks the code and what it uses
    import importlib
    import sys

    (tmp_path / "study.py").write_text(FINGERPRINTED)
    monkeypatch.syspath_prepend(str(tmp_path))
    sys.modules.pop("study", None)
    study = importlib.import_module("study")
    here = sweep.work_fingerprint(("function", study.make(1.0), None, {}))
    assert here[1] == []  # nothing without a stable form
    assert [fingerprint_in_a_new_process(tmp_path, seed, "study.make(1.0)") for seed in (1, 2)] == [here[0]] * 2
    # what it captures, its defaults and the globals it uses are its work
    assert fingerprint_in_a_new_process(tmp_path, 3, "study.make(2.0)") != here[0]
    assert sweep.work_fingerprint(("function", study.make(1.0), None, {}))[0] == here[0]
    monkeypatch.setitem(study.SCALE, "a", 1.5)
    assert sweep.work_fingerprint(("function", study.make(1.0), None, {}))[0] != here[0]
    monkeypatch.setitem(study.SCALE, "a", 1.0)
    (tmp_path / "study.py").write_text(FINGERPRINTED.replace("return 2 * x", "return 3 * x"))
    assert fingerprint_in_a_new_process(tmp_path, 1, "study.make(1.0)") != here[0]
    (tmp_path / "study.py").write_text(FINGERPRINTED.replace('mode="fast"', 'mode="slow"'))
    assert fingerprint_in_a_new_process(tmp_path, 1, "study.make(1.0)") != here[0]
    # a line moved (a comment added above) is the same code
    (tmp_path / "study.py").write_text("# a comment\n\n" + FINGERPRINTED)
    assert fingerprint_in_a_new_process(tmp_path, 1, "study.make(1.0)") == here[0]
    sys.modules.pop("study", None)


# -- a case that ends its process, and work that cannot be pickled ----------------------------------------------------


def exiting_function():
    """Case 2 kills its process (os._exit, as an out-of-memory kill would), case 3 calls sys.exit."""

    def case(n):
        import os
        import sys

        if n == 2:
            os._exit(3)
        if n == 3:
            sys.exit(3)
        return float(10 * n)

    return case


@pytest.mark.parametrize("processes", [2, 1])
def test_a_killed_worker_loses_only_its_case(tmp_path, processes):
    # probe sw_worker_os_exit (BrokenProcessPool: every result lost) and sw_worker_raises_exit (SystemExit out of
    # sweep.run, ending the caller's program)
    with pytest.warns(sweep.SweepWarning, match="2 of 6 cases failed"):
        ds = sweep.run(exiting_function(), {"n": [0, 1, 2, 3, 4, 5]}, processes=processes, out=tmp_path, progress=False)
    assert ds.failed.values.tolist() == [False, False, True, True, False, False]
    assert ds["result"].values[[0, 1, 4, 5]].tolist() == [0.0, 10.0, 40.0, 50.0]
    assert "WorkerLost: the worker process computing this case ended with exit status 3" in str(ds.error.values[2])
    assert str(ds.error.values[3]).startswith("SystemExit: 3 (the case called sys.exit")
    assert len(list(tmp_path.glob("*.nc"))) == 4  # the finished cases are kept for a rerun


def test_sys_exit_in_this_process_is_a_failed_case():
    with pytest.warns(sweep.SweepWarning, match="1 of 2 cases failed"):
        ds = sweep.run(exiting_function(), {"n": [1, 3]}, processes=0, progress=False)
    assert ds.failed.values.tolist() == [False, True] and "SystemExit: 3" in str(ds.error.values[1])


def test_work_that_cannot_be_pickled(tmp_path):
    import threading

    lock = threading.Lock()

    def locked(speed):
        with lock:
            return 2 * speed

    # probe sw_unpicklable_local: in this process nothing is pickled (the lock was, and failed)
    assert sweep.run(locked, {"speed": [1.0, 2.0]}, processes=0, progress=False)["result"].values.tolist() == [2, 4]
    with pytest.warns(sweep.SweepWarning, match="holds _thread.lock, which has no form that stays the same"):
        sweep.run(locked, {"speed": [1.0, 2.0]}, processes=0, out=tmp_path / "a", progress=False)
    # probe sw_unpicklable_proc: cloudpickle's PicklingError, not saying what to do
    with open(tmp_path / "log.txt", "w") as log:

        def logged(speed):
            log.write(f"{speed}\n")
            return speed

        with pytest.raises(
            TypeError,
            match=r"sweep.run: the function \(and what it captures\) must be picklable to "
            r"run on 2 worker processes \(processes=2\): cloudpickle cannot pickle "
            r"it .*processes=0",
        ):
            sweep.run(logged, {"speed": [1.0, 2.0]}, processes=2, progress=False)


def test_cases_that_do_not_fit_the_first_are_recorded_failures():
    import xarray as xr

    # probe sw_ragged_shapes: the n=3 case was stored as [nan, nan] (cut to the first case's shape), not failed
    with pytest.warns(sweep.SweepWarning, match="1 of 2 cases failed"):
        ds = sweep.run(
            lambda n: xr.DataArray(np.arange(float(n)), dims="i", name="v"), {"n": [2, 3]}, processes=0, progress=False
        )
    assert ds.failed.values.tolist() == [False, True] and ds["v"].values[0].tolist() == [0.0, 1.0]
    assert (
        "SweepMismatch: its result does not fit the sweep's first case {'n': 2}: variable 'v' has shape (3,) "
        "over ('i',) where the first case's has (2,) over ('i',)" in str(ds.error.values[1])
    )
    # probe sw_ragged_vars: 'b' was dropped and 'a' NaN there, not failed
    with pytest.warns(sweep.SweepWarning, match="1 of 2 cases failed"):
        ds = sweep.run(lambda k: xr.Dataset({k: ((), 1.0)}), {"k": ["a", "b"]}, processes=0, progress=False)
    assert "b" not in ds and ds.failed.values.tolist() == [False, True]
    assert "variables ['b'] where the first case has ['a']" in str(ds.error.values[1])
    # a dimension coordinate that differs between the cases
    with pytest.warns(sweep.SweepWarning, match="1 of 2 cases failed"):
        ds = sweep.run(
            lambda s: xr.DataArray([1.0, 2.0], dims="x", coords={"x": [s, s + 1.0]}, name="v"),
            {"s": [0.0, 5.0]},
            processes=0,
            progress=False,
        )
    assert ds["x"].values.tolist() == [0.0, 1.0] and "coordinate 'x' is [5.0, 6.0]" in str(ds.error.values[1])
    # the first finished case in the grid's order is the reference (here the second: the first raised)
    with pytest.warns(sweep.SweepWarning, match="2 of 3 cases failed"):
        ds = sweep.run(
            lambda n: 1 / n * xr.DataArray(np.arange(float(n)), dims="i"), {"n": [0, 1, 2]}, processes=0, progress=False
        )
    assert ds.failed.values.tolist() == [True, False, True] and "first case {'n': 1}" in str(ds.error.values[2])


def test_grid_values_are_compared_as_numbers():
    # probe sw_grid_dup_int_float: {'speed': [1, 1.0]} was accepted, coordinate [1.0, 1.0]
    with pytest.raises(
        ValueError,
        match=r"grid\['speed'\] repeats a value \(1 and 1.0 are equal\): \[1, 1.0\]; give "
        "each value once",
    ):
        sweep.run(lambda speed: speed, {"speed": [1, 1.0]}, processes=0, progress=False)
    with pytest.raises(ValueError, match="repeats a value"):
        sweep.run(lambda speed: speed, {"speed": [np.float64(2.0), 2, -0.0, 0.0]}, processes=0, progress=False)
    # a boolean is not the number 1, nor a string its number
    ds = sweep.run(lambda flag: 1.0, {"flag": [True, 1, "1"]}, processes=0, progress=False)
    assert not ds.failed.any()


def test_scenario_speeds_must_be_numbers():
    study = tg.Scenario("Mk3 coach", "seed000", None, speeds=[25.0])
    # probe sw_scenario_changes_string: scenario_changes(speed='25') returned 25.0 (float() of a string)
    with pytest.raises(
        TypeError,
        match=r"sweep: speed must be a real number \[m s-1\]; got '25' \(str\); give "
        "numbers, e.g. 25.0, not strings",
    ):
        sweep.scenario_changes(study, speed="25")
    with pytest.raises(ValueError, match="speed must be a finite number > 0"):
        sweep.scenario_changes(study, speed=-3.0)
    assert sweep.scenario_changes(study, speed=np.int64(25))[1] == 25.0
    # probe sw_sc_string_speed_num ('20' computed as 20 m/s, coordinate the string '20') and sw_sc_string_speed
    # ('could not convert string to float: fast', the parameter not named): refused before any work, every value
    for values in (["20"], [20.0, "fast"]):
        with pytest.raises(
            TypeError,
            match=r"sweep.run: grid\['speed'\] value '(20|fast)': speed must be a real "
            "number",
        ):
            sweep.run(study, {"speed": values}, quantity="moving_load", processes=0, progress=False)
    with pytest.raises(
        TypeError,
        match=r"grid\['pad_stiffness'\] value '3.5e8': BallastedTrack.pad_stiffness must "
        "be a real number",
    ):
        sweep.run(study, {"pad_stiffness": [1e8, "3.5e8"]}, quantity="moving_load", processes=0, progress=False)


def test_parse_values_quotes_and_brackets():
    assert sweep.parse_values("'a,b',c") == ["a,b", "c"]  # probe sw_parse_quoted_comma: ["'a", "b'", 'c']
    assert sweep.parse_values("['a]', 'b'], (1, 2), it's") == [["a]", "b"], (1, 2), "it's"]
    assert sweep.parse_values("None, 1.5, FALSE") == [None, 1.5, False]
    # probe sw_parse_unbalanced: '[1, 2' was returned as the string '[1, 2'
    with pytest.raises(ValueError, match=r"unbalanced '\[' in '\[1, 2': close it with '\]', e.g. '\[1, 2\]'"):
        sweep.parse_values("[1, 2")
    for text, message in [
        ("'open, 2", "unbalanced quote"),
        ("1, 2]", "without its opening"),
        ("[1, 2]x", "starts like a Python literal but is not one"),
        ("1,,2", "empty value"),
    ]:
        with pytest.raises(ValueError, match=message):
            sweep.parse_values(text)


def test_sweep_coordinates_carry_units_and_long_names():
    # the units and long names come from the project's one source: tgvkit._labels (the fixed coordinates, the
    # parameter classes' documented fields, the irregularity parameters)
    from tgvkit import _labels

    study = tg.Scenario("Mk3 coach", "seed000", None, speeds=[25.0])
    ds = sweep.run(
        study,
        {"pad_stiffness": [2e8, 3.5e8], "speed": [20.0], "vehicle": ["Mk3 coach"]},
        quantity="moving_load",
        x=[0.0],
        processes=0,
        progress=False,
    )
    assert ds["speed"].attrs == {"units": "m s-1", "long_name": "train or load speed"}
    assert ds["pad_stiffness"].attrs == {"units": "N m-2", "long_name": "rail pad stiffness per unit length"}
    assert _labels.field_label(tg.BallastedTrack, "pad_stiffness") == ("N m-2", "rail pad stiffness per unit length")
    assert ds["vehicle"].attrs == {"long_name": "swept parameter vehicle"}
    grid = {
        "layer1_youngs_modulus": [3e7],
        "layer2_thickness": [2.0],
        "base_density": [1800.0],
        "layer1_loss_factor": [0.05],
        "irregularity_track_class": [4],
        "irregularity_roughness": [1e-7],
        "ballast_damping": [1e4],
        "speed": ["fast"],
        "fast": [True],
    }
    ds = sweep.run(lambda **p: 1.0, grid, processes=0, progress=False)
    assert ds["layer1_youngs_modulus"].attrs == {"units": "Pa", "long_name": "Young's modulus E of ground layer 1"}
    assert ds["layer2_thickness"].attrs == {"units": "m", "long_name": "layer thickness of ground layer 2"}
    assert ds["base_density"].attrs == {
        "units": "kg m-3",
        "long_name": "mass density of the half-space under the layers",
    }
    assert ds["layer1_loss_factor"].attrs["units"] == "1"
    assert ds["irregularity_track_class"].attrs == {"units": "1", "long_name": "AAR track class (1 worst ... 6 best)"}
    assert ds["irregularity_roughness"].attrs["units"] == "m rad"
    assert ds["ballast_damping"].attrs == {
        "units": "N s m-2",
        "long_name": "viscous damping of the ballast per unit length",
    }
    assert "units" not in ds["speed"].attrs  # a string is no speed in m/s
    assert ds["fast"].attrs == {"long_name": "swept parameter fast"}
    # a citation in brackets is not a unit
    assert _labels._label("x", "float", "Loss factor ([TGV] section 2.4) [TGV].") == ("1", "loss factor")
