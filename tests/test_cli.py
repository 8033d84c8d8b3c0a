"""``python -m tgvkit``: exit statuses, one-line errors, failures reported, --out made absolute.

Plumbing only: tiny notebooks written into tmp_path (a bad file needs no
kernel; one test starts a kernel for a notebook that writes one file). The
project's notebooks run in tests/test_notebooks.py.
"""

import json
import os
import re
import subprocess
import sys

import pytest

from tgvkit import cli

KERNELSPEC = {"name": "python3", "display_name": "Python 3", "language": "python"}


def notebook(*sources, parameters="fast = False\nout_path = 'result.txt'"):
    """A notebook (as a dict) with a ``parameters`` cell and one code cell per source."""
    cells = [
        {
            "cell_type": "code",
            "execution_count": None,
            "id": "parameters",
            "metadata": {"tags": ["parameters"]},
            "outputs": [],
            "source": parameters,
        }
    ]
    cells += [
        {
            "cell_type": "code",
            "execution_count": None,
            "id": f"cell{i}",
            "metadata": {},
            "outputs": [],
            "source": source,
        }
        for i, source in enumerate(sources)
    ]
    return {"cells": cells, "metadata": {"kernelspec": KERNELSPEC}, "nbformat": 4, "nbformat_minor": 5}


@pytest.fixture
def folder(tmp_path):
    """Notebooks: 00 is not JSON, 01 is JSON but not a notebook, 02 writes out_path, 03 raises."""
    path = tmp_path / "notebooks"
    path.mkdir()
    (path / "00_not_json.ipynb").write_text("this is not a notebook\n")
    (path / "01_not_notebook.ipynb").write_text(json.dumps({"cells": 3}))
    writes = "import pathlib\n\npathlib.Path(out_path).write_text(f'fast={fast}')"
    (path / "02_writes.ipynb").write_text(json.dumps(notebook(writes)))
    (path / "03_raises.ipynb").write_text(json.dumps(notebook("raise RuntimeError('deliberate\\nfailure')")))
    return path


def one_line(text):
    lines = text.strip().splitlines()
    assert len(lines) == 1, text
    assert "Traceback" not in text
    return lines[0]


@pytest.mark.parametrize(
    "argv, message",
    [
        ([], "the following arguments are required: command"),
        (["reproduce", "--bogus"], "unrecognized arguments: --bogus"),
        (["replay"], "invalid choice: 'replay'"),
    ],
)
def test_bad_options(argv, message, capsys):
    with pytest.raises(SystemExit) as info:
        cli.main(argv)
    assert info.value.code == 2
    captured = capsys.readouterr()
    assert message in one_line(captured.err) and captured.out == ""


def test_missing_empty_or_file_notebooks_folder(tmp_path, capsys):
    out = tmp_path / "out"
    empty = tmp_path / "empty"
    empty.mkdir()
    (tmp_path / "file.ipynb").write_text("{}")
    for notebooks, message in [
        (tmp_path / "missing", "does not exist"),
        (empty, "no notebooks (*.ipynb) in"),
        (tmp_path / "file.ipynb", "is a file, not a folder"),
    ]:
        assert cli.main(["reproduce", "--notebooks", str(notebooks), "--out", str(out)]) == 2
        line = one_line(capsys.readouterr().err)
        assert line.startswith("python -m tgvkit reproduce: error:") and message in line
        assert str(notebooks) in line
    assert not out.exists()  # found before anything is made


def test_unknown_only(folder, tmp_path, capsys):
    # one known prefix does not excuse an unknown one
    assert (
        cli.main(["reproduce", "--notebooks", str(folder), "--out", str(tmp_path / "out"), "--only", "02", "zz"]) == 2
    )
    line = one_line(capsys.readouterr().err)
    assert "['zz']" in line and "00_not_json, 01_not_notebook, 02_writes, 03_raises" in line
    with pytest.raises(cli.UsageError, match="no notebook .* starts with"):
        cli.reproduce(tmp_path / "out", notebooks=folder, only=["zz"])
    assert issubclass(cli.UsageError, ValueError)


def test_out_is_a_file_or_cannot_be_made(folder, tmp_path, capsys):
    existing = tmp_path / "existing.txt"
    existing.write_text("keep me")
    assert cli.main(["reproduce", "--notebooks", str(folder), "--out", str(existing)]) == 2
    assert "is an existing file, not a folder" in one_line(capsys.readouterr().err)
    assert existing.read_text() == "keep me"
    assert cli.main(["reproduce", "--notebooks", str(folder), "--out", str(existing / "sub")]) == 2
    assert "cannot be written" in one_line(capsys.readouterr().err)


@pytest.mark.skipif(not hasattr(os, "geteuid") or os.geteuid() == 0, reason="root writes into read-only folders")
def test_out_not_writable(folder, tmp_path, capsys):
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    try:
        assert cli.main(["reproduce", "--notebooks", str(folder), "--out", str(locked)]) == 2
        assert "cannot be written" in one_line(capsys.readouterr().err)
        assert cli.main(["reproduce", "--notebooks", str(folder), "--out", str(locked / "sub")]) == 2
        assert "cannot be written" in one_line(capsys.readouterr().err)
    finally:
        locked.chmod(0o700)


@pytest.mark.parametrize("where", ["before", "after"])
def test_debug_shows_the_traceback(where, tmp_path, capsys):
    argv = ["reproduce", "--notebooks", str(tmp_path / "missing")]
    argv = ["--debug"] + argv if where == "before" else argv + ["--debug"]
    assert cli.main(argv) == 2
    err = capsys.readouterr().err
    assert "Traceback" in err and "UsageError" in err
    assert err.strip().splitlines()[-1].startswith("python -m tgvkit reproduce: error:")


def test_command_failure_is_one_line(monkeypatch, tmp_path, capsys):
    """An error of the command itself (not of a notebook): status 1, one line, the traceback with --debug."""

    def broken(*args, **kwargs):
        raise OSError("disk full\nsecond line")

    monkeypatch.setattr(cli, "reproduce", broken)
    assert cli.main(["reproduce", "--out", str(tmp_path)]) == 1
    line = one_line(capsys.readouterr().err)
    assert "OSError: disk full second line" in line and "--debug" in line
    assert cli.main(["reproduce", "--out", str(tmp_path), "--debug"]) == 1
    assert "Traceback" in capsys.readouterr().err


@pytest.mark.parametrize("only", ["00", "01"])
def test_not_a_notebook_is_reported(only, folder, tmp_path, capsys):
    """A file that is not a notebook fails alone; index.md is written and lists it (no kernel started)."""
    out = tmp_path / "out"
    assert cli.main(["reproduce", "--notebooks", str(folder), "--out", str(out), "--only", only]) == 1
    captured = capsys.readouterr()
    line = one_line(captured.err)
    assert "1 of 1 notebooks failed" in line and str(out / "index.md") in line
    index = (out / "index.md").read_text()
    name = {"00": "00_not_json", "01": "01_not_notebook"}[only]
    assert f"## {name}.ipynb: failed" in index
    assert "error: cannot read the notebook: " + {"00": "NotJSONError", "01": "TypeError"}[only] in index
    assert "Traceback" in (out / name / "error.txt").read_text()
    assert f"{name}.ipynb  failed" in captured.out


def test_summary_of_a_cell_error():
    class CellError(Exception):  # the attributes of papermill.PapermillExecutionError
        ename, evalue, exec_count = "RuntimeError", "\x1b[31mfirst\nsecond\x1b[0m", 4

    assert cli._summary(CellError()) == "RuntimeError: first second (cell [4])"
    assert cli._summary(ValueError("x" * 500)).endswith("...")
    assert cli._summary(KeyError()) == "KeyError"


def test_python_m_tgvkit_usage_error(tmp_path):
    """The module entry point: status 2 and one line, no traceback."""
    empty = tmp_path / "empty"
    empty.mkdir()
    proc = subprocess.run(
        [sys.executable, "-m", "tgvkit", "reproduce", "--notebooks", str(empty)],
        check=False,
        capture_output=True,
        text=True,
        timeout=300,
        cwd=tmp_path,
    )
    assert proc.returncode == 2
    assert "no notebooks" in one_line(proc.stderr)
    assert not (tmp_path / "reproduced").exists()


@pytest.mark.notebook
def test_relative_out_and_failures_reported(folder, tmp_path, monkeypatch, capsys):
    """A relative --out lands in ./out, not out/<notebook>/out/<notebook>; bad notebooks fail, the others run."""
    pytest.importorskip("papermill")
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)
    status = cli.main(["reproduce", "--fast", "--out", "reproduced", "--notebooks", "../notebooks"])
    captured = capsys.readouterr()
    assert status == 1, captured.err
    out = work / "reproduced"
    assert (out / "02_writes" / "result.txt").read_text() == "fast=True"
    assert (out / "02_writes" / "02_writes.ipynb").exists()
    assert not (out / "02_writes" / "reproduced").exists()
    index = (out / "index.md").read_text()
    assert "## 02_writes.ipynb: ok" in index and "- 02_writes/result.txt" in index
    for name in ("00_not_json", "01_not_notebook", "03_raises"):
        assert f"## {name}.ipynb: failed" in index
    assert "error: RuntimeError: deliberate failure (cell [" in index
    assert f"index: {out / 'index.md'}" in captured.out
    assert re.search(r"^4 notebooks in \d+\.\d s \(wall clock\)$", captured.out, re.M), captured.out
    assert "Traceback" not in captured.err
    assert (
        "3 of 4 notebooks failed (00_not_json.ipynb, 01_not_notebook.ipynb, 03_raises.ipynb)"
        in captured.err.strip().splitlines()[-1]
    )


@pytest.mark.notebook
def test_reproduce_runs_notebooks_at_once(tmp_path, capsys):
    """--jobs 2: two kernels at once (each notebook waits for the other's to start; one after the other, the
    first would wait in vain), the report and index.md in the notebooks' order, each kernel with the batch
    environment (figures inline) and the cores shared out (NUMBA_NUM_THREADS); --jobs 0 is a usage error."""
    pytest.importorskip("papermill")
    folder = tmp_path / "notebooks"
    folder.mkdir()
    meet = tmp_path / "meet"
    meet.mkdir()
    rendezvous = (
        "import os, pathlib, time\n"
        f"meet = pathlib.Path({str(meet)!r})\n"
        "(meet / NAME).touch()\n"
        "deadline = time.monotonic() + 120\n"
        "while len(list(meet.iterdir())) < 2:\n"
        "    assert time.monotonic() < deadline, 'the other notebook did not start'\n"
        "    time.sleep(0.05)\n"
        "assert pathlib.Path.cwd().name == '0' + NAME, pathlib.Path.cwd()\n"
        "pathlib.Path(out_path).write_text(os.environ['MPLBACKEND'] + ' ' + os.environ.get('NUMBA_NUM_THREADS', '-'))"
    )
    for name in ("a", "b"):
        (folder / f"0{name}.ipynb").write_text(json.dumps(notebook(rendezvous.replace("NAME", repr(name)))))
    out = tmp_path / "out"
    env = {k: os.environ.pop(k) for k in ("NUMBA_NUM_THREADS",) if k in os.environ}
    try:
        assert cli.main(["reproduce", "--notebooks", str(folder), "--out", str(out), "--jobs", "2"]) == 0
    finally:
        os.environ.update(env)
    captured = capsys.readouterr()
    assert [line.split()[0] for line in captured.out.splitlines()[:2]] == ["0a.ipynb", "0b.ipynb"]
    index = (out / "index.md").read_text()
    assert index.index("## 0a.ipynb: ok") < index.index("## 0b.ipynb: ok")
    threads = str(max(1, (os.cpu_count() or 1) // 2))
    for name in ("a", "b"):
        assert (out / f"0{name}" / "result.txt").read_text() == f"{cli.BATCH_ENVIRONMENT['MPLBACKEND']} {threads}"
    assert "MPLBACKEND" not in os.environ or os.environ["MPLBACKEND"] != cli.BATCH_ENVIRONMENT["MPLBACKEND"]
    # each kernel in its notebook's folder (papermill's cwd, a process's own: the runs are processes)
    for name in ("a", "b"):
        assert (out / f"0{name}" / f"0{name}.ipynb").is_file()
    assert cli.main(["reproduce", "--notebooks", str(folder), "--out", str(out), "--jobs", "0"]) == 2
    assert "--jobs must be at least 1" in one_line(capsys.readouterr().err)


# -- python -m tgvkit sweep ------------------------------------------------------------------------------------------

DOUBLES = "import xarray as xr\n\nxr.Dataset({'double': ((), 2.0 * speed)}).to_netcdf(out_path, engine='h5netcdf')"


def sweep_notebook(path, body=DOUBLES, parameters="speed = 1.0\nout_path = 'result.nc'"):
    """A tiny notebook of one parameter, ``speed``, that writes ``double`` to its netCDF ``out_path``."""
    path.write_text(json.dumps(notebook(body, parameters=parameters)))
    return path


@pytest.mark.notebook
def test_sweep_rerun_of_a_finished_sweep(tmp_path, capsys):
    """A finished sweep run again computes nothing (any --jobs, and with --scheduler without connecting) and
    rebuilds sweep.nc and sweep.csv from the case files (probe cli_sweep_rerun_finished: it failed with
    ZeroDivisionError for --jobs >= 1)."""
    pytest.importorskip("papermill")
    import xarray as xr

    nb = sweep_notebook(tmp_path / "doubles.ipynb")
    out = tmp_path / "out"
    argv = ["sweep", str(nb), "--param", "speed=1.0,2.0", "--out", str(out)]
    assert cli.main(argv + ["--jobs", "2"]) == 0, capsys.readouterr().err
    assert "2 of 2 cases ran; combined results" in capsys.readouterr().out
    first = xr.load_dataset(out / "sweep.nc", engine="h5netcdf")
    assert first["double"].values.tolist() == [2.0, 4.0] and first.attrs["sweep_cases_computed"] == 2
    assert first["speed"].attrs == {"units": "m s-1", "long_name": "train or load speed"}  # a known name
    for name in ("sweep.nc", "sweep.csv"):
        (out / name).unlink()
    # an unreachable scheduler: nothing to compute, so nothing connects to it
    for extra in (["--jobs", "2"], ["--jobs", "1"], [], ["--scheduler", "tcp://127.0.0.1:9"]):
        assert cli.main(argv + extra) == 0, capsys.readouterr().err
        captured = capsys.readouterr()
        assert one_line(captured.out) == (
            f"all 2 cases were finished earlier; nothing to compute; rebuilt "
            f"{out / 'sweep.nc'} and {out / 'sweep.csv'} from {out / 'cases'}"
        )
        assert captured.err == ""
        again = xr.load_dataset(out / "sweep.nc", engine="h5netcdf")
        assert again["double"].values.tolist() == [2.0, 4.0]
        assert again.attrs["sweep_cases_computed"] == 0 and again.attrs["sweep_cases_reused"] == 2
        assert (out / "sweep.csv").read_text().splitlines()[0] == "speed,double,error"


def test_sweep_usage_errors(tmp_path, capsys):
    """Found before anything runs, exit status 2 and one line naming the option (probe cli_sweep_not_notebook_py,
    cli_sweep_out_unwritable: a .py file was 'no notebook', /proc a FileNotFoundError)."""
    nb = sweep_notebook(tmp_path / "doubles.ipynb")
    script = tmp_path / "script.py"
    script.write_text("print(1)\n")
    assert cli.main(["sweep", str(script), "--param", "speed=1", "--out", str(tmp_path / "o")]) == 2
    line = one_line(capsys.readouterr().err)
    assert f"NOTEBOOK {script} is not a notebook: sweep runs a Jupyter notebook (.ipynb)" in line
    from tgvkit import sweep

    with pytest.raises(ValueError, match=r"sweep.notebook: path .*script.py' is a .py file, not a Jupyter notebook"):
        sweep.notebook(script, {"speed": [1]}, out=tmp_path / "o")
    with pytest.raises(FileNotFoundError, match="sweep.notebook: no notebook"):
        sweep.notebook(tmp_path / "missing.ipynb", {"speed": [1]}, out=tmp_path / "o")
    if os.path.isdir("/proc/self"):
        assert cli.main(["sweep", str(nb), "--param", "speed=1", "--out", "/proc/tgv-sweep"]) == 2
        line = one_line(capsys.readouterr().err)
        assert "--out '/proc/tgv-sweep' cannot be written: " in line and "give a folder you can write to" in line
    (tmp_path / "broken.ipynb").write_text("not JSON")
    assert cli.main(["sweep", str(tmp_path / "broken.ipynb"), "--param", "speed=1", "--out", str(tmp_path / "o")]) == 2
    assert "cannot be read as a Jupyter notebook" in one_line(capsys.readouterr().err)
    (tmp_path / "o").rmdir()
    (tmp_path / "file").write_text("x")
    assert cli.main(["sweep", str(nb), "--param", "speed=1", "--out", str(tmp_path / "file")]) == 2
    assert "--out " in one_line(capsys.readouterr().err)
    assert not (tmp_path / "o").exists()


@pytest.mark.notebook
def test_sweep_rerun_after_editing_the_notebook(tmp_path, capsys):
    """Probe cli_sweep_resume_edited_notebook: after 2*speed -> 3*speed the rerun returned the old results."""
    pytest.importorskip("papermill")
    import xarray as xr

    nb = sweep_notebook(tmp_path / "doubles.ipynb")
    out = tmp_path / "out"
    argv = ["sweep", str(nb), "--param", "speed=1.0,2.0", "--out", str(out)]
    assert cli.main(argv + ["--jobs", "1"]) == 0, capsys.readouterr().err
    capsys.readouterr()
    sweep_notebook(nb, body=DOUBLES.replace("2.0 * speed", "3.0 * speed"))
    # no case of the edited notebook's code in --out: refused, saying what made them and how to go on
    assert cli.main(argv + ["--jobs", "1"]) == 2
    line = one_line(capsys.readouterr().err)
    assert "2 by notebook doubles.ipynb as it was then" in line and "--fresh" in line
    assert cli.main(argv + ["--jobs", "1", "--fresh"]) == 0
    captured = capsys.readouterr()
    assert "2 of 2 cases ran; combined results" in one_line(captured.out)
    assert xr.load_dataset(out / "sweep.nc", engine="h5netcdf")["double"].values.tolist() == [3.0, 6.0]
    # a default of a parameter not swept is the notebook's work too; one case of it there: the other is
    # computed again, with a line saying so
    sweep_notebook(
        nb,
        body=DOUBLES.replace("2.0 * speed", "factor * speed"),
        parameters="speed = 1.0\nfactor = 4.0\nout_path = 'result.nc'",
    )
    assert cli.main(["sweep", str(nb), "--param", "speed=1.0", "--out", str(out), "--fresh"]) == 0
    capsys.readouterr()
    assert cli.main(argv) == 0
    assert f"1 case file in {out / 'cases'} was made by other work" in capsys.readouterr().err
    assert xr.load_dataset(out / "sweep.nc", engine="h5netcdf")["double"].values.tolist() == [4.0, 8.0]
    capsys.readouterr()
    # the same notebook again: nothing to compute
    assert cli.main(argv) == 0
    assert one_line(capsys.readouterr().out).startswith("all 2 cases were finished earlier")


def test_sweep_param_errors(tmp_path, capsys):
    """A --param given twice (probe cli_sweep_param_repeat: the first was dropped, rc 0) or malformed (probe
    cli_sweep_bad_literal: '[1,2' became a string and failed in the notebook) is a usage error naming it."""
    nb = sweep_notebook(tmp_path / "doubles.ipynb")
    out = tmp_path / "out"
    assert cli.main(["sweep", str(nb), "--param", "speed=1,2", "--param", "speed=1", "--out", str(out)]) == 2
    assert (
        "--param speed is given twice ('speed=1,2' and 'speed=1'); give each parameter once, with all its "
        "values: --param speed=v1,v2,..." in one_line(capsys.readouterr().err)
    )
    assert cli.main(["sweep", str(nb), "--param", "speed=[1,2", "--out", str(out)]) == 2
    assert "--param 'speed=[1,2': unbalanced '['" in one_line(capsys.readouterr().err)
    assert not out.exists()
