"""Results in the tools Python users read them with: history.h5 (h5py, xarray) holding the
numbers of history.csv bit for bit, Result.to_pandas / to_xarray, vbi.rail against vbi rail and
vbi.profile against vbi profile. pandas, xarray, h5py and h5netcdf are optional: each test that
needs one is skipped, and says so, without it (Debian: python3-pandas, python3-xarray,
python3-h5py, python3-h5netcdf)."""

import csv
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import vbi

REPO = Path(__file__).resolve().parents[2]
CASES = REPO / "cases"
TABLE1 = str(CASES / "moving_load_ss.toml")
CLI = os.environ.get("VBI_CLI", str(REPO / "build" / "release" / "bin" / "vbi"))


def cli(*args, check=True):
    if not Path(CLI).exists():
        pytest.skip(f"no vbi CLI at {CLI} (set VBI_CLI)")
    r = subprocess.run([CLI, *args], capture_output=True, text=True, env={**os.environ, "OPENBLAS_NUM_THREADS": "1"})
    if check:
        assert r.returncode == 0, r.stderr
    return r


def csv_columns(path):
    """A CSV's columns as float64 arrays, each cell parsed by Python's float (correctly rounded)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return {name: np.array([float(r[j]) for r in rows[1:]]) for j, name in enumerate(rows[0])}


def same_bits(a, b):
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    return a.shape == b.shape and np.array_equal(a.view(np.uint64), b.view(np.uint64))


@pytest.fixture(scope="module")
def table1_files(tmp_path_factory):
    """The Table 1 case by the CLI, 5,000 samples (two chunks and a part), as CSV and as HDF5."""
    base = tmp_path_factory.mktemp("h5")
    csv_dir, h5_dir = base / "csv", base / "h5"
    cli("run", TABLE1, "--set", "output.samples=5000", "-q", "-o", str(csv_dir))
    cli("run", TABLE1, "--set", "output.samples=5000", "--set", "output.format=hdf5", "-q", "-o", str(h5_dir))
    return csv_dir, h5_dir


def test_history_h5_holds_the_csv_numbers_to_the_last_bit_with_units_and_provenance(table1_files):
    h5py = pytest.importorskip("h5py")
    csv_dir, h5_dir = table1_files
    expected = csv_columns(csv_dir / "history.csv")
    summary = json.loads((h5_dir / "summary.json").read_text())
    with h5py.File(h5_dir / "history.h5", "r") as f:
        assert sorted(f.keys()) == sorted(expected)
        for name, values in expected.items():
            assert same_bits(f[name][()], values), name
        assert f["midspan_m"].attrs["units"] == "m"
        assert f["midspan_daf"].attrs["units"] == "1"
        assert f["t_s"].attrs["units"] == "s"
        assert h5py.h5ds.is_scale(f["t_s"].id)
        assert f["midspan_m"].dims[0][0] == f["t_s"]
        assert f["midspan_m"].chunks == (4096,) and f["midspan_m"].compression == "gzip" and f["midspan_m"].shuffle
        assert f.attrs["case_hash"] == summary["case"]["hash"]
        assert f.attrs["vbi_version"] == vbi.__version__
        assert f.attrs["status"] == "ok"


def test_xarray_opens_history_h5_with_time_as_the_coordinate(table1_files):
    xarray = pytest.importorskip("xarray")
    pytest.importorskip("h5netcdf")
    csv_dir, h5_dir = table1_files
    expected = csv_columns(csv_dir / "history.csv")
    with xarray.open_dataset(h5_dir / "history.h5", engine="h5netcdf") as ds:
        assert list(ds.coords) == ["t_s"]
        assert ds["midspan_m"].dims == ("t_s",)
        assert ds["midspan_m"].attrs["units"] == "m"
        assert ds.attrs["status"] == "ok"
        assert same_bits(ds["t_s"].values, expected["t_s"])
        for name in expected:
            assert same_bits(ds[name].values, expected[name]), name


def test_pandas_reads_the_csv_to_the_same_bits_as_h5py_reads_the_h5(table1_files):
    pandas = pytest.importorskip("pandas")
    h5py = pytest.importorskip("h5py")
    csv_dir, h5_dir = table1_files
    frame = pandas.read_csv(csv_dir / "history.csv", float_precision="round_trip")
    with h5py.File(h5_dir / "history.h5", "r") as f:
        for name in frame.columns:
            assert same_bits(frame[name].to_numpy(), f[name][()]), name


def test_an_interrupted_run_leaves_a_history_h5_marked_interrupted(tmp_path):
    h5py = pytest.importorskip("h5py")
    if not Path(CLI).exists():
        pytest.skip(f"no vbi CLI at {CLI} (set VBI_CLI)")
    out = tmp_path / "run"
    p = subprocess.Popen([CLI, "run", TABLE1, "--set", "integrator.method=adams", "--set", "beam.elements_per_span=64",
                          "--set", "output.samples=200000", "--set", "output.format=hdf5", "-q", "-o", str(out)],
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 60
    while not (out / ".history.h5.partial").exists() and time.monotonic() < deadline:
        time.sleep(0.005)
    time.sleep(0.3)
    p.send_signal(signal.SIGTERM)
    code = p.wait(timeout=60)
    if code == 0:
        pytest.skip("the run finished before the signal arrived")
    assert code == 143
    assert json.loads((out / "summary.json").read_text())["status"] == "interrupted"
    assert not (out / ".history.h5.partial").exists()
    with h5py.File(out / "history.h5", "r") as f:
        assert f.attrs["status"] == "interrupted"
        t = f["t_s"][()]
        assert 0 < len(t) < 200001 and np.all(np.diff(t) > 0)
        assert all(len(f[name]) == len(t) for name in f)


def test_every_column_of_a_vehicle_history_has_a_unit(tmp_path):
    h5py = pytest.importorskip("h5py")
    out = tmp_path / "vehicle"
    cli("run", str(CASES / "bridge_3span_vehicle.toml"), "--set", "output.format=hdf5", "-q", "-o", str(out))
    with h5py.File(out / "history.h5", "r") as f:
        missing = [name for name in f if not f[name].attrs.get("units")]
        assert missing == []


@pytest.fixture(scope="module")
def table1_result():
    return vbi.run(TABLE1)


def test_result_to_pandas_is_indexed_by_time_with_units(table1_result):
    pytest.importorskip("pandas")
    r = table1_result
    frame = r.to_pandas()
    assert frame.index.name == "t_s"
    assert list(frame.columns) == r.columns[1:]
    assert same_bits(frame.index.to_numpy(), r["t_s"])
    assert same_bits(frame["midspan_m"].to_numpy(), r["midspan_m"])
    assert frame.attrs["units"]["midspan_m"] == "m"
    assert frame.attrs["units"]["position_m"] == "m"


def test_result_to_xarray_matches_the_cli_history_h5(table1_result, table1_files):
    xarray = pytest.importorskip("xarray")
    pytest.importorskip("h5netcdf")
    ds = table1_result.to_xarray()
    assert list(ds.coords) == ["t_s"]
    assert ds["midspan_m"].attrs == {"units": "m"}
    assert ds.attrs["case_hash"] == table1_result.summary["case"]["hash"]
    # The same variables and units as the CLI's file; its values are the CSV's 12 digits.
    run = vbi.run(TABLE1, ["output.samples=5000"]).to_xarray()
    with xarray.open_dataset(table1_files[1] / "history.h5", engine="h5netcdf") as f:
        assert sorted(f.data_vars) == sorted(run.data_vars)
        for name in run.data_vars:
            assert f[name].attrs == run[name].attrs, name
            np.testing.assert_allclose(f[name].values, run[name].values, rtol=1e-11, atol=1e-11 * np.abs(run[name].values).max())


RAIL = str(CASES / "rail_ss_5m_hslm_b.toml")
RAIL_SET = ['rail.speeds="60 m/s:90 m/s:4"']


def test_vbi_rail_gives_the_cli_envelope_and_summary(tmp_path):
    out = tmp_path / "rail"
    cli("rail", RAIL, "--set", RAIL_SET[0], "--no-plot", "-q", "-o", str(out))
    check = vbi.rail(RAIL, RAIL_SET, jobs=2)
    assert check.envelope_csv() == (out / "envelope.csv").read_text()
    expected = json.loads((out / "summary.json").read_text())
    got = dict(check.summary)
    for s in (expected, got):
        s.pop("wall_time_s")
    assert got == expected
    assert check.verdict == expected["verdict"]
    # The table: full doubles of the printed 10 digits.
    table = csv_columns(out / "envelope.csv")
    assert check.columns == list(table)
    for j, name in enumerate(check.columns):
        np.testing.assert_allclose(check.data[:, j], table[name], rtol=1e-9)
        assert same_bits(check[name], check.data[:, j])
    assert check.report_md().startswith("# Dynamic check to EN 1991-2")
    assert "](" not in check.report_md()  # no figure is drawn here: none is linked
    assert "`vbi plot DIR`" in check.report_md() and "matplotlib was not found" not in check.report_md()


def test_vbi_rail_gives_the_cli_interaction_csv_of_a_real_train(tmp_path):
    # cases/rail_ss_20m_interaction.toml: the ICE 3 crossing as its cars beside HSLM-A1, 3 speeds.
    case = str(CASES / "rail_ss_20m_interaction.toml")
    overrides = ['rail.trains=["HSLM-A1"]', 'rail.speeds="58.4 m/s:87.6 m/s:3"']
    out = tmp_path / "rail"
    cli("rail", case, "--set", overrides[0], "--set", overrides[1], "--no-plot", "-q", "-o", str(out))
    check = vbi.rail(case, overrides, jobs=1)
    assert check.interaction_csv() == (out / "interaction.csv").read_text()
    assert check.summary["interaction"]["ice3"]["cars"] == 8
    assert vbi.rail(RAIL, RAIL_SET).interaction_csv() == ""  # no real train, no table


def test_vbi_rail_to_pandas_and_errors():
    pandas = pytest.importorskip("pandas")
    check = vbi.rail(RAIL, RAIL_SET)
    frame = check.to_pandas()
    assert frame.index.name == "speed_m_per_s" and len(frame) == 4
    assert isinstance(frame, pandas.DataFrame)
    with pytest.raises(vbi.CaseError, match="no \\[rail\\] table"):
        vbi.rail(TABLE1)
    with pytest.raises(ValueError, match="jobs must be >= 1"):
        vbi.rail(RAIL, jobs=0)


def test_ctrl_c_interrupts_the_rail_check():
    code = (
        "import signal, vbi\n"
        "signal.signal(signal.SIGINT, signal.default_int_handler)\n"
        "print('started', flush=True)\n"
        "try:\n"
        f"    vbi.rail({str(CASES / 'rail_ss_20m.toml')!r}, ['beam.elements_per_span=200'])\n"
        "    print('finished')\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted')\n"
    )
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "started"
    time.sleep(1.5)
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=120)
    assert out.strip() == "interrupted"
    assert time.monotonic() - sent < 30


def test_vbi_profile_is_what_vbi_profile_writes(tmp_path):
    rough = str(CASES / "bridge_3span_rough.toml")
    out = tmp_path / "profile"
    cli("profile", rough, "-q", "-o", str(out))
    p = vbi.profile(rough)
    written = csv_columns(out / "profile.csv")
    # profile.csv prints 12 digits: the module's doubles agree to them.
    np.testing.assert_allclose(p["x_m"], written["x_m"], rtol=1e-11)
    np.testing.assert_allclose(p["z_m"], written["z_m"], rtol=1e-11, atol=1e-11 * np.abs(written["z_m"]).max())
    psd = csv_columns(out / "psd.csv")
    for name in ("n_cycles_per_m", "psd_m3"):
        np.testing.assert_allclose(p["psd"][name], psd[name], rtol=1e-11)
    assert p["kind"] == "iso8608"  # the case's [profile] kind
    with pytest.raises(vbi.CaseError, match="no \\[profile\\] table"):
        vbi.profile(TABLE1)


def test_the_module_under_test_is_the_one_asked_for():
    # CI runs these tests against the pip-installed module: VBI_MODULE_UNDER is its venv, and
    # a module found elsewhere (the build tree's) would test the wrong thing.
    prefix = os.environ.get("VBI_MODULE_UNDER")
    if not prefix:
        pytest.skip("VBI_MODULE_UNDER is not set (CI sets it to the venv of pip install .)")
    assert Path(vbi.__file__).resolve().is_relative_to(Path(prefix).resolve()), vbi.__file__
