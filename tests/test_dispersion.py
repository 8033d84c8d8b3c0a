"""Surface-wave dispersion of the elastic layered ground: the fast delta matrix against disba and exact limits."""

import numpy as np
import pytest

import tgvkit as tg

GROUNDS = {
    "traincritspeed": tg.examples.traincritspeed_ground,
    "half-space": tg.examples.traincritspeed_half_space,
    "seed000": tg.examples.seed000_ground,
}


def disba_velocities(ground, frequency, modes):
    """Rayleigh phase velocities [m/s] from disba (its units: km, km/s, g/cm3), NaN where disba finds none."""
    from disba import PhaseDispersion

    layers = ground.layers + (ground.base,)
    model = np.array([[layer.thickness / 1e3 if np.isfinite(layer.thickness) else 1.0,
                       layer.compression_wave_speed / 1e3, layer.shear_wave_speed / 1e3, layer.density / 1e3]
                      for layer in layers]).T
    pd = PhaseDispersion(*model)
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
    speeds = [v for layer in ground.layers + (ground.base,)
              for v in (layer.shear_wave_speed, layer.compression_wave_speed, layer.rayleigh_speed)]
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
