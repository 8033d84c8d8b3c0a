"""Running a sweep's cases: here, one after the other; on worker processes of this machine (spawned, each given
its share of the cores for its Numba kernels, a process that dies losing only its case); or on a dask.distributed
cluster (the work sent to each worker once). The work goes to the workers pickled (cloudpickle); each case's
result comes back as it ends and is written to its case file where the sweep has an ``out``."""

from __future__ import annotations

import os
import warnings
from pathlib import Path

import numpy as np
import xarray as xr

from .grid import scenario_changes
from .results import write_case


def _as_dataset(result) -> xr.Dataset:
    if isinstance(result, xr.Dataset):
        return result
    if isinstance(result, xr.DataArray):
        return result.to_dataset(name=result.name or "result")
    if np.ndim(result) == 0 and np.isscalar(result) or isinstance(result, np.generic):
        return xr.Dataset({"result": ((), result)})
    raise TypeError(
        f"sweep: the computation must return an xarray Dataset or DataArray, or a number; got {type(result).__name__}"
    )


def _cover(target, cases, names):
    """Extend the target scenario's ground tables once to what the cases on its ground need (their tracks and
    speeds), so that the cases, which inherit them (Scenario.with_changes), build none of their own."""
    others = []
    for _, point in cases:
        try:
            case, speed = scenario_changes(target, **dict(zip(names, point)))
        except Exception:  # noqa: BLE001 - the case records its own error when it runs
            continue
        if case.ground == target.ground:
            others.append(case.with_changes(speeds=[speed]) if speed is not None else case)
    if others:
        for depth in {0.0, target.depth}:
            target.table(depth, others=others)


def _dask_threads(client) -> dict:
    """The Numba threads of a task on each worker of a dask cluster ``{address: n}``: the cores of the
    worker's host divided by the task slots (threads) of all the workers on that host, at least 1, so that
    the kernels of concurrent tasks do not fight (each worker's Numba would otherwise take every core of
    its host). Workers that join later keep their own setting."""
    workers = client.scheduler_info(n_workers=-1)["workers"]
    cores = client.run(os.cpu_count)
    slots = {}
    for w in workers.values():
        slots[w["host"]] = slots.get(w["host"], 0) + int(w["nthreads"])
    return {
        address: max(1, int(cores[address]) // max(slots[w["host"]], 1))
        for address, w in workers.items()
        if cores.get(address)
    }


def _numba_threads(threads: int):
    """Give this process's Numba kernels ``threads`` threads (0: keep its setting)."""
    if threads:
        try:
            import numba

            numba.set_num_threads(max(1, min(threads, numba.config.NUMBA_NUM_THREADS)))
        except Exception:  # noqa: BLE001 - a worker without numba threads keeps its own setting
            pass


def _error(err: BaseException) -> str:
    """A failed case's message (``error``)."""
    if isinstance(err, SystemExit):
        return f"SystemExit: {err.code!r} (the case called sys.exit; recorded as its failure, the sweep went on)"
    return f"{type(err).__name__}: {err}"


def run_cases(work, cases, names, out, marks, report) -> int:
    """The cases of one task, one after the other, here: ``report(index, Dataset or None, error or None)`` for
    each as it ends; returns the ground tables built. A case that raises (or calls sys.exit) is reported as
    failed and the next one runs. ``marks``: the work's fingerprint and its words, written into each case file."""
    kind, target, quantity, call = work
    scenario = target
    before = 0 if kind == "function" else target.table_builds
    if kind != "function" and target.ground is not None:
        try:
            _cover(target, cases, names)
        except Exception:  # noqa: BLE001 - only a shortcut: each case builds what it needs, or fails with its error
            pass
    for index, point in cases:
        params = dict(zip(names, point))
        try:
            if kind == "function":
                ds = _as_dataset(target(**params))
            else:
                scenario, speed = scenario_changes(scenario if kind == "scenario-chain" else target, **params)
                method = getattr(scenario, quantity)
                ds = _as_dataset(method(speed, **call) if speed is not None else method(**call))
            if out is not None:
                write_case(ds, Path(out), names, point, *marks)
        except (Exception, SystemExit) as err:  # noqa: BLE001 - a failed case is recorded, not raised
            report(index, None, _error(err))
            continue
        report(index, ds, None)
    return scenario.table_builds - before if kind != "function" else 0


def _held(work: bytes) -> bytes:
    """The pickled work as a dask task's result (see :func:`on_cluster`)."""
    return work


def _task(payload: bytes, work: bytes):
    """One task on a dask worker: the cases of one group; ``([(index, Dataset or None, error)], builds)``.
    ``payload``: the pickled ``(cases, names, out, fingerprint, threads)``; ``work``: the pickled work, sent
    to each worker of the cluster once."""
    import cloudpickle

    work = cloudpickle.loads(work)
    cases, names, out, fingerprint, threads = cloudpickle.loads(payload)
    if isinstance(threads, dict):  # this worker's share (_dask_threads)
        from distributed import get_worker

        threads = threads.get(get_worker().address, 0)
    _numba_threads(threads)
    results = []
    builds = run_cases(work, cases, names, out, fingerprint, lambda *case: results.append(case))
    return results, builds


def _worker(conn, work: bytes, threads: int):
    """A local worker process: the work unpickled once, then the tasks the parent sends (``b""``: stop), each
    case's result sent back as it ends (so that a worker that dies loses only the case it was computing)."""
    import pickle
    import signal

    import cloudpickle

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C reaches the parent, which stops the workers
    _numba_threads(threads)
    broken = None
    try:
        work = cloudpickle.loads(work)
    except BaseException as exc:  # noqa: BLE001 - every case of this worker reports it
        broken = f"the work could not be unpickled in a worker process: {type(exc).__name__}: {exc}"

    def report(index, ds, error):
        try:
            message = pickle.dumps(("case", index, ds, error), protocol=pickle.HIGHEST_PROTOCOL)
        except Exception as exc:  # noqa: BLE001
            message = pickle.dumps(
                (
                    "case",
                    index,
                    None,
                    f"the case's result cannot be pickled back from its worker process: {type(exc).__name__}: {exc}",
                )
            )
        conn.send_bytes(message)

    while True:
        try:
            payload = conn.recv_bytes()
        except (EOFError, OSError):
            return
        if not payload:
            return
        cases, names, out, fingerprint = cloudpickle.loads(payload)
        if broken:
            for index, _ in cases:
                report(index, None, broken)
            builds = 0
        else:
            builds = run_cases(work, cases, names, out, fingerprint, report)
        conn.send_bytes(pickle.dumps(("done", builds)))


def _lost(exitcode) -> str:
    """The error of a case whose worker process ended while computing it."""
    import signal

    if exitcode is not None and exitcode < 0:
        try:
            how = f"was killed by {signal.Signals(-exitcode).name}"
        except ValueError:
            how = f"was killed by signal {-exitcode}"
    else:
        how = f"ended with exit status {exitcode}"
    return (
        f"WorkerLost: the worker process computing this case {how} (os._exit, a crash in compiled code, or "
        "the system's out-of-memory killer); the other cases went on"
    )


def local_pool(work: bytes, tasks, names, out, fingerprint, n_proc: int, threads: int, report) -> int:
    """The tasks on ``n_proc`` spawned worker processes of this machine; ``report`` per case as it ends; returns
    the ground tables built. The work goes to each process once, when it starts. A process that dies takes
    only the case it was computing (reported as failed); the rest of its task goes back to the queue and a new
    process takes its place."""
    import collections
    import multiprocessing
    import pickle
    from multiprocessing.connection import wait

    import cloudpickle

    context = multiprocessing.get_context("spawn")
    queue = collections.deque(tasks)
    busy = {}  # connection -> [process, the cases of its task not yet reported]
    builds = 0

    def give(conn):
        task = queue.popleft() if queue else []
        busy[conn][1] = list(task)
        try:
            conn.send_bytes(cloudpickle.dumps((task, names, out, fingerprint)) if task else b"")
        except OSError:  # the process has died: found by the loop, which blames its task's first case
            pass

    def start():
        here, there = context.Pipe()
        # not a daemon: a case may start processes of its own
        process = context.Process(target=_worker, args=(there, work, threads), name="tgvkit sweep worker")
        process.start()
        there.close()
        busy[here] = [process, []]
        give(here)

    try:
        for _ in range(min(n_proc, len(queue))):
            start()
        while busy:
            for conn in wait(list(busy)):
                process, left = busy[conn]
                try:
                    message = pickle.loads(conn.recv_bytes())
                except (EOFError, OSError):  # the process ended: when told to, or died
                    del busy[conn]
                    conn.close()
                    process.join()
                    if left:
                        report(left[0][0], None, _lost(process.exitcode))
                        if left[1:]:
                            queue.appendleft(left[1:])
                    if queue and len(busy) < n_proc:
                        start()
                    continue
                except Exception as exc:  # noqa: BLE001 - a result that cannot be unpickled here
                    message = (
                        "case",
                        left[0][0],
                        None,
                        f"the case's result cannot be read back from its worker process: {type(exc).__name__}: {exc}",
                    )
                if message[0] == "case":
                    _, index, ds, error = message
                    busy[conn][1] = [c for c in left if c[0] != index]
                    report(index, ds, error)
                else:
                    builds += message[1]
                    give(conn)
    finally:
        for conn, (process, _) in busy.items():  # stopped early (an error here, Ctrl-C)
            process.terminate()
            conn.close()
        for process, _ in busy.values():
            process.join(10)
    return builds


def on_cluster(client, work, tasks, names, out, fingerprint, report, owner) -> int:
    """The tasks on a dask.distributed cluster (a Client, or a scheduler's address connected to here); ``report``
    per case; returns the ground tables built. A task that fails as a whole (its worker died more often than
    the scheduler allows, KilledWorker) reports its cases failed with that error."""
    import cloudpickle
    from distributed import Client, as_completed

    if not isinstance(client, (str, Client)):
        raise TypeError(
            f"{owner}: client must be a dask.distributed.Client or a scheduler address such as "
            f"'tcp://10.0.0.1:8786'; got {client!r} ({type(client).__name__})"
        )
    work = pickled_work(work, owner, "a dask cluster")
    own = isinstance(client, str)
    cl = Client(client) if own else client
    builds = 0
    try:
        threads = _dask_threads(cl)
        # the work (the function and what it captures, such as a ground table, or the scenario and its
        # tables) goes to each worker once, not with every task: the result of a task of its own, which the
        # workers fetch from the one that holds it; not scattered, since scattered data dies with the workers
        # that hold it (a case that kills its worker would take the work, and so every case, with it), while
        # the scheduler computes a task's result again
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", message=".*[Ll]arge graph")
            shared = cl.submit(_held, work, pure=False)
        futures = {
            cl.submit(_task, cloudpickle.dumps((todo, names, out, fingerprint, threads)), shared, pure=False): todo
            for todo in tasks
        }
        for future in as_completed(futures):
            try:
                batch, n_built = future.result()
            except Exception as exc:  # noqa: BLE001 - KilledWorker, or a worker that cannot unpickle the work
                if type(exc).__name__ == "KilledWorker":
                    error = (
                        "WorkerLost: every dask worker that ran the task of this case died while running it "
                        "(KilledWorker: os._exit, a crash in compiled code, or out of memory); the other "
                        "tasks went on"
                    )
                else:
                    error = f"the dask task of this case failed: {type(exc).__name__}: {exc}"
                for index, _ in futures[future]:
                    report(index, None, error)
                continue
            builds += n_built
            for case in batch:
                report(*case)
    finally:
        if own:
            cl.close()
    return builds


def pickled_work(work, owner: str, where: str) -> bytes:
    """The work pickled for workers, or an error saying that it must be picklable and what to do instead."""
    import cloudpickle

    what = "function (and what it captures)" if work[0] == "function" else "scenario (and the call's arguments)"
    try:
        return cloudpickle.dumps(work)
    except Exception as exc:  # noqa: BLE001 - cloudpickle and pickle raise many kinds
        raise TypeError(
            f"{owner}: the {what} must be picklable to run on {where}: cloudpickle cannot pickle it "
            f"({type(exc).__name__}: {exc}); run the cases in this process with processes=0 (nothing is "
            "pickled then), or have the function open what it needs (files, locks, connections) "
            "itself instead of capturing it"
        ) from None
