"""Progress bars (tgvkit.progress_bars): off on request, the threaded kernel runner, and no bar frozen in a notebook
executed without a front end (papermill)."""

import json

import numpy as np
import pytest

import tgvkit as tg
from tgvkit import progress_bars


def test_bars_off_by_environment(monkeypatch):
    monkeypatch.delenv("TQDM_DISABLE", raising=False)
    monkeypatch.setenv("TGVKIT_PROGRESS", "0")
    assert not progress_bars.enabled()
    assert isinstance(progress_bars.bar(10, desc="x"), progress_bars._Quiet)
    monkeypatch.setenv("TGVKIT_PROGRESS", "1")
    assert progress_bars.enabled()
    monkeypatch.setenv("TQDM_DISABLE", "1")  # what the batch runners set for their kernels
    assert not progress_bars.enabled()


def test_run_kernel_returns_and_raises(monkeypatch):
    monkeypatch.setenv("TGVKIT_PROGRESS", "1")
    monkeypatch.delenv("TQDM_DISABLE", raising=False)
    counter = np.zeros(1, dtype=np.int64)

    def kernel(n, counter):
        for i in range(n):
            counter[0] = i + 1
        return n * 2

    # in a thread (the total is above serial_below), and here (below it)
    assert progress_bars.run_kernel(kernel, (1000, counter), counter, 1000, desc="k", serial_below=10) == 2000
    assert counter[0] == 1000
    assert progress_bars.run_kernel(kernel, (3, counter), counter, 3, desc="k", serial_below=10) == 6

    def broken(counter):
        raise ZeroDivisionError("inside the kernel")

    with pytest.raises(ZeroDivisionError, match="inside the kernel"):
        progress_bars.run_kernel(broken, (counter,), counter, 100, desc="k")


def test_simulate_runs_the_same_with_bars_on_and_off(monkeypatch):
    """The threaded run (bars on) gives the result of the direct one (bars off), bit for bit."""
    tram = tg.database.vehicle("Quarter car 1 (Brussels tram)")
    rail = tg.timedomain.seed003_track()
    runs = []
    for flag in ("1", "0"):
        monkeypatch.setenv("TGVKIT_PROGRESS", flag)
        runs.append(tg.timedomain.simulate(tram, rail, 20.0, duration=0.3))
    assert runs[0].sizes["time"] > 5000 / 4  # long enough for the threaded path (serial below 5000 steps)
    np.testing.assert_array_equal(runs[0]["contact_force"].values, runs[1]["contact_force"].values)
    np.testing.assert_array_equal(runs[0]["sleeper_force"].values, runs[1]["sleeper_force"].values)


@pytest.mark.notebook
def test_no_bar_frozen_in_a_notebook_run_by_papermill(tmp_path, monkeypatch):
    """A plain papermill run (not reproduce, which turns bars off): the bar is drawn as a widget, and the saved
    notebook holds no bar text at all, frozen at 0 % or elsewhere."""
    papermill = pytest.importorskip("papermill")
    nbformat = pytest.importorskip("nbformat")
    for name in ("TQDM_DISABLE", "TQDM_DELAY", "TGVKIT_PROGRESS"):
        monkeypatch.delenv(name, raising=False)
    source = (
        "import time\nfrom tgvkit import progress_bars\nprogress_bars.DELAY = 0.2\n"
        "with progress_bars.bar(10, desc='work') as b:\n    for _ in range(10):\n"
        "        time.sleep(0.1)\n        b.update(1)\nprint('done')"
    )
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell(source)]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    path = tmp_path / "bar.ipynb"
    nbformat.write(nb, path)
    papermill.execute_notebook(str(path), str(tmp_path / "out.ipynb"), kernel_name="python3", progress_bar=False)
    executed = json.loads((tmp_path / "out.ipynb").read_text())
    outputs = executed["cells"][0]["outputs"]
    text = json.dumps(outputs)
    assert "done" in text
    assert "%|" not in text and "work:" not in text, text[:500]
    # the bar was drawn (a widget view, then blanked): not merely switched off
    assert any(o.get("output_type") == "display_data" for o in outputs), outputs


def test_power_spectra_counts_its_parts(monkeypatch):
    """A train's power spectra: one bar over the table and forces and each block of frequencies, completed."""
    seen = []

    class Recorder(progress_bars._Quiet):
        def __init__(self, total=None, **kw):
            self.total, self.n = total, 0
            seen.append(self)

    monkeypatch.setattr(progress_bars, "bar", lambda total=None, **kw: Recorder(total, **kw))
    monkeypatch.setattr(tg.constants, "SPECTRUM_BLOCK_BYTES", 2e4)  # several blocks of this small case
    coach = tg.database.vehicle("Mk3 coach")
    tg.spectra.power_spectra(
        coach,
        tg.examples.seed000_track(),
        None,
        30.0,
        np.arange(1.0, 21.0),
        [5.0],
        irregularity={"model": "fra", "roughness": "low"},
        excitation_frequency=np.arange(2.0, 40.0, 4.0),
    )
    (bar,) = seen
    assert bar.total > 2 and bar.n == bar.total
