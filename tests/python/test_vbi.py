"""The Python module vbi, checked on physics, not just plumbing.

The Table 1 case (cases/moving_load_ss.toml): 349 kgf crossing a 0.625 m simply supported
beam (EI = 4.03e6 N m^2, m = 50.47 kg/m) at 37 km/h, 4 elements. What Python returns must be
what the CLI writes (the same library, the same summary.json text), and the history must agree
with the summary it came with.

Run by ctest (label "python") with PYTHONPATH at the built module and VBI_CLI at the CLI; by
hand: PYTHONPATH=build/release/python /usr/bin/python3 -m pytest -q tests/python
"""

import csv
import json
import math
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import vbi

REPO = Path(__file__).resolve().parents[2]
TABLE1 = str(REPO / "cases" / "moving_load_ss.toml")
CLI = os.environ.get("VBI_CLI", str(REPO / "build" / "release" / "bin" / "vbi"))

# Table 1 and the exact first bending frequency of a simply supported Bernoulli-Euler beam,
# f1 = (pi / L)^2 sqrt(EI / m) / (2 pi) = 1136.3 Hz.
EI, MBAR, L = 4.03e6, 50.47, 0.625
F1_EXACT = (math.pi / L) ** 2 * math.sqrt(EI / MBAR) / (2 * math.pi)


def cli(*args):
    if not Path(CLI).exists():
        pytest.skip(f"no vbi CLI at {CLI} (set VBI_CLI)")
    return subprocess.run([CLI, *args], capture_output=True, text=True,
                          env={**os.environ, "OPENBLAS_NUM_THREADS": "1"})


def counting_while(work):
    """Runs work() in a thread and counts 1 ms ticks in this one until it ends: (ticks, seconds)."""
    worker = threading.Thread(target=work)
    ticks = 0
    start = time.monotonic()
    worker.start()
    while worker.is_alive():
        ticks += 1
        time.sleep(0.001)
    worker.join()
    return ticks, time.monotonic() - start


@pytest.fixture(scope="module")
def table1():
    """The shipped Table 1 run, made in a thread while this thread keeps counting: if the run
    held the GIL the count would stay near zero."""
    out = {}
    ticks, seconds = counting_while(lambda: out.setdefault("result", vbi.run(TABLE1)))
    return out["result"], ticks, seconds


def test_version_is_the_cli_version():
    assert vbi.version == vbi.__version__
    assert cli("--version").stdout.strip() == f"vbi {vbi.version}"


def test_impact_factor_from_python_equals_the_cli_summary_exactly(table1, tmp_path):
    result, _, _ = table1
    r = cli("run", TABLE1, "-q", "-o", str(tmp_path))
    assert r.returncode == 0, r.stderr
    on_disk = json.loads((tmp_path / "summary.json").read_text())
    mine, theirs = result.summary["probes"]["midspan"], on_disk["probes"]["midspan"]
    # The same doubles, printed the same way: equal, not close.
    for field in ("impact_factor", "t_impact_factor_s", "impact_factor_total", "static_max", "max", "min"):
        assert mine[field] == theirs[field], field
    assert result.summary.keys() == on_disk.keys()
    assert result.summary["crossing"] == on_disk["crossing"]
    assert result.status == "ok"
    # history.csv holds the same rows, printed to 12 significant digits.
    with open(tmp_path / "history.csv") as f:
        rows = list(csv.reader(f))
    assert rows[0] == result.columns
    written = np.array(rows[1:], dtype=float)
    assert written.shape == result.data.shape
    np.testing.assert_allclose(written, result.data, rtol=1e-11, atol=1e-300)


def test_table1_impact_factor_is_the_paper_value(table1):
    # 37 km/h is alpha = v / (2 f1 L) = 0.0072: the quasi-static response plus a ripple of
    # ~alpha; 1.007168 with 4 elements (README), the exact series is within the FE floor 3e-3.
    s = table1[0].summary["probes"]["midspan"]
    assert s["impact_factor"] == pytest.approx(1.007168, abs=5e-7)
    # Static reference: P L^3 / 48 EI at mid-span, downward (Hermite elements are nodally exact).
    P = 349 * 9.80665
    assert s["static_max"] == pytest.approx(-P * L ** 3 / (48 * EI), rel=1e-12)


def test_daf_column_is_deflection_over_the_static_maximum(table1):
    result = table1[0]
    static_max = result.summary["probes"]["midspan"]["static_max"]  # 15 significant digits
    np.testing.assert_allclose(result["midspan_daf"], result["midspan_m"] / static_max, rtol=1e-14, atol=0)


def test_daf_history_peak_equals_the_impact_factor_to_the_sampling_resolution():
    # Mode 1 (1136.6 Hz, period 0.88 ms) is sampled 3.3 times a period by default, so the
    # history would miss the ripple's peak; 20000 samples give 150 a period. For a smooth
    # DAF(t), the best sample lies within dt/2 of the true maximum, below it by at most
    # max|DAF''| (dt/2)^2 / 2 = max|second difference| / 8.
    result = vbi.run(TABLE1, ["output.samples=20000"])
    s = result.summary
    t, daf = result["t_s"], result["midspan_daf"]
    on = (t >= s["crossing"]["start_s"]) & (t <= s["crossing"]["end_s"])
    k = int(np.argmax(np.where(on, daf, -np.inf)))
    peak = daf[k]
    resolution = np.max(np.abs(np.diff(daf, 2))) / 8
    impact_factor = s["probes"]["midspan"]["impact_factor"]
    assert impact_factor - resolution <= peak <= impact_factor + 1e-12
    assert resolution < 1e-5
    dt = t[1] - t[0]
    assert abs(t[k] - s["probes"]["midspan"]["t_impact_factor_s"]) <= dt
    # The extreme is located on the interpolant, not read off the samples: it does not
    # depend on the sampling.
    assert impact_factor == pytest.approx(1.007168, abs=5e-7)


def test_impact_factor_rises_with_speed_below_the_critical_speed():
    # alpha = 0.1, 0.3, 0.5 (v = 2 f1 L alpha): the forced-vibration peak grows with speed up
    # to alpha ~ 0.6 (Fryba: max ~1.7); the static reference does not depend on speed.
    speeds = [2 * 1136.6 * L * a for a in (0.1, 0.3, 0.5)]
    summaries = vbi.sweep(TABLE1, "load.speed", speeds, jobs=2)
    assert [s["status"] for s in summaries] == ["ok"] * 3
    assert [s["case"]["overrides"] for s in summaries] == [[f"load.speed={v!r}"] for v in speeds]
    factors = [s["probes"]["midspan"]["impact_factor"] for s in summaries]
    assert 1.0 < factors[0] < factors[1] < factors[2] < 1.8, factors
    statics = {s["probes"]["midspan"]["static_max"] for s in summaries}
    assert len(statics) == 1
    # Parallel runs are the same runs: a sweep point equals the single run with that speed.
    alone = vbi.run(TABLE1, [f"load.speed={speeds[1]!r}"]).summary["probes"]["midspan"]["impact_factor"]
    assert alone == factors[1]


def test_sweep_takes_quantities_with_units():
    kmh, ms = vbi.sweep(TABLE1, "load.speed", ["1800 km/h", 500.0])
    assert kmh["probes"]["midspan"]["impact_factor"] == ms["probes"]["midspan"]["impact_factor"]


def test_bad_override_raises_case_error_with_the_cli_message():
    expected = "--set beam.elements_per_span=0: beam.elements_per_span = 0: must be >= 1"
    with pytest.raises(vbi.CaseError) as e:
        vbi.load_case(TABLE1, ["beam.elements_per_span=0"])
    assert str(e.value) == expected
    assert isinstance(e.value, ValueError)
    # The CLI says the same after "error: ".
    assert cli("modes", TABLE1, "--set", "beam.elements_per_span=0").stderr == f"error: {expected}\n"
    with pytest.raises(vbi.CaseError, match=r"^--set load\.speed=-5: load\.speed = -5: must be > 0"):
        vbi.sweep(TABLE1, "load.speed", [10, -5])  # checked before anything runs
    with pytest.raises(vbi.CaseError, match=r"^<string>:1:6: TOML syntax error"):
        vbi.case_from_toml("[beam\n")
    with pytest.raises(vbi.CaseError, match=r"^/nonexistent\.toml: cannot open the case file$"):
        vbi.run("/nonexistent.toml")


def test_first_frequency_of_the_table1_beam():
    case = vbi.load_case(TABLE1)
    f4 = vbi.modes(case)
    assert f4[0] == pytest.approx(1136.6021, abs=1e-4)
    assert np.all(np.diff(f4) > 0)
    # Hermite elements converge from above at O(h^4): 4x finer, 256x closer (allow 200x).
    f16 = vbi.modes(case, ["beam.elements_per_span=16"], count=1)
    assert f16.shape == (1,)
    assert F1_EXACT < f16[0] < f4[0]
    assert f16[0] - F1_EXACT < (f4[0] - F1_EXACT) / 200


def test_case_from_toml_string_models_the_beam_it_describes():
    # A 10 m simply supported beam given inline: f1 = (pi/L)^2 sqrt(EI/m) / 2 pi = 12.43 Hz.
    text = """
        [beam]
        elements_per_span = 8
        supports = ["pinned", "roller"]
        [beam.section]
        EI = "2.5e9 N m^2"
        EA = "1e11 N"
        mass_per_length = "2000 kg/m"
        [[beam.spans]]
        length = "10 m"
        [load]
        speed = "90 km/h"
        force = "100 kN"
    """
    case = vbi.case_from_toml(text, name="inline.toml")
    assert case.source == "inline.toml"
    assert case.probes == ["midspan"]  # added when none are given
    exact = (math.pi / 10) ** 2 * math.sqrt(2.5e9 / 2000) / (2 * math.pi)
    assert vbi.modes(case, count=1)[0] == pytest.approx(exact, rel=1e-4)
    result = vbi.run(case, ["output.samples=100"])
    assert result.summary["case"]["file"] == "inline.toml"
    # Static reference P L^3 / 48 EI; at alpha = v / (2 f1 L) = 0.1 the IF is ~1.1.
    assert result.summary["probes"]["midspan"]["static_max"] == pytest.approx(-1e5 * 1000 / (48 * 2.5e9), rel=1e-10)
    assert 1.0 < result.summary["probes"]["midspan"]["impact_factor"] < 1.2


def test_same_text_same_hash_whether_from_a_file_or_a_string():
    text = Path(TABLE1).read_text()
    assert vbi.case_from_toml(text).hash == vbi.load_case(TABLE1).hash
    more = vbi.load_case(TABLE1).with_overrides(["load.speed=50"])
    assert more.overrides == ["load.speed=50"] and more.hash != vbi.load_case(TABLE1).hash


def test_result_exposes_columns_arrays_and_summary(table1):
    result = table1[0]
    assert result.columns == ["t_s", "position_m", "midspan_m", "midspan_daf"]
    assert result.data.shape == (401, 4) and result.data.dtype == np.float64
    history = result.history
    assert list(history) == result.columns
    np.testing.assert_array_equal(history["t_s"], result.data[:, 0])
    assert "midspan_m" in result and "nope" not in result
    with pytest.raises(KeyError, match="nope is not a history column"):
        result["nope"]
    # The load moves at 37 km/h from x = 0.
    np.testing.assert_allclose(result["position_m"], result["t_s"] * 37 / 3.6, rtol=1e-12)


def test_runs_release_the_gil():
    # The Adams path (~1 s; the case's exact method takes ~1 ms), in a thread while this thread
    # counts: ~1 tick per ms while the run goes; a held GIL would allow only a handful.
    ticks, seconds = counting_while(lambda: vbi.run(TABLE1, ["integrator.method=adams"]))
    assert seconds > 0.1, "the run must be long enough to count"
    assert ticks > 0.2 * seconds * 1000, (ticks, seconds)


def ctrl_c_after(seconds, call):
    """Runs `call` (Python source) in a child interpreter, sends it SIGINT after `seconds`, and
    returns what it printed ('interrupted' on a KeyboardInterrupt) and how long it took to end."""
    code = (
        "import signal, vbi\n"
        "signal.signal(signal.SIGINT, signal.default_int_handler)\n"
        "print('started', flush=True)\n"
        "try:\n"
        f"    {call}\n"
        "    print('finished')\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted')\n"
    )
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "started"
    time.sleep(seconds)
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=60)
    assert p.returncode == 0
    return out.strip(), time.monotonic() - sent


def test_ctrl_c_interrupts_a_run():
    out, _ = ctrl_c_after(1.0, f"vbi.run({TABLE1!r}, ['beam.elements_per_span=16', 'integrator.method=adams'])")
    assert out == "interrupted"


def test_ctrl_c_interrupts_the_modes_of_a_huge_mesh():
    # 100,000 elements: the subspace iteration takes minutes; it polls the stop flag at every
    # iteration, so Ctrl-C is a KeyboardInterrupt within about one iteration.
    out, waited = ctrl_c_after(1.5, f"vbi.modes({TABLE1!r}, ['beam.elements_per_span=100000'])")
    assert out == "interrupted"
    assert waited < 20.0  # seconds: one iteration (and a factorisation) at most, sanitizers aside


def test_bad_arguments_are_python_errors():
    with pytest.raises(ValueError, match="jobs must be >= 1"):
        vbi.sweep(TABLE1, "load.speed", [10], jobs=0)
    with pytest.raises(TypeError, match="numbers or strings"):
        vbi.sweep(TABLE1, "load.speed", [object()])
    with pytest.raises(TypeError):
        vbi.run(TABLE1, "load.speed=5")  # overrides are a list of texts
    with pytest.raises(vbi.CaseError, match=r"\[mechanism\] case has no beam"):
        vbi.run(str(REPO / "cases" / "pendulum.toml"))


def test_progress_reports_simulated_time_up_to_the_end():
    # The Adams method: the case's exact method ends in a millisecond, before any report.
    adams = ["integrator.method=adams"]
    calls = []
    result = vbi.run(TABLE1, adams, progress=lambda t, t_end: calls.append((time.monotonic(), t, t_end)))
    t_end = result.summary["t_end_s"]
    assert calls, "a ~1 s run reports at least once"
    assert all(c[2] == pytest.approx(t_end, rel=1e-14) for c in calls)  # JSON keeps 15 digits
    times = [c[1] for c in calls]
    assert times == sorted(times) and 0 < times[0] and times[-1] <= t_end
    # At most every 0.1 s of wall time (allow for timer granularity).
    assert all(b[0] - a[0] >= 0.09 for a, b in zip(calls, calls[1:]))
    # Reporting changes nothing in the run.
    assert result.summary["probes"] == vbi.run(TABLE1, adams).summary["probes"]


def test_an_exception_in_progress_stops_the_run_and_is_raised():
    class Enough(Exception):
        pass

    def stop(t, t_end):
        raise Enough(f"stop at {t}")

    start = time.monotonic()
    with pytest.raises(Enough, match="stop at"):
        vbi.run(TABLE1, ["beam.elements_per_span=16", "integrator.method=adams"], progress=stop)
    assert time.monotonic() - start < 10  # the full run takes about 90 s


def test_vehicle_case_runs_as_the_cli_runs_it(tmp_path):
    # The Table 3 vehicle on the 3-span bridge: the same dispatch as vbi run, the same numbers.
    case = str(REPO / "cases" / "bridge_3span_vehicle.toml")
    result = vbi.run(case)
    r = cli("run", case, "-q", "-o", str(tmp_path))
    assert r.returncode == 0, r.stderr
    on_disk = json.loads((tmp_path / "summary.json").read_text())
    assert result.summary["probes"] == on_disk["probes"]
    assert result.summary["beam"] == on_disk["beam"]
    with open(tmp_path / "history.csv") as f:
        assert result.columns == next(csv.reader(f))


def test_scan_gives_what_vbi_scan_writes(tmp_path):
    # Yang 2004 at 2.5 m/s (docs/drive-by.md): the same peaks as the CLI's summary.json, the
    # spectra as spectrum.csv's columns, and the contact point's line at the bridge's f1.
    case = str(REPO / "cases" / "driveby_yang_2004.toml")
    sets = ['vehicles[0].speed="2.5 m/s"']
    result = vbi.scan(case, sets)
    r = cli("scan", case, "--set", sets[0], "-q", "-o", str(tmp_path))
    assert r.returncode == 0, r.stderr
    on_disk = json.loads((tmp_path / "summary.json").read_text())
    assert result["summary"]["signals"] == on_disk["signals"]
    assert result["summary"]["bridge_frequencies_Hz"] == on_disk["bridge_frequencies_Hz"]
    with open(tmp_path / "spectrum.csv") as f:
        rows = list(csv.reader(f))
    assert rows[0][1:] == list(result["amplitude"].keys())
    assert len(rows) - 1 == len(result["f_Hz"])
    # spectrum.csv holds 12 significant digits
    assert np.allclose([float(x[4]) for x in rows[1:]], result["amplitude"]["car.wheel.contact_point"], rtol=1e-10,
                       atol=1e-18)
    f1 = result["summary"]["bridge_frequencies_Hz"][0]
    assert abs(result["summary"]["signals"]["car.wheel.contact_point"]["peaks_Hz"][0] / f1 - 1) < 0.02
    sig = result["signals"]["car.mass.ay"]
    assert len(sig["t_s"]) == len(sig["value"]) == result["summary"]["signals"]["car.mass.ay"]["samples"]


def test_error_estimate_from_python_equals_the_cli_summary(tmp_path):
    # [output] error_estimate through vbi.run gives vbi run --error-estimate's summary: the same
    # refined runs (4, 8, 16 elements, exact method), the same error bars to the last digit.
    result = vbi.run(TABLE1, ["output.error_estimate=true"])
    r = cli("run", TABLE1, "--error-estimate", "-q", "-o", str(tmp_path))
    assert r.returncode == 0, r.stderr
    on_disk = json.loads((tmp_path / "summary.json").read_text())
    assert result.summary["error_estimate"]["elements_per_span"] == [4, 8, 16]
    assert result.summary["probes"]["midspan"]["error_estimate"] == on_disk["probes"]["midspan"]["error_estimate"]
    assert result.summary["probes"]["midspan"]["error_estimate"]["impact_factor"] > 0
    points = vbi.sweep(TABLE1, "load.speed", ["200 m/s", "400 m/s"], overrides=["output.error_estimate=true"])
    assert all(p["probes"]["midspan"]["error_estimate"]["impact_factor"] > 0 for p in points)


def test_rail_error_estimate_from_python_equals_the_cli_summary(tmp_path):
    # vbi.rail with [output] error_estimate: the bars of vbi rail --error-estimate.
    case = str(REPO / "cases" / "rail_ss_20m.toml")
    sets = ['rail.trains=["HSLM-A1"]']
    result = vbi.rail(case, sets + ["output.error_estimate=true"])
    r = cli("rail", case, "--set", sets[0], "--error-estimate", "--no-plot", "-q", "-o", str(tmp_path))
    assert r.returncode == 0, r.stderr
    on_disk = json.loads((tmp_path / "summary.json").read_text())
    assert result.summary["trains"]["HSLM-A1"]["error_estimate"] == on_disk["trains"]["HSLM-A1"]["error_estimate"]
    assert result.summary["error_estimate"]["elements_per_span"] == [10, 20, 40]


def test_scan_of_a_moving_load_is_bad_input():
    with pytest.raises(vbi.CaseError, match=r"vbi.scan needs \[\[vehicles\]\]"):
        vbi.scan(TABLE1)


# Hostile input (issue 13), one row per class: each raises vbi.CaseError (a ValueError) with
# the CLI's message, within a time bound, never IndexError, MemoryError or a crash.
HOSTILE = [
    ("index_overflow", lambda: vbi.load_case(TABLE1, ["beam.spans[99999999999999999999].length=1"]),
     r"index \[99999999999999999999\] is out of range"),
    ("number_overflow", lambda: vbi.load_case(TABLE1, ["load.speed=1e400 m/s"]), r"the number is out of range"),
    ("device_as_case", lambda: vbi.load_case("/dev/zero"), r"^/dev/zero: is not a regular file"),
    ("elements_beyond_any_study", lambda: vbi.load_case(TABLE1, ["beam.elements_per_span=1000000"]),
     r"at most 100000"),
    ("interval_writes_terabytes", lambda: vbi.run(TABLE1, ["output.interval=1e-12 s"]),
     r"output\.interval: the history would have 1\.22e\+11 rows"),
    ("speed_lasts_forever", lambda: vbi.run(TABLE1, ["load.speed=1e-12 m/s"]),
     r"load\.speed: the run would last 1\.25e\+12 s"),
    ("free_free_beam", lambda: vbi.run(TABLE1, ['beam.supports=["free","free"]']),
     r"beam\.supports: the beam translates vertically"),
]


@pytest.mark.parametrize("name,call,message", HOSTILE, ids=[h[0] for h in HOSTILE])
def test_hostile_input_raises_case_error_quickly(name, call, message):
    start = time.monotonic()
    with pytest.raises(vbi.CaseError, match=message):
        call()
    assert time.monotonic() - start < 10.0  # seconds; these are refused before any work


def test_meaningless_physics_is_a_warning_in_the_summary():
    # EI = 0.1 N m^2 on the 0.625 m beam: the mid-span deflection reaches 0.56 m (w/L = 0.9).
    r = vbi.run(TABLE1, ["beam.section.EI=0.1 N m^2"])
    assert any(w.startswith("probes.midspan: a deflection of") for w in r.summary["warnings"])
    assert vbi.run(TABLE1).summary["warnings"] == []
    soft, sound = vbi.sweep(TABLE1, "beam.section.EI", ["0.1 N m^2", "4.03e6 N m^2"])
    assert any(w.startswith("probes.midspan: a deflection of") for w in soft["warnings"])
    assert sound["warnings"] == []
