"""Regression tests of the robustness probe of 2026-12-21 (issue 23), area ``timedomain``: each test is named after
the probe's case and checks a clear error, a warning, or a result against a value that does not come from the code
under test (a closed form, a finer step)."""

from __future__ import annotations

import dataclasses
import math
import warnings

import numpy as np
import pytest
from conftest import finely_supported

import tgvkit as tg
from tgvkit.params import GRAVITY
from tgvkit.timedomain import default_time_step, seed003_track

TRAM = 100.0 / 3.6  # seed 003's reference speed [m/s]


@pytest.fixture(scope="module")
def quarter():
    """The reference vehicle of seed 003 Table 1 (Table 2 vehicle 1)."""
    return tg.database.vehicle("Quarter car 1 (Brussels tram)")


# -- default_time_step ------------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "case, kwargs, fragment",
    [
        # min(dt, nan) kept dt: the profile's spacing was silently ignored
        ("td_default_step_nan", dict(speed=10.0, dx=math.nan), "default_time_step.dx must be a finite number; got nan"),
        # the step for speed 0 came back, where simulate refuses the speed
        ("td_default_step_neg_speed", dict(speed=-10.0), "default_time_step.speed must be >= 0; got -10.0"),
        ("td_default_step_zero_dx", dict(speed=10.0, dx=0.0), "default_time_step.dx must be > 0; got 0.0"),
    ],
)
def test_td_default_step_bad_input(quarter, case, kwargs, fragment):
    with pytest.raises(ValueError, match=fragment.replace(".", r"\.")):
        default_time_step(quarter, seed003_track(), **kwargs)


def test_td_default_step_checks_its_objects(quarter):
    with pytest.raises(TypeError, match="default_time_step: track must be a tgvkit.DiscreteTrack"):
        default_time_step(quarter, tg.examples.seed000_track(), 10.0)
    with pytest.raises(ValueError, match="default_time_step: contact must be 'hertz' or 'linear'"):
        default_time_step(quarter, seed003_track(), 10.0, contact="rigid")


# -- the number of steps ----------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "case, kwargs, fragment",
    [
        # duration / 5e-324 is inf: math.ceil raised a bare OverflowError
        ("td_dt_denormal", dict(duration=0.01, time_step=5e-324), r"takes inf steps, more than max_steps=1e\+08"),
        ("td_dt_tiny", dict(duration=0.01, time_step=1e-12), r"takes 1e\+10 steps, more than max_steps=1e\+08"),
        # the limit is a keyword: a run the user means is one argument away
        (
            "td_duration_long_compute",
            dict(duration=300.0, record_every=100000, max_steps=10**6),
            r"takes 7.67e\+06 steps, more than max_steps=1e\+06 .* raise max_steps",
        ),
    ],
)
def test_td_too_many_steps_are_refused(quarter, case, kwargs, fragment):
    with pytest.raises(ValueError, match=fragment):
        tg.timedomain.simulate(quarter, seed003_track(), 0.0, **kwargs)


def test_td_duration_long_compute_runs_under_the_default_limit(quarter, monkeypatch):
    # the probe's run (300 s at rest, 7.7e6 steps) is under the default limit: it runs, with a progress bar. Its
    # cost is in docs/validity.md; here only that it is not refused before the kernel starts, and that the
    # kernel is run through the progress bar (replaced here by a call that does nothing)
    calls = []
    monkeypatch.setattr(
        tg.progress_bars, "run_kernel", lambda kernel, args, counter, total, **kw: calls.append(total) or 0
    )
    r = tg.timedomain.simulate(quarter, seed003_track(), 0.0, duration=300.0, record_every=100000)
    steps = math.ceil(300.0 / default_time_step(quarter, seed003_track(), 0.0) - 1e-9)
    assert 7e6 < steps < 1e7 and calls == [steps] and r.time.size == steps // 100000
    assert tg.timedomain.simulation.MAX_STEPS == 10**8


def test_td_record_every_gt_steps(quarter):
    # 26 steps kept every 1000th: an empty result came back without a word
    dt = default_time_step(quarter, seed003_track(), TRAM)
    with pytest.raises(ValueError, match="record_every=1000 is more than the run's 26 steps .* record_every <= 26"):
        tg.timedomain.simulate(quarter, seed003_track(), TRAM, duration=26 * dt, record_every=1000)
    r = tg.timedomain.simulate(quarter, seed003_track(), TRAM, duration=26 * dt, record_every=26)
    assert r.time.size == 1 and r.time.values[0] == pytest.approx(26 * dt, rel=1e-12)


# -- the step on a smooth rail ----------------------------------------------------------------------------------------


def test_td_dt_coarse_smooth(quarter):
    # 0.01 s at 100 km/h on a smooth rail: 2.6 steps per bay gave a contact-force range 13 times the converged one
    # without a word. The step must resolve what the passing sleepers excite, the track's modes (T2 = 341 Hz here)
    track = seed003_track()
    t2 = float(tg.timedomain.track_modes(track).frequency.sel(mode="T2"))
    with pytest.warns(
        tg.ground.GridWarning,
        match=r"time_step 0.00969 s is too coarse for the track even on a "
        r"smooth rail: .* up to 341 Hz .* time_step <= 0.000293 s resolves it .* the default, "
        r"3.91e-05 s \(default_time_step\)",
    ):
        coarse = tg.timedomain.simulate(quarter, track, TRAM, distance=7.0, time_step=0.01)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ref = tg.timedomain.simulate(quarter, track, TRAM, distance=7.0)
        limit = tg.timedomain.simulate(quarter, track, TRAM, distance=7.0, time_step=1.0 / (10 * t2))
    # after the first 2 m (the start at full speed rings the contact resonance, which a coarse step passes with
    # a phase error that does not matter here) the contact force at the limit step is within 2.3 % of the range
    # of the converged one (measured 2.1 %, 0.4 % at the default step); at 0.01 s it was 9.5 ranges off
    force = ref.contact_force.values[:, 0]
    late = ref.time.values > 2.0 / TRAM
    span = np.ptp(force[late])

    def error(r):
        t = r.time.values
        m = t > 2.0 / TRAM
        return np.abs(r.contact_force.values[m, 0] - np.interp(t[m], ref.time.values, force)).max() / span

    assert error(limit) < 0.03
    assert error(coarse) > 3.0
    # at rest the sleepers pass nothing: no warning for a coarse step (the settling tests use 5 times the default)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        tg.timedomain.simulate(quarter, track, 0.0, duration=0.05, time_step=0.01)


# -- the vehicle's static state ---------------------------------------------------------------------------------------


def test_td_damper_only_primary():
    # a dashpot-only primary carries no static load: 'did not converge' after 100 'Matrix is exactly singular'
    # warnings, nothing saying why
    body, c = 1000.0, 1e4
    vehicle = tg.Vehicle(5, body_mass=body, wheelset_mass=500.0, primary=tg.Suspension(0.0, damping=c))
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no SciPy warnings on the way
        with pytest.raises(
            ValueError,
            match=r"no static equilibrium under gravity: its primary suspension has no "
            r"spring \(stiffness 0, damping 10000 N s m-1\).* start='unloaded'",
        ):
            tg.timedomain.simulate(vehicle, seed003_track(), 10.0, duration=0.01)
    # start='unloaded' works, and is right: the body sinks through the dashpot towards m g / c, as
    # v(t) = (m g / c)(1 - exp(-c t / m)) on a wheel that hardly moves (the Hertz spring and the track hold it:
    # 7e-6 m/s measured); 0.2 % allowed for that and the wheel's own settling
    r = tg.timedomain.simulate(vehicle, seed003_track(), 0.0, duration=0.5, start="unloaded")
    sink = r.velocity.sel(dof="body_bounce").values[-1] - r.velocity.sel(dof="wheelset1").values[-1]
    assert sink == pytest.approx(body * GRAVITY / c * (1.0 - math.exp(-c * 0.5 / body)), rel=2e-3)


def test_td_damper_only_secondary(make_vehicle):
    vehicle = make_vehicle("quarter", secondary=tg.Suspension(0.0, damping=3e4))
    with pytest.raises(ValueError, match="its secondary suspension has no spring"):
        tg.timedomain.simulate(vehicle, seed003_track(), 10.0, duration=0.01)


# -- the track's static state -----------------------------------------------------------------------------------------


def winkler_deflection(track, load):
    """Static deflection ``P beta / (2 k)`` under a point load P of the rail on the continuous support
    ``k = k_s / L`` per metre, ``beta = (k / 4 EI)^(1/4)`` (Hetenyi)."""
    k = track.support_stiffness / track.sleeper_spacing
    return load * (k / (4.0 * track.rail_bending_stiffness)) ** 0.25 / (2.0 * k)


@pytest.mark.parametrize(
    "case, track",
    [
        # 72 supports per bay, each 1/72 as stiff (2.5 mm elements): Newton stalled at the round-off of the track's
        # rows, 1e-3 N against a tolerance of 4e-6 N, and ran out of iterations
        ("td_dtrack_fine_supports", finely_supported(seed003_track(foundation=False), 72)),
        # sleepers 1 cm apart with full-size pads: a support 72 times as stiff per metre, the same stall
        ("td_dtrack_close_spacing", dataclasses.replace(seed003_track(foundation=False), sleeper_spacing=0.01)),
    ],
)
def test_td_dtrack_fine_static(quarter, case, track):
    # nearly continuous (beta L = 0.01-0.1): the static deflection under the wheel is the Winkler beam's; the
    # discrete supports change it by about 0.01 (beta L)^4 (4e-3 at 0.72 m, 9e-7 at 9 cm, measured), and the
    # rail's ends 32 m away by exp(-64 beta): 1e-6 allowed (5e-8 and 1e-7 measured, the Newton tolerance's floor)
    weight = quarter.total_mass * GRAVITY
    r = tg.timedomain.simulate(quarter, track, 0.0, duration=1e-4, record_points=[0.0])
    assert r.rail_displacement.values[0, 0] == pytest.approx(winkler_deflection(track, weight / 2), rel=1e-6)
    assert r.contact_force.values[0, 0] == pytest.approx(weight, rel=1e-9)
    # the ground carries the weight (the static residual's tolerance summed over 6400 supports: 1.6e-7 measured)
    assert r.sleeper_force.values[0].sum() == pytest.approx(weight, rel=1e-6)


def test_td_dtrack_close_spacing_moving(quarter):
    # the probe's run (10 m/s, here over 5 cm): a nearly continuous support under a smooth rail keeps the static
    # load; the start from rest at full speed and the 1 kHz support passing leave 1.4e-4 of it (measured), as
    # the 9 cm supports of tests/test_timedomain_simulate.py leave 4e-4; 1e-3 allowed, as there
    track = dataclasses.replace(seed003_track(foundation=False), sleeper_spacing=0.01)
    r = tg.timedomain.simulate(quarter, track, 10.0, distance=0.05)
    assert np.abs(r.contact_force.values / (quarter.total_mass * GRAVITY) - 1).max() < 1e-3


@pytest.mark.parametrize(
    "case, change, name",
    [
        # a floating rail: the deflection bowl (l = 59 m) runs past the modelled rail's ends, 33 m away; the result
        # would depend on where they are. Newton also stalled at round-off there ('did not converge')
        ("td_dtrack_soft_pad", dict(pad_stiffness=1.0), "pad_stiffness"),
        ("td_dtrack_soft_foundation", dict(foundation_stiffness=1.0), "foundation_stiffness"),
    ],
)
def test_td_dtrack_soft_support_is_refused(quarter, case, change, name):
    track = dataclasses.replace(seed003_track(), **change)
    with pytest.raises(
        ValueError,
        match=rf"supports are too soft for the modelled rail: .* l = \(4 EI L / k_s\)"
        rf"\^\(1/4\) = 58.9 m .*{name}=1 N m-1 the softest .* the rail ends 33.1 m beyond the wheelsets"
        rf" .* Raise {name}, or give margin >= 286 m",
    ):
        tg.timedomain.simulate(quarter, track, 0.0, duration=0.01)


def test_td_dtrack_soft_pad_with_the_margin_it_needs(quarter):
    # the margin the message asks for: the floating rail's static deflection (157 m: the model's answer, whatever
    # one thinks of a rail on 1 N/m pads) is the Winkler beam's to the free ends' exp(-2 x / l), 3e-5 at the
    # 5.2 l of margin=300 m (1.3e-4 measured, with the supports' discreteness); 1e-3 allowed
    track = dataclasses.replace(seed003_track(foundation=False), pad_stiffness=1.0)
    weight = quarter.total_mass * GRAVITY
    r = tg.timedomain.simulate(quarter, track, 0.0, duration=1e-3, margin=300.0, record_points=[0.0])
    assert r.rail_displacement.values[0, 0] == pytest.approx(winkler_deflection(track, weight / 2), rel=1e-3)
