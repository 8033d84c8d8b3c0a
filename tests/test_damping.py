"""The damping law in one helper (tgvkit.damping) and its mirror in the ground kernels."""

from __future__ import annotations

import numpy as np
import pytest

import tgvkit as tg
from tgvkit._kernels import ground as kernels

OMEGA = np.array([-300.0, -2.0, -1e-9, 0.0, 1e-9, 2.0, 300.0])


@pytest.mark.parametrize("model", ["hysteretic", "viscous"])
def test_kernel_and_helper_agree(model):
    # the kernel's modulus_factor is the one the ground uses; the helper the track, the suspensions and the
    # static limits use: the same number at every frequency, both signs and zero
    eta, f_ref = 0.1, 12.0
    helper = tg.damping.modulus_factor(eta, OMEGA, model=model, reference_frequency=f_ref)
    kernel = np.array([kernels.modulus_factor(eta, w, tg.damping.model_code(model), 2 * np.pi * f_ref) for w in OMEGA])
    # to round-off (the viscous form divides by 2 pi f_ref in one and by omega_ref in the other)
    np.testing.assert_allclose(helper, kernel, rtol=1e-15, atol=0)


def test_the_law():
    h = tg.damping.modulus_factor(0.2, OMEGA)
    # passive for both signs: the imaginary part of k has the sign of omega; elastic at omega = 0
    assert np.all(np.sign(h.imag) == np.sign(OMEGA))
    assert h[OMEGA == 0][0] == 1.0
    v = tg.damping.modulus_factor(0.2, 2 * np.pi * 5.0, model="viscous", reference_frequency=5.0)
    assert v == pytest.approx(1 + 0.2j)
    with pytest.raises(ValueError, match="damping must be one of"):
        tg.damping.model_code("dry")


def test_every_model_uses_the_helper():
    # the suspension, the track and the ground's static limit all give the helper's factor
    s = tg.Suspension(1e6, loss_factor=0.1)
    np.testing.assert_array_equal(s.dynamic_stiffness(OMEGA), 1e6 * tg.damping.modulus_factor(0.1, OMEGA))
    track = tg.examples.winkler_track(1e8, 6.4e6, 60.0, loss_factor=0.05)
    k, _ = tg.track.dynamic_stiffness(track, np.zeros(OMEGA.size), OMEGA)
    np.testing.assert_allclose(
        k[0, 0] + 60.0 * OMEGA**2, (k[0, 0] + 60.0 * OMEGA**2).real * tg.damping.modulus_factor(0.05, OMEGA), rtol=1e-12
    )
