"""Benchmark: a speed x pad-stiffness sweep (``tg.sweep.run``), serial against worker processes and a
dask.distributed LocalCluster, and the per-case overhead of the papermill path (``tg.sweep.notebook``).

The case: the seed 000 track (its pad stiffness changed) and ground; the rail deflection under a unit
load moving at the speed (``tg.track.moving_load``, x = 0) and the ground's vertical displacement at
10 m from the centre line (``tg.track.ground_response``, x = 0), from one ground table built here over
the grid's speeds and captured by the case function (so that every worker reads the same table and no
case builds its own). The grid is 10 speeds (10-100 m/s) x 10 pad stiffnesses (1e8-3e9 N m-2, log
spaced): 100 cases (``--quick``: 3 x 3). Timed in this process, one after the other:

- serial: ``processes=0`` (the cases in this process, Numba on every core);
- local: ``processes=2`` (spawned worker processes, Numba threads shared out between them);
- dask: a ``distributed.LocalCluster`` of 2 worker processes, 1 thread each (``client=``);

each with its ratio to the serial time; the three results must be identical (asserted, bit for bit).
Then the papermill path: a trivial notebook (one parameter, one netCDF written) swept over a few
values with ``tg.sweep.notebook`` (one kernel per case, ``processes=1``), against the same
computation as an in-process function through ``tg.sweep.run``: the difference per case is the
overhead of a notebook case (a kernel start, papermill's execution and the files).

    python benchmarks/sweep.py [--quick] [--notebook-cases 4]
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import tempfile
import time
import warnings
from pathlib import Path

os.environ.setdefault("TQDM_DISABLE", "1")  # progress bars would interleave with the table

import numpy as np
import xarray as xr

import tgvkit as tg


def timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t0


def make_case(track, ground, table, offset=10.0):
    """The case function of the sweep: rail deflection and ground displacement at ``offset`` [m N-1]."""

    def case(speed, pad_stiffness):
        changed = dataclasses.replace(track, pad_stiffness=pad_stiffness)
        rail = tg.track.moving_load(changed, ground, speed, x=[0.0], table=table)["rail"]
        w = tg.track.ground_response(changed, ground, speed, x=[0.0], offset=[offset], table=table)["w"]
        return xr.Dataset({"rail": rail.isel(x=0, drop=True), "ground": w.isel(x=0, offset=0, drop=True)})

    return case


TRIVIAL_NOTEBOOK = {
    "parameters": 'value = 1.0\nout_path = "result.nc"',
    "body": (
        'import xarray as xr\nxr.Dataset({"double": ((), 2 * float(value))}).to_netcdf(out_path, engine="h5netcdf")'
    ),
}


def write_trivial_notebook(path: Path) -> Path:
    import nbformat

    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    params = nbformat.v4.new_code_cell(TRIVIAL_NOTEBOOK["parameters"])
    params.metadata["tags"] = ["parameters"]
    nb.cells = [params, nbformat.v4.new_code_cell(TRIVIAL_NOTEBOOK["body"])]
    nbformat.write(nb, path)
    return path


def source_digest() -> str:
    """A digest of tgvkit's Python sources: workers started later import what is on disk then."""
    import hashlib

    root = Path(tg.__file__).parent
    digest = hashlib.sha1()
    for path in sorted(root.rglob("*.py")):
        digest.update(path.read_bytes())
    return digest.hexdigest()


def double(value):
    return xr.Dataset({"double": ((), 2 * float(value))})


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true", help="a 3 x 3 grid instead of 10 x 10")
    parser.add_argument("--notebook-cases", type=int, default=4, help="cases of the papermill sweep")
    args = parser.parse_args()

    n = 3 if args.quick else 10
    speeds = np.linspace(10.0, 100.0, n)
    pads = np.geomspace(1e8, 3e9, n)
    grid = {"speed": speeds, "pad_stiffness": pads}
    track, ground = tg.examples.seed000_track(), tg.examples.seed000_ground()
    digest = source_digest()

    table, t_table = timed(lambda: tg.track.ground_table(track, ground, speeds, x_extent=1.0, transfer=True))
    case = make_case(track, ground, table)
    case(speed=float(speeds[0]), pad_stiffness=float(pads[0]))  # compile (or load) the kernels here first

    rows = []
    serial, t_serial = timed(lambda: tg.sweep.run(case, grid, processes=0, progress=False))
    rows.append(("serial (processes=0)", t_serial))
    local, t_local = timed(lambda: tg.sweep.run(case, grid, processes=2, progress=False))
    rows.append(("local processes (processes=2)", t_local))

    from distributed import Client, LocalCluster

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # dask's notes on ports and large graphs
        (cluster, client), t_start = timed(
            lambda: (lambda c: (c, Client(c)))(
                LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
            )
        )
        try:
            remote, t_dask = timed(lambda: tg.sweep.run(case, grid, client=client, progress=False))
        finally:
            client.close()
            cluster.close()
    rows.append(("dask LocalCluster (2 workers x 1 thread)", t_dask))

    assert not serial["failed"].any(), f"serial: failed cases {serial['error'].values[serial['failed'].values]}"
    differences = {}
    for name, other in (("local", local), ("dask", remote)):
        assert not other["failed"].any(), f"{name}: failed cases {other['error'].values[other['failed'].values]}"
        for var in ("rail", "ground"):
            a, b = serial[var].values, other[var].values
            differences[name, var] = (int(np.sum(a != b)), float(np.max(np.abs(a - b)) / np.max(np.abs(a))))
    unequal = {k: v for k, v in differences.items() if v[0]}
    changed = (
        " (tgvkit's sources changed during the run: the workers may have run other code)"
        if source_digest() != digest
        else ""
    )
    assert not unequal, (
        f"results differ from the serial run{changed}: (cases differing, largest difference "
        f"over the largest value) {unequal}"
    )

    # the papermill path against the in-process call of the same trivial computation
    values = [float(v) for v in range(1, args.notebook_cases + 1)]
    with tempfile.TemporaryDirectory() as tmp:
        nb = write_trivial_notebook(Path(tmp) / "trivial.ipynb")
        nb_result, t_nb = timed(
            lambda: tg.sweep.notebook(nb, {"value": values}, out=Path(tmp) / "nb", processes=1, progress=False)
        )
    fn_result, t_fn = timed(lambda: tg.sweep.run(double, {"value": values}, processes=0, progress=False))
    assert np.array_equal(nb_result["double"].values, fn_result["double"].values)
    per_case = (t_nb - t_fn) / len(values)

    print(
        f"cores: {os.cpu_count()}, numba threads: {tg._numba.numba.get_num_threads()}; "
        f"grid {n} speeds x {n} pad stiffnesses = {n * n} cases; ground table built once in {t_table:.2f} s; "
        f"LocalCluster started in {t_start:.2f} s (not counted)"
    )
    print(f"{'path':44s} {'seconds':>9s} {'per case':>9s} {'ratio to serial':>16s}")
    for name, t in rows:
        print(f"{name:44s} {t:9.2f} {t / (n * n):9.3f} {t / t_serial:16.3f}")
    print("results identical (rail and ground, bit for bit): serial = local = dask")
    print(
        f"papermill: {len(values)} notebook cases in {t_nb:.2f} s against {t_fn:.3f} s in process: "
        f"{per_case:.2f} s overhead per notebook case"
    )
    rail = np.abs(serial["rail"]).max()
    print(
        f"largest |rail deflection| over the grid {float(rail):.3e} m/N, "
        f"largest |ground w at 10 m| {float(np.abs(serial['ground']).max()):.3e} m/N"
    )


if __name__ == "__main__":
    np.seterr(all="ignore")
    main()
