"""Files a user names or damages: special targets, false diagnoses, damaged and misnamed files, job logs, small CLI edges.

In-process: the command through ``stickslip.cli.main``, the writers and the
integrity checks called directly; tests/unit/test_robust_files_pipeline.py holds
the few that need a real process or Snakemake.
"""

from __future__ import annotations

import copy
import errno
import logging
import os
import shutil
import stat
import sys

import numpy as np
import pytest
import xarray as xr
import yaml
from damaged import damaged_copy
from runs import REPO

from stickslip import logs, netcdf, storage
from stickslip.cli import main
from stickslip.products import integrity
from stickslip.products.datasets import combine_points
from stickslip.simulation.grid import Point, RunGrid
from stickslip.simulation.pooling import MIN_REPLICAS
from stickslip.simulation.replicas import simulate_dict
from stickslip.workflow.configuration import ConfigError, check_run

TINY = ["--intervals", "50", "--burn-in", "5", "--replicas", "2", "--seed", "3"]
SCHEMA = REPO / "config/schema.yaml"


def _dataset():
    return xr.Dataset(
        {"v": ("x", np.linspace(0.0, 1.0, 2000))}, coords={"x": np.arange(2000)}, attrs={"title": "a test product"}
    )


# ---------------------------------------------------------------------------
# A destination that is not a regular file is refused, never replaced
# ---------------------------------------------------------------------------


def test_simulate_output_refuses_a_symbolic_link_and_leaves_it_and_its_target(tmp_path, capsys):
    real = tmp_path / "real.nc"
    real.write_text("the user's file\n")
    link = tmp_path / "link.nc"
    link.symlink_to(real)
    with pytest.raises(SystemExit) as exit_:  # a bad --output value: argparse's status, as any bad value
        main(["simulate", "0.5", *TINY, "--output", str(link)])
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert f"{link} exists and is a symbolic link" in err and "not a regular file" in err
    assert link.is_symlink() and os.readlink(link) == str(real)
    assert real.read_text() == "the user's file\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link.nc", "real.nc"]


def test_simulate_output_refuses_a_fifo(tmp_path, capsys):
    fifo = tmp_path / "fifo.nc"
    os.mkfifo(fifo)
    with pytest.raises(SystemExit) as exit_:
        main(["simulate", "0.5", *TINY, "--output", str(fifo)])
    assert exit_.value.code == 2
    assert f"{fifo} exists and is a FIFO" in capsys.readouterr().err
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fifo.nc"]


@pytest.mark.parametrize(
    "write",
    [
        lambda path: storage.write_text("new\n", path),
        lambda path: storage.write_json({"a": 1}, path),
        lambda path: netcdf.write_dataset(_dataset(), path),
        lambda path: netcdf.write_numeric_dataset(_dataset().to_dict(data="array"), path),
    ],
    ids=["text", "json", "dataset", "numeric_dataset"],
)
def test_every_writer_refuses_a_target_that_is_not_a_regular_file(tmp_path, write):
    real = tmp_path / "real"
    real.write_text("old\n")
    (tmp_path / "link").symlink_to(real)
    os.mkfifo(tmp_path / "fifo")
    for name in ("link", "fifo"):
        with pytest.raises(FileExistsError, match="not a regular file"):
            write(tmp_path / name)
    assert (tmp_path / "link").is_symlink() and stat.S_ISFIFO(os.lstat(tmp_path / "fifo").st_mode)
    assert real.read_text() == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fifo", "link", "real"]
    write(real)  # a regular file is replaced, as before
    assert real.read_bytes() != b"old\n"


def test_a_target_made_a_link_during_the_write_is_refused_before_the_rename(tmp_path):
    target, other = tmp_path / "a.md", tmp_path / "other.md"
    other.write_text("someone else's\n")
    with pytest.raises(FileExistsError, match="symbolic link"), storage.atomic_path(target) as tmp:
        tmp.write_text("new\n")
        target.symlink_to(other)
    assert target.is_symlink() and other.read_text() == "someone else's\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.md", "other.md"]


# ---------------------------------------------------------------------------
# "No space left" only when the error or the device says so
# ---------------------------------------------------------------------------


@pytest.mark.skipif(not os.path.isdir("/proc/self"), reason="needs Linux's /proc")
def test_a_path_in_proc_is_not_called_a_full_disk(capsys):
    assert main(["simulate", "0.5", *TINY, "--output", "/proc/stickslip-test.nc"]) == 1
    err = capsys.readouterr().err
    assert "/proc/stickslip-test.nc" in err and "No space" not in err and "Free some space" not in err


def test_an_errno_other_than_enospc_is_not_a_full_disk_even_on_a_full_device(tmp_path, monkeypatch):
    full = os.statvfs_result((4096, 4096, 1000, 0, 0, 1000, 0, 0, 0, 255))
    monkeypatch.setattr(storage.os, "statvfs", lambda folder: full)
    with pytest.raises(PermissionError) as caught, storage.atomic_path(tmp_path / "a.md"):
        raise PermissionError(errno.EACCES, "denied")
    assert "No space" not in str(caught.value)
    with pytest.raises(OSError, match="No space left") as caught, storage.atomic_path(tmp_path / "a.md"):
        raise OSError(errno.EDQUOT, "quota exceeded")
    assert caught.value.errno == errno.ENOSPC


def test_a_file_system_without_blocks_is_not_a_full_one(tmp_path, monkeypatch):
    """/proc and /sys report 0 free blocks of 0: a library error there is not a full disk."""
    pseudo = os.statvfs_result((4096, 4096, 0, 0, 0, 0, 0, 0, 4096, 255))
    monkeypatch.setattr(storage.os, "statvfs", lambda folder: pseudo)
    with pytest.raises(RuntimeError, match="HDF error"), storage.atomic_path(tmp_path / "a.nc"):
        raise RuntimeError("NetCDF: HDF error")


# ---------------------------------------------------------------------------
# A damaged NetCDF file: a ValueError naming it, not the library's bare RuntimeError
# ---------------------------------------------------------------------------


def test_a_damaged_file_is_a_value_error_naming_it_in_read_wall_law_and_info(tmp_path, capsys):
    good = tmp_path / "good.nc"
    netcdf.write_dataset(_dataset(), good)
    damaged = damaged_copy(good, tmp_path)
    with pytest.raises(ValueError, match=f"HDF error while reading {damaged}"):
        netcdf.read_dataset(damaged)
    assert main(["info", str(damaged)]) == 1
    err = capsys.readouterr().err
    assert err.startswith("stickslip info: error: ") and str(damaged) in err and len(err.splitlines()) == 1


# ---------------------------------------------------------------------------
# Temporary files left by killed writes: listed by verify, removed with --remove
# ---------------------------------------------------------------------------


def test_verify_lists_leftover_temporary_files_and_removes_them(tmp_path, capsys):
    results = tmp_path / "results"
    (results / "points").mkdir(parents=True)
    names = [results / "test/dataset.nc", results / "points/d/c/T0.5.nc", results / "test/stamps/fit.json"]
    leftovers = []
    for name in names:
        with pytest.raises(RuntimeError), storage.atomic_path(name) as tmp:  # the names the writers give them
            raise RuntimeError("interrupted")  # atomic_path removes its temporary file then...
        tmp.write_bytes(b"half written")  # ...which a SIGKILL gives it no chance to do
        leftovers.append(tmp)
    kept = [results / "test/.snakemake_timestamp", results / "test/.hidden.tmp.nc", results / "test/notes.tmp.nc"]
    for path in kept:
        path.write_text("not ours\n")

    assert main(["verify", str(results)]) == 1
    out = capsys.readouterr().out
    for leftover in leftovers:
        assert f"{leftover}: temporary file of a write that did not finish" in out and leftover.exists()
    assert "3 temporary files" in out and "verify --remove" in out
    assert not any(str(path) in out for path in kept)

    assert main(["verify", "--remove", str(results)]) == 0
    assert "removed 3 temporary files" in capsys.readouterr().out
    assert not any(leftover.exists() for leftover in leftovers) and all(path.exists() for path in kept)
    assert main(["verify", str(results)]) == 0


def test_verify_help_says_what_remove_does_to_temporary_files(capsys):
    with pytest.raises(SystemExit):
        main(["verify", "--help"])
    out = " ".join(capsys.readouterr().out.split())
    assert "temporary files" in out and "a write under way" in out


# ---------------------------------------------------------------------------
# A point moved to another point's name, its checksum recomputed
# ---------------------------------------------------------------------------

POINT = dict(
    distribution=None, fluctuating="P", integrator="exact", tau=1.0, mu=0.6438, intervals=50, burn_in=5, replicas=2,
    seed=3,
)  # fmt: skip


def _grid(T=(0.2, 0.5), distribution=None):
    spec = distribution or {"family": "mueth", "a": 3.0, "b": 0.75, "beta": 1.5}
    config = {
        "name": "t",
        "grid": {"distribution": {"d": spec}, "T": list(T)} | {k: [v] for k, v in POINT.items() if k != "distribution"},
    }
    return RunGrid(config), config


def _write_points(results, grid):
    paths = []
    for point in grid.points():
        contents = simulate_dict(
            [point.T],
            distribution=grid.distributions["d"],
            stream=point.stream,
            **{k: getattr(point, k) for k in POINT if k != "distribution"},
        )
        path = results / point.path
        netcdf.write_numeric_dataset(contents, path)
        integrity.write_checksum(path)
        paths.append(path)
    return paths


def test_a_point_moved_to_another_points_name_is_found_by_verify_and_removed(tmp_path, capsys):
    results = tmp_path / "results"
    grid, _ = _grid()
    low, high = _write_points(results, grid)
    shutil.copy(low, high)  # T' = 0.2 under the name of T' = 0.5
    integrity.write_checksum(high)
    assert integrity.damage(high, full=False) is None  # the size and the checksum agree

    problem = integrity.damage(high)
    assert "T = 0.2 where its name says 0.5" in problem and "stickslip verify --remove" in problem
    assert integrity.damage(low) is None
    with pytest.raises(integrity.CorruptPoint, match=r"T = 0\.2 where its name says 0\.5.*stickslip verify --remove"):
        integrity.read_verified_parts(high)  # what the aggregate job reads with
    with pytest.raises(integrity.CorruptPoint, match=r"T = 0\.2 where its name says 0\.5.*stickslip verify --remove"):
        integrity.read_verified_point(high)

    assert main(["verify", str(results)]) == 1
    out = capsys.readouterr().out
    assert str(high) in out and str(low) not in out
    assert main(["verify", "--remove", str(results)]) == 0
    assert not high.exists() and not integrity.checksum_path(high).exists() and low.exists()


def test_a_point_moved_to_another_distributions_folder_is_found(tmp_path):
    results = tmp_path / "results"
    (point,) = _write_points(results, _grid(T=(0.5,))[0])
    other_grid, _ = _grid(T=(0.5,), distribution={"family": "uniform"})
    moved = results / other_grid.points()[0].path
    moved.parent.mkdir(parents=True)
    shutil.move(point, moved)
    integrity.write_checksum(moved)
    problem = integrity.damage(moved)
    assert problem is not None and "distribution = 'mueth_" in problem and "where its name says 'uniform" in problem


def test_every_field_of_a_points_name_is_read_back():
    point = Point("mueth_a=3.0_cut=0.2-inf", "T", "euler-0.01", 0.5, 1e-3, 100, 0, 2, 7, 0.25, stream=2)
    assert Point.from_path(f"/somewhere/results/{point.path}") == point
    assert Point.from_path("/tmp/T0.5.nc") is None


def test_the_aggregate_error_for_a_misplaced_point_names_the_remedy(tmp_path):
    grid, config = _grid()
    low, _high = (netcdf.read_dataset(path) for path in _write_points(tmp_path / "results", grid))
    with pytest.raises(ValueError, match=r"does not match .*T0\.5\.nc.*stickslip verify --remove.*rerun"):
        combine_points([low, low], grid, config)
    # As the aggregate job gives them: the points' arrays, no dataset each.
    parts = low.to_dict(data="array")
    with pytest.raises(ValueError, match=r"does not match .*T0\.5\.nc: it holds T' = 0\.2, mu = 0\.6438"):
        combine_points([parts, parts], grid, config)


def test_a_run_dataset_from_its_points_arrays_is_the_one_from_their_datasets(tmp_path):
    grid, config = _grid(T=(0.2, 0.5, 0.8))
    paths = _write_points(tmp_path / "results", grid)
    from_datasets = combine_points([integrity.read_verified_point(path) for path in paths], grid, config)
    from_parts = combine_points([integrity.read_verified_parts(path) for path in paths], grid, config)
    for ds in (from_datasets, from_parts):
        ds.attrs.pop("history", None)
    xr.testing.assert_identical(from_parts, from_datasets)
    for name in from_datasets.variables:
        assert from_parts[name].values.tobytes() == from_datasets[name].values.tobytes(), name
    # Each point where its name puts it: the file's own values, bit for bit.
    for path, point in zip(paths, grid.points(), strict=True):
        alone = netcdf.read_dataset(path)
        got = from_parts["velocity_mean"].sel(T=point.T).values[: point.replicas]
        assert got.tobytes() == alone["velocity_mean"].values[0].tobytes(), path


def test_a_damaged_point_is_refused_by_the_aggregate_reader_naming_it(tmp_path):
    grid, _ = _grid(T=(0.5,))
    (path,) = _write_points(tmp_path / "results", grid)
    content = path.read_bytes()
    path.write_bytes(content[:-8])
    with pytest.raises(integrity.CorruptPoint, match=f"{path}: {len(content) - 8} bytes, but {len(content)} were"):
        integrity.read_verified_parts(path)
    flipped = bytearray(content)
    flipped[-5] ^= 4
    path.write_bytes(bytes(flipped))
    with pytest.raises(integrity.CorruptPoint, match=f"{path}: its content differs .*sha256 mismatch"):
        integrity.read_verified_parts(path)
    path.write_bytes(content)
    integrity.checksum_path(path).unlink()
    with pytest.raises(integrity.CorruptPoint, match=r"its checksum file .* is missing"):
        integrity.read_verified_parts(path)


# ---------------------------------------------------------------------------
# A job's uncaught exception goes to its log
# ---------------------------------------------------------------------------


@pytest.fixture
def restored_logging(monkeypatch):
    """Put back the root logger and sys.excepthook that start_log changes."""
    monkeypatch.setattr(sys, "excepthook", sys.excepthook)
    handlers, level = logging.root.handlers[:], logging.root.level
    yield
    for handler in logging.root.handlers:
        if handler not in handlers:
            handler.close()
    logging.root.handlers[:] = handlers
    logging.root.setLevel(level)
    logging.captureWarnings(False)


def test_an_uncaught_exception_of_a_job_goes_to_its_log(tmp_path, capsys, restored_logging):
    log = tmp_path / "logs/aggregate.log"
    logs.start_log(log)
    logs.start_log(log)  # twice, as a script that logs again: one record
    try:
        raise integrity.CorruptPoint("results/points/x/T0.5.nc: it holds another point; remove it")
    except integrity.CorruptPoint:
        sys.excepthook(*sys.exc_info())  # what Python calls for an exception that ends the script
    text = log.read_text()
    assert text.count("CRITICAL CorruptPoint: results/points/x/T0.5.nc: it holds another point") == 1
    assert "Traceback (most recent call last)" in text
    assert "CorruptPoint: results/points/x/T0.5.nc" in capsys.readouterr().err  # and on stderr, as before


def test_every_script_starts_its_log_with_start_log():
    """The hook is installed by start_log: a script that logged otherwise would lose its errors again."""
    scripts = [path for path in (REPO / "scripts").glob("*.py") if "snakemake." in path.read_text()]
    assert {"fit.py", "compare.py", "figures.py"} <= {path.name for path in scripts}  # the glob found them
    for script in scripts:
        assert "start_log(snakemake.log[0])" in script.read_text(), script.name


# ---------------------------------------------------------------------------
# Small ones: one replica, YAML 1.1 floats, a closed pipe
# ---------------------------------------------------------------------------


def test_one_replica_is_refused_by_the_cli_as_by_the_schema(capsys):
    with pytest.raises(SystemExit) as exited:
        main(["simulate", "0.5", "--intervals", "50", "--replicas", "1"])
    assert exited.value.code == 2
    err = capsys.readouterr().err
    assert "argument --replicas: 1: at least 2 replicas are needed" in err and "nan" not in err
    schema = yaml.safe_load(SCHEMA.read_text())
    assert schema["properties"]["grid"]["properties"]["replicas"]["items"]["minimum"] == MIN_REPLICAS
    assert main(["simulate", "0.5", *TINY[:-4], "--replicas", str(MIN_REPLICAS)]) == 0
    assert "nan" not in capsys.readouterr().out


@pytest.mark.parametrize(
    ("text", "hint"),
    [
        ("tau: [1.0e300]", "YAML reads 1.0e300 as a string: it needs the form 1.0e+300"),
        ("tau: [1e-2]", "YAML reads 1e-2 as a string: it needs the form 1.0e-2"),
        ("tau: ['0.5']", "a number in quotes is a string"),
    ],
)
def test_a_number_yaml_read_as_a_string_says_how_to_write_it(text, hint):
    config = copy.deepcopy(yaml.safe_load((REPO / "config/test.yaml").read_text()))
    config["grid"].update(yaml.safe_load(text))
    with pytest.raises(ConfigError) as error:
        check_run(config, SCHEMA, "bad.yaml")
    message = str(error.value)
    assert message.startswith("bad.yaml: grid.tau.0 = ") and "is not of type 'number'" in message and hint in message


def test_a_real_string_gets_no_number_hint():
    config = copy.deepcopy(yaml.safe_load((REPO / "config/test.yaml").read_text()))
    config["grid"]["tau"] = ["one"]
    with pytest.raises(ConfigError) as error:
        check_run(config, SCHEMA, "bad.yaml")
    assert "is not of type 'number'" in str(error.value) and "YAML" not in str(error.value)


class _ClosedPipe:
    """A stdout whose reader has gone (``| head``)."""

    def write(self, text):
        raise BrokenPipeError(errno.EPIPE, "Broken pipe")

    def flush(self):
        pass


def test_info_into_a_closed_pipe_says_nothing(tmp_path, capsys, monkeypatch):
    path = tmp_path / "a.nc"
    netcdf.write_dataset(_dataset(), path)
    monkeypatch.setattr(sys, "stdout", _ClosedPipe())
    assert main(["info", str(path)]) == 1
    assert capsys.readouterr().err == ""


# ---------------------------------------------------------------------------
# verify --remove removes points only: anything else where the points are is named and left
# ---------------------------------------------------------------------------


def test_verify_remove_leaves_files_that_are_not_points(tmp_path, capsys):
    import xarray as xr

    results = tmp_path / "f"
    station = results / "points/survey/station1.nc"
    station.parent.mkdir(parents=True)
    xr.Dataset().to_netcdf(station)
    # Deeper, shallower, or the pattern's folder names but not its file name: none is a point.
    others = [
        results / "points/a/b/c/T0.5.nc",
        results / "points/T0.5.nc",
        results / "points/d/c/notes.nc",
        results / "points/d/c/T0.5.nc.bak",
        results / "points/readme.txt",
    ]
    for path in others:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text("someone else's\n")
    point = results / _grid()[0].points()[0].path  # a point's path, its file without a checksum: damaged
    point.parent.mkdir(parents=True)
    point.write_text("not a point's content\n")

    assert main(["verify", "--remove", str(results)]) == 0
    out = capsys.readouterr().out
    for path in [station, *others]:
        assert path.exists(), path
        assert f"{path}: not a point of this project (its path names none): left as it is" in out
    assert not point.exists() and "removed 1 of 1 points" in out


def test_on_a_read_only_file_system_a_write_names_the_output_not_its_temporary_file(tmp_path, monkeypatch, capsys):
    def read_only(real):
        def call(path, *args, **kwargs):  # what a read-only file system answers to a create and to an unlink
            if str(path).startswith(str(tmp_path)):
                raise OSError(errno.EROFS, os.strerror(errno.EROFS), str(path))
            return real(path, *args, **kwargs)

        return call

    monkeypatch.setattr(storage.os, "open", read_only(os.open))
    monkeypatch.setattr(storage.os, "unlink", read_only(os.unlink))
    target = tmp_path / "out.nc"
    with pytest.raises(OSError) as error:
        netcdf.write_dataset(_dataset(), target)
    assert error.value.errno == errno.EROFS
    assert str(target) in str(error.value) and ".tmp" not in str(error.value)
    # The command names the output too.
    assert main(["simulate", "0.5", "--intervals", "100", "--burn-in", "0", "--replicas", "2", "-o", str(target)]) == 1
    err = capsys.readouterr().err
    assert f"cannot write {target}: Read-only file system" in err and ".tmp" not in err


def test_info_shows_a_files_terminal_escapes_escaped(tmp_path, capsys):
    hostile = "\x1b[2J\x1b]0;owned\x07plain\nfake_attribute: yes\u202e"
    ds = xr.Dataset(
        {"v": ("x", np.zeros(2), {"long_name": f"speed{hostile}", "units": "m/s\x1b[31m"})},
        attrs={"title": "ok é", "note": hostile},
    )
    path = tmp_path / "hostile.nc"
    netcdf.write_dataset(ds, path)
    assert main(["info", str(path)]) == 0
    out = capsys.readouterr().out
    assert "\x1b" not in out and "\x07" not in out and "\u202e" not in out
    assert "\\x1b[2J\\x1b]0;owned\\x07plain\\nfake_attribute: yes\\u202e" in out
    assert "\nfake_attribute" not in out  # no line of the file's own making
    assert "  title: ok é" in out  # printable text, accents included, as it is
    assert "speed\\x1b[2J" in out and "[m/s\\x1b[31m]" in out
