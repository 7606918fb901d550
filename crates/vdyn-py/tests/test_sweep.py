"""vdyn.sweep. The oracles: the command-line tool's `vdyn sweep` summary CSV of the same plan,
byte for byte; `vdyn.simulate` of each variation run on its own; closed forms (a kinematic model
at constant speed goes v·t); and an interrupt raised while the sweep runs."""
import _thread
import math
import pathlib
import signal
import subprocess
import threading
import time
import warnings

import numpy as np
import pytest

import vdyn

ROOT = pathlib.Path(__file__).resolve().parents[3]
SWEEP_FILE = ROOT / "examples" / "sweeps" / "step-steer-speed-and-mass.toml"
STEP_STEER = ROOT / "examples" / "scenarios" / "step-steer.toml"
# ks straight ahead at constant speed: x(t) = v t whatever the mass.
KS = {"vehicle": "bmw-320i", "model": "ks", "duration": "2 s", "inputs": [0.0, 0.0], "initial": {"v": "20 m/s"}}


def csv_columns(text):
    lines = text.splitlines()
    header = lines[0].split(",")
    rows = [line.split(",") for line in lines[1:]]
    return header, {c: [r[i] for r in rows] for i, c in enumerate(header)}


def test_a_sweep_file_gives_the_cli_summary_byte_for_byte(run_cli):
    cli = run_cli("sweep", SWEEP_FILE)
    result = vdyn.sweep(SWEEP_FILE)
    assert result.to_csv() == cli
    header, cols = csv_columns(cli)
    assert result.columns == header and list(result) == header and list(result.units) == header
    assert result.runs == 25 and result.planned == 25 and result.total == 25 and result.failed == 0
    assert result["run"].dtype == np.int64 and list(result["run"]) == [int(v) for v in cols["run"]]
    for c in header:
        if c in ("status", "stop_reason"):
            assert list(result[c]) == cols[c], c
        elif c != "run":
            # The CSV's numbers are shortest round-trip texts: read back, they are the arrays' bits.
            want = np.array([float(v) if v else math.nan for v in cols[c]])
            assert np.array_equal(result[c], want, equal_nan=True), c
    assert result.units["init.v"] == "m/s" and result.units["vehicle.mass"] == "kg"
    assert result.units["final.yaw_rate"] == "rad/s" and result.units["peak_lat_accel_mps2"] == "m/s^2"


def test_each_row_is_the_run_simulate_gives_for_that_variation():
    scenario = vdyn.Scenario.load(STEP_STEER)
    plan = {
        "scenario": scenario,
        "runs": 3,
        "vary": [{"name": "init.v", "lo": "60 km/h", "hi": "120 km/h"}, {"name": "vehicle.mass", "lo": 1000, "hi": 1400}],
    }
    result = vdyn.sweep(plan, threads=2)
    assert result.runs == 9
    assert result.units["vehicle.mass"] is None, "bare numbers: the key's SI unit, not named"
    car = vdyn.Vehicle.preset("bmw-320i")
    names = [s["name"] for s in next(m for m in vdyn.models() if m["name"] == "st")["states"]]
    for i in range(9):
        v, mass = result["init.v"][i], result["vehicle.mass"][i]
        assert v == pytest.approx([60 / 3.6, 90 / 3.6, 120 / 3.6][i // 3], rel=1e-15)
        assert mass == [1000.0, 1200.0, 1400.0][i % 3]
        run = vdyn.simulate(scenario, vehicle=car.replace(mass=mass), initial={"v": v})
        for j, name in enumerate(names):
            assert result[f"final.{name}"][i] == run.states[-1, j], name
        s = run.summary
        for key in ("end_time_s", "peak_lat_accel_mps2", "peak_yaw_rate_radps", "final_speed_mps", "distance_m"):
            assert result[key][i] == s[key], key
        assert result["steps"][i] == s["steps"] and result["stop_reason"][i] == s["stop_reason"]
        assert math.isnan(result["max_path_error_m"][i]), "no driver, no path error"


def test_text_and_dict_plans_with_a_keyword_scenario_match_the_closed_form():
    text = """
scenario = "examples/scenarios/step-steer.toml"
runs = 2
[[vary]]
name = "init.v"
lo = "60 km/h"
hi = "120 km/h"
"""
    from_text = vdyn.sweep(text.replace("examples/", str(ROOT / "examples") + "/"))
    from_path = vdyn.sweep({"scenario": str(STEP_STEER), "runs": 2, "vary": [{"name": "init.v", "lo": "60 km/h", "hi": "120 km/h"}]})
    assert from_text.to_csv() == from_path.to_csv()
    as_path_object = vdyn.sweep({"scenario": STEP_STEER, "runs": 2, "vary": [{"name": "init.v", "lo": "60 km/h", "hi": "120 km/h"}]})
    assert as_path_object.to_csv() == from_path.to_csv()
    result = vdyn.sweep({"scenario": KS, "runs": 5, "vary": [{"name": "init.v", "lo": "10 m/s", "hi": "30 m/s"}]})
    assert np.allclose(result["final.x"], 2.0 * np.array([10, 15, 20, 25, 30]), rtol=0, atol=1e-9)
    assert np.allclose(result["distance_m"], result["final.x"], rtol=1e-12)
    assert list(result["status"]) == ["ok"] * 5
    # A vary entry as `vdyn sweep --vary` writes it gives the same plan.
    as_flag = vdyn.sweep({"scenario": KS, "runs": 5, "vary": ["init.v=10m/s..30m/s"]})
    assert as_flag.to_csv() == result.to_csv()
    with pytest.raises(ValueError, match="NAME=LO..HI"):
        vdyn.sweep({"scenario": KS, "vary": ["init.v=10m/s"]})


def test_monte_carlo_does_not_depend_on_the_thread_count():
    plan = {"scenario": KS, "runs": 16, "sample": "uniform", "seed": 3, "vary": [{"name": "vehicle.mass", "lo": "1 t", "hi": "2 t"}]}
    one, two = vdyn.sweep(plan, threads=1), vdyn.sweep(plan, threads=2)
    assert one.to_csv() == two.to_csv() and one.threads == 1 and two.threads == 2
    assert ((one["vehicle.mass"] >= 1000) & (one["vehicle.mass"] <= 2000)).all()
    assert len(set(one["vehicle.mass"])) == 16


def test_failed_runs_keep_their_rows_and_are_counted_as_the_cli_counts_them(vdyn_cli, tmp_path):
    # Normal draws with mean 1010 kg and standard deviation 500 kg give a few masses <= 0.
    plan = {"scenario": KS, "runs": 200, "sample": "normal", "seed": 7, "vary": [{"name": "vehicle.mass", "lo": "10kg", "hi": "2010kg"}]}
    with pytest.warns(vdyn.SweepWarning, match=r"\d+ of 200 runs failed") as caught:
        result = vdyn.sweep(plan)
    impossible = int((result["vehicle.mass"] <= 0).sum())
    assert impossible > 0 and result.failed == impossible and result.runs == 200
    assert f"{impossible} of 200 runs failed" in str(caught[0].message)
    failed = np.array([s.startswith("error: ") for s in result["status"]])
    assert np.array_equal(failed, result["vehicle.mass"] <= 0)
    assert np.isnan(result["final.x"][failed]).all()
    assert np.allclose(result["final.x"][~failed], 40.0, rtol=0, atol=1e-9)
    # The CLI: the same rows, the same count, exit status 3.
    plan_file = tmp_path / "plan.toml"
    scenario = tmp_path / "ks.toml"
    scenario.write_text('vehicle = "bmw-320i"\nmodel = "ks"\nduration = "2 s"\ninputs = [0.0, 0.0]\n[initial]\nv = "20 m/s"\n')
    plan_file.write_text('scenario = "ks.toml"\nruns = 200\nsample = "normal"\nseed = 7\n[[vary]]\nname = "vehicle.mass"\nlo = "10kg"\nhi = "2010kg"\n')
    p = subprocess.run([str(vdyn_cli), "sweep", str(plan_file)], capture_output=True, text=True)
    assert p.returncode == 3 and f"{impossible} of 200 runs failed" in p.stderr, p.stderr
    assert p.stdout == result.to_csv()
    with pytest.warns(vdyn.SweepWarning, match=f"{impossible} of 200 runs failed"):
        assert vdyn.sweep(plan_file).to_csv() == result.to_csv()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        vdyn.sweep(dict(plan, runs=3, sample="grid", vary=[{"name": "vehicle.mass", "lo": "1t", "hi": "2t"}]))


def test_an_interrupt_stops_the_sweep_and_raises_keyboard_interrupt():
    # 100,000 runs of 10 s at 1 ms: minutes of work even in a release build; the interrupt
    # (Ctrl-C's, from a timer thread) comes after 0.3 s.
    scenario = dict(KS, model="st", duration="10 s", integrator={"method": "rk4", "step": "1 ms"})
    plan = {"scenario": scenario, "runs": 100_000, "sample": "uniform", "vary": [{"name": "init.v", "lo": "5 m/s", "hi": "30 m/s"}]}
    # A process started with SIGINT ignored (a background job of a shell without job control)
    # has no Python handler for it, and `interrupt_main` then does nothing: the test installs
    # Python's own handler for its duration, so that it does not depend on how it was started.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(0.3, _thread.interrupt_main)
    start = time.perf_counter()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            vdyn.sweep(plan, threads=2)
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, previous)
    # Only the runs under way when it came are finished (each well under a second).
    assert time.perf_counter() - start < 5.0
    # The package is usable afterwards.
    assert vdyn.sweep(dict(plan, runs=2, scenario=KS)).failed == 0


def test_plan_errors_name_the_key_and_value():
    with pytest.raises(vdyn.ScenarioError, match=r"vary `init.vv`: model `ks` has no state `vv`") as e:
        vdyn.sweep({"scenario": KS, "vary": [{"name": "init.vv", "lo": 1, "hi": 2}]})
    assert isinstance(e.value, ValueError)
    with pytest.raises(vdyn.ScenarioError, match=r"sweep plan: unknown key `run`"):
        vdyn.sweep({"scenario": KS, "run": 3, "vary": [{"name": "init.v", "lo": 1, "hi": 2}]})
    with pytest.raises(vdyn.ScenarioError, match=r"vary: nothing to vary"):
        vdyn.sweep({"scenario": KS, "vary": []})
    with pytest.raises(vdyn.InputError, match=r"threads: 0 is invalid"):
        vdyn.sweep({"scenario": KS, "vary": [{"name": "init.v", "lo": 1, "hi": 2}]}, threads=0)
    with pytest.raises(vdyn.InputError, match=r"plan: 3 is not a sweep file"):
        vdyn.sweep(3)
    with pytest.raises(vdyn.ScenarioError, match=r"cannot read sweep `nowhere.toml`"):
        vdyn.sweep("nowhere.toml")
    with pytest.raises(vdyn.ScenarioError, match=r"vary `init.v`: .*kg"):
        vdyn.sweep({"scenario": KS, "vary": [{"name": "init.v", "lo": "10 kg", "hi": 2}]})


def test_to_pandas_without_pandas_says_so_or_gives_the_columns():
    result = vdyn.sweep({"scenario": KS, "runs": 2, "vary": [{"name": "init.v", "lo": 10, "hi": 20}]})
    try:
        import pandas  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError, match="pandas is not installed"):
            result.to_pandas()
    else:
        df = result.to_pandas()
        assert list(df.columns) == result.columns and list(df["final.x"]) == list(result["final.x"])


def test_runs_with_warnings_are_listed_and_warned_about():
    # A truck reversing at 6 m/s jack-knifes within 4 s; at rest or driving forward it does not.
    plan = {
        "scenario": {
            "vehicle": "semi-trailer-truck",
            "model": "kst",
            "duration": "4 s",
            "inputs": [0.05, 0.0],
            "initial": {"v": "-6 m/s"},
        },
        "runs": 3,
        "vary": ["init.v=-6..6"],
    }
    with pytest.warns(vdyn.SweepWarning, match=r"1 of 3 runs finished with warnings .* run 0: the hitch angle"):
        result = vdyn.sweep(plan)
    assert list(result.warnings) == [0] and "jackknifed" in result.warnings[0][0]
    assert list(result["status"]) == ["ok"] * 3 and result.failed == 0
