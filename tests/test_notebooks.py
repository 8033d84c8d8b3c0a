"""Notebooks run through papermill with fast=True; the tests read what they wrote."""

from pathlib import Path

import pandas as pd
import pytest

papermill = pytest.importorskip("papermill")

NOTEBOOKS = Path(__file__).resolve().parent.parent / "notebooks"


def run(name, tmp_path, **parameters):
    out = tmp_path / name
    papermill.execute_notebook(str(NOTEBOOKS / name), str(out), parameters=parameters, kernel_name="python3",
                               progress_bar=False, cwd=str(tmp_path))
    return out


@pytest.mark.notebook
def test_vehicle_database_notebook(tmp_path):
    csv = tmp_path / "database" / "vehicles.csv"
    run("03_vehicle_database.ipynb", tmp_path, fast=True, out_path=str(csv))
    table = pd.read_csv(csv, index_col="name")
    assert len(table) >= 25
    assert table["source"].notna().all()
    mk3 = table.loc["Mk3 coach"]
    assert mk3["hertz_stiffness"] == pytest.approx(2.42e9, rel=0.01)
    # the Mk3 body bounce on rigid rails (checked against a hand-written solution in test_vehicle.py)
    assert mk3["body_bounce_frequency"] == pytest.approx(0.9153, abs=1e-3)
    assert (table["body_bounce_frequency"].dropna() > 0.3).all()
    for png in ("unsprung_mass.png", "natural_frequencies.png", "axle_layouts.png"):
        assert (csv.parent / png).stat().st_size > 5000
