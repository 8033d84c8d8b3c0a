"""Surface-wave dispersion of the elastic layered ground: the fast delta matrix against disba and exact limits."""

import re

import numpy as np
import pytest

import tgvkit as tg

GROUNDS = {
    "traincritspeed": tg.examples.traincritspeed_ground,
    "half-space": tg.examples.traincritspeed_half_space,
    "seed000": tg.examples.seed000_ground,
}


def disba_velocities(ground, frequency, modes, dc=None):
    """Rayleigh phase velocities [m/s] from disba (its units: km, km/s, g/cm3), NaN where disba finds none;
    ``dc`` is disba's bracketing step [km/s] (its default 0.005)."""
    from disba import PhaseDispersion

    layers = ground.layers + (ground.base,)
    model = np.array(
        [
            [
                layer.thickness / 1e3 if np.isfinite(layer.thickness) else 1.0,
                layer.compression_wave_speed / 1e3,
                layer.shear_wave_speed / 1e3,
                layer.density / 1e3,
            ]
            for layer in layers
        ]
    ).T
    pd = PhaseDispersion(*model) if dc is None else PhaseDispersion(*model, dc=dc)
    periods = np.sort(1 / np.asarray(frequency))
    out = np.full((len(frequency), modes), np.nan)
    for m in range(modes):
        r = pd(periods, mode=m, wave="rayleigh")
        for period, velocity in zip(r.period, r.velocity):
            out[np.argmin(np.abs(1 / np.asarray(frequency) - period)), m] = velocity * 1e3
    return out


@pytest.mark.parametrize("name", sorted(GROUNDS))
def test_against_disba(name):
    # disba stops its bisection at a relative 1e-6 (_surf96: |c1 - c2| <= 1e-6 c1), so 1e-6 is the
    # agreement to expect; measured: 6e-7 (traincritspeed), 4e-7 (half-space), 1e-6 (seed000)
    ground = GROUNDS[name]()
    f = np.linspace(5.0, 100.0, 20)
    ours = tg.ground.dispersion(ground, f, modes=2)["phase_velocity"].values
    ref = disba_velocities(ground, f, 2)
    np.testing.assert_array_equal(np.isnan(ours), np.isnan(ref))
    np.testing.assert_allclose(ours[np.isfinite(ref)], ref[np.isfinite(ref)], rtol=1.5e-6)


def test_half_space_mode_is_the_rayleigh_speed():
    ground = tg.examples.traincritspeed_half_space()
    c = tg.ground.dispersion(ground, [1.0, 50.0, 300.0], modes=2)["phase_velocity"].values
    np.testing.assert_allclose(c[:, 0], ground.base.rayleigh_speed, rtol=1e-11)
    assert np.isnan(c[:, 1]).all()  # a half-space has one Rayleigh mode
    assert c[0, 0] == pytest.approx(69.69, abs=0.005)


def test_no_crash_on_a_layer_wave_speed():
    # 285, 287 and 338 Hz crashed the former kernel (a complex division by zero when the root search landed
    # on the top layer's wave speed); the secular function is finite exactly at every layer's wave speed
    ground = tg.examples.traincritspeed_ground()
    c = tg.ground.dispersion(ground, [285.0, 287.0, 338.0], modes=3)["phase_velocity"].values
    assert np.isfinite(c).all()
    assert (np.diff(c, axis=1) > 0).all()
    speeds = [
        v
        for layer in ground.layers + (ground.base,)
        for v in (layer.shear_wave_speed, layer.compression_wave_speed, layer.rayleigh_speed)
    ]
    values = tg.ground.secular(ground, speeds, np.full(len(speeds), 285.0))
    assert np.isfinite(values).all()


@pytest.mark.parametrize("name", sorted(GROUNDS))
def test_sweep_every_mode_finite_or_below_its_cut_off(name):
    # 1-300 Hz, 5 modes: mode 0 exists everywhere; a missing mode is missing because it is below its cut-off
    # (then so are the higher ones, and it appears at a higher frequency once it has appeared); the modes are
    # ordered; and the default bracketing finds what a scan of 4000 points finds
    ground = GROUNDS[name]()
    f = np.arange(1.0, 301.0)
    c = tg.ground.dispersion(ground, f, modes=5)["phase_velocity"].values
    dense = tg.ground.dispersion(ground, f, modes=5, samples=4000)["phase_velocity"].values
    np.testing.assert_array_equal(np.isnan(c), np.isnan(dense))
    np.testing.assert_allclose(c[np.isfinite(c)], dense[np.isfinite(dense)], rtol=1e-10)
    assert np.isfinite(c[:, 0]).all()
    present = np.isfinite(c)
    assert not (present[:, 1:] & ~present[:, :-1]).any()  # no gaps below a present mode
    assert not (~present[1:] & present[:-1]).any()  # once on, a mode stays on as f grows
    with np.errstate(invalid="ignore"):
        assert not (np.diff(c, axis=1) <= 0).any()
    assert (c[present] < ground.base.shear_wave_speed).all()


def test_bad_input():
    ground = tg.examples.traincritspeed_ground()
    with pytest.raises(ValueError, match="samples"):
        tg.ground.dispersion(ground, [10.0], samples=3)
    with pytest.raises(ValueError, match="tolerance"):
        tg.ground.dispersion(ground, [10.0], tolerance=float("nan"))
    with pytest.raises(ValueError, match="modes"):
        tg.ground.dispersion(ground, [10.0], modes=True)
    with pytest.raises(ValueError, match="phase_velocity"):
        tg.ground.secular(ground, [0.0], 10.0)
    with pytest.raises(ValueError, match="half-space"):
        tg.ground.dispersion(tg.Ground(ground.layers, "rigid"), [10.0])


INF = float("inf")
# modes that crowd: a soft layer over a half-space of nearly its shear wave speed (36.4 and 37.2 m/s; modes 1
# and 2 in the last 2 % of the speed range), and a soft layer between stiff ones near an osculation of modes
# 0 and 1 (153.6 and 171.9 m/s at 2.25 Hz). The former default scan (32 + 8 N points evenly in slowness)
# returned modes 3 and 4 as 1 and 2 for the first, NaN for both for the second
CLOSE_CONTRAST = tg.Ground(
    (tg.Layer(8.0, 5e6, 0.255859375, 1500.0, 0.125),), tg.Layer(INF, 5e6, 0.201171875, 1500.0, 0.125)
)
SOFT_SANDWICH = tg.Ground(
    (tg.Layer(1.0, 147331549.0, 0.25, 1500.0, 0.125), tg.Layer(6.0, 6446678.0, 0.375, 1629.0, 0.125)),
    tg.Layer(INF, 162065070.0, 0.375, 1500.0, 0.125),
)


def test_crowded_modes_against_disba():
    # disba with a bracketing step of 1 mm/s (dc = 1e-6 km/s; its default 5 m/s misses these modes) stops
    # its bisection at a relative 1e-6: measured agreement 1.0e-6
    f = [30.0, 44.0, 60.0]
    ours = tg.ground.dispersion(CLOSE_CONTRAST, f, modes=3)["phase_velocity"].values
    ref = disba_velocities(CLOSE_CONTRAST, f, 3, dc=1e-6)
    assert np.isfinite(ref).all()
    np.testing.assert_allclose(ours, ref, rtol=2e-6)


def test_modes_next_to_an_osculation():
    # SOFT_SANDWICH at 2.25 Hz: disba (dc = 1e-6 km/s, periods of 2.0, 2.25 and 2.5 Hz together) gives modes
    # 0 and 1 at 153.6154101 and 171.9042951 m/s (asked for other period sets it returns mode 0 twice there,
    # so its values are written down here rather than recomputed); agreement to its 1e-6
    ours = tg.ground.dispersion(SOFT_SANDWICH, [2.25], modes=3)["phase_velocity"].values[0]
    np.testing.assert_allclose(ours[:2], [153.6154101, 171.9042951], rtol=2e-6)
    assert np.isnan(ours[2])
    # and each is a sign change of the secular function (a root, not a minimum)
    for c in ours[:2]:
        lo, hi = tg.ground.secular(SOFT_SANDWICH, [c * (1 - 1e-9), c * (1 + 1e-9)], 2.25)
        assert lo * hi < 0


@pytest.mark.parametrize("thickness", [1e9, 1e19, 1e300])
def test_very_thick_layer_is_refused_before_the_scan(thickness):
    # the scan needs ~16 points per mode and a layer of thickness h adds ~0.23 modes per metre at 10 Hz: a
    # 1e9 m layer took 30-40 s, 1e12 m did not return in 90 s, from 1e19 m the point count overflowed int64
    # into NaN. Refused at once, naming the layer and its thickness
    ground = tg.Ground((tg.Layer(thickness, 30e6, 0.47, 1550.0, 0.1),), tg.examples.seed000_ground().base)
    with pytest.raises(ValueError, match=re.escape(f"layer 0 (thickness {thickness:g} m)") + ".*MAX_DISPERSION_POINTS"):
        tg.ground.dispersion(ground, [10.0], modes=1)
    with pytest.raises(ValueError, match=re.escape(f"thickness {thickness:g} m")):
        tg.coupling.strip_compliance(ground, [0.5], 10.0, half_width=1.35)
    # a thick but sensible layer (5 km at 10 Hz: ~1200 modes) still works, and its fundamental mode is that
    # of the layer's own material (the half-space lies 5 km down, ~350 wavelengths): its Rayleigh speed
    thick = tg.Ground((tg.Layer(5e3, 30e6, 0.47, 1550.0, 0.1),), tg.examples.seed000_ground().base)
    c0 = tg.ground.dispersion(thick, [10.0], modes=1)["phase_velocity"].values[0, 0]
    assert c0 == pytest.approx(thick.layers[0].rayleigh_speed, rel=1e-9)
