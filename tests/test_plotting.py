"""tg.plotting: the report rules (panels, log-axis span, labels with units, title, resolution) and the figures
of the plotting functions."""

import json

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
from PIL import Image  # noqa: E402

import tgvkit as tg  # noqa: E402


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


def spectrum_figure():
    fig, axes = tg.plotting.figure(1, 2, sharey=True)
    f = np.linspace(1.0, 100.0, 200)
    axes[0].semilogy(f, np.exp(-f))  # 43 decades, most of it round-off
    axes[1].semilogy(f, 1e3 * np.exp(-f / 50))  # the largest value of the shared axis is here
    for ax in axes:
        ax.set(xlabel="frequency [Hz]", title="case")
    axes[0].set_ylabel("PSD [m2 Hz-1]")
    return fig, axes


def test_log_axes_limited_to_ten_decades_from_the_largest_value():
    fig, axes = spectrum_figure()
    assert any("decades" in p for p in tg.plotting.problems(fig))
    tg.plotting.limit_log_axes(fig)
    low, high = axes[0].get_ylim()
    # shared y: both panels get the top of the larger curve (1e3), and 10 decades below it
    assert 1e3 <= high <= 1e3 * 10**0.25 and low == pytest.approx(high / 1e10, rel=1e-6)
    assert axes[1].get_ylim() == (low, high)
    assert tg.plotting.problems(fig) == []


def test_problems_name_what_a_report_figure_lacks():
    fig, ax = tg.plotting.figure()
    ax.plot([0.0, 1.0], [0.0, 2.0])
    ax.set(xlabel="speed", ylabel="deflection [m]")
    found = tg.plotting.problems(fig)
    assert "panel 1: the x label 'speed' gives no units in brackets" in found
    assert "no title saying the case" in found
    big = plt.figure(figsize=(12, 4))
    big.add_subplot().plot([1, 2])
    assert any("wide" in p for p in tg.plotting.problems(big))
    with pytest.raises(ValueError, match="10 panels, more than 9"):
        tg.plotting.figure(2, 5)
    with pytest.raises(ValueError, match="an A4 page"):
        tg.plotting.figure(width=11.0)


def test_save_writes_150_dpi_and_what_it_found(tmp_path):
    fig, _ = spectrum_figure()
    path = tg.plotting.save(fig, tmp_path / "spectrum.png")
    with Image.open(path) as im:
        assert im.info["dpi"][0] == pytest.approx(150, abs=0.5)
        info = json.loads(im.info["tgvkit_figure"])
    assert info == {"panels": 2, "decades": pytest.approx(10.0), "problems": [], "width_in": 8.0}
    with pytest.raises(ValueError, match="at least 150"):
        tg.plotting.save(fig, tmp_path / "low.png", dpi=60)


def test_database_figures_are_report_figures(tmp_path):
    """Every figure the plotting functions return: at most 9 panels, log axes within 10 decades, labels with
    units, a title, no wider than a page once saved."""
    table = tg.database.vehicles()
    modes = tg.database.natural_frequency_table()
    consists = {name: tg.database.train(name) for name in ("Thalys", "T2 tram")}
    for ax in (
        tg.plotting.unsprung_mass(table),
        tg.plotting.natural_frequencies(modes),
        tg.plotting.axle_layout(consists),
    ):
        fig = ax.figure
        tg.plotting.limit_log_axes(fig)
        assert tg.plotting.problems(fig) == [], tg.plotting.problems(fig)
        path = tg.plotting.save(fig, tmp_path / "figure.png")
        with Image.open(path) as im:
            assert im.size[0] / im.info["dpi"][0] <= tg.plotting.PAGE_WIDTH + 0.3


def test_a_long_title_is_wrapped_to_the_page(tmp_path):
    fig, ax = tg.plotting.figure(width=6.0)
    ax.plot([1.0, 2.0], [1.0, 3.0])
    ax.set(xlabel="speed [m/s]", ylabel="deflection [m]")
    fig.suptitle("A case described at length: " + "the Mk3 coach on a ballasted track of one's own, " * 4)
    path = tg.plotting.save(fig, tmp_path / "long.png")
    with Image.open(path) as im:
        assert im.size[0] / im.info["dpi"][0] <= 6.0 + 0.3
    assert "\n" in fig._suptitle.get_text()
    # a figure closed in pyplot (as an explorer keeps its own) saves too
    plt.close(fig)
    tg.plotting.save(fig, tmp_path / "closed.png")
