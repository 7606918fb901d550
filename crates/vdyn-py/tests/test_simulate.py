"""vdyn.simulate and vdyn.Run. The oracle is the command-line tool: `vdyn simulate` of the same
scenario, its run file (-o) and its summary (--summary), bit for bit; and closed forms for the
keyword form (a kinematic model at constant speed)."""
import json
import math
import pathlib
import subprocess
import sys
import types

import numpy as np
import pytest

import vdyn

ROOT = pathlib.Path(__file__).resolve().parents[3]
SCENARIOS = sorted((ROOT / "examples" / "scenarios").glob("*.toml"))


def read_run_file(text):
    lines = text.splitlines()
    assert lines[0] == "# vdyn run 1" and lines[1].startswith("# meta: ")
    meta = json.loads(lines[1][len("# meta: "):])
    columns = lines[2].split(",")
    rows = np.array([[float(v) for v in line.split(",")] for line in lines[3:]])
    return meta, columns, rows


@pytest.mark.parametrize("scenario", SCENARIOS, ids=lambda p: p.stem)
def test_a_scenario_file_runs_as_the_cli_runs_it_bit_for_bit(scenario, run_cli, tmp_path):
    out, summary = tmp_path / "cli.csv", tmp_path / "cli.json"
    run_cli("simulate", scenario, "-o", out, "--summary", summary)
    cli_text = out.read_text()
    run = vdyn.simulate(scenario)
    # The run file, byte for byte (metadata, header and every number's shortest round-trip text).
    assert run.to_csv() == cli_text
    py_out = tmp_path / "py.csv"
    assert run.to_csv(py_out) is None
    assert py_out.read_text() == cli_text
    # The arrays, bit for bit (the file's numbers read back exactly).
    meta, columns, rows = read_run_file(cli_text)
    assert run.columns == columns
    assert list(run.units) == columns and list(run.units.values()) == meta["units"]
    assert len(run) == rows.shape[0]
    # t is written with the digits of the step (0.3, not 0.30000000000000004): within 1e-9 of a step.
    assert np.allclose(run.t, rows[:, 0], rtol=0, atol=1e-9 * meta["step_s"])
    model = next(m for m in vdyn.models() if m["name"] == meta["model"])
    names = [s["name"] for s in model["states"]]
    assert columns[1 : 1 + len(names)] == names
    assert run.states.shape == (rows.shape[0], len(names))
    assert np.array_equal(run.states, rows[:, 1 : 1 + len(names)])
    for i, c in enumerate(columns[1:], start=1):
        assert np.array_equal(run[c], rows[:, i]), c
    # The summary, key for key.
    assert run.summary == json.loads(summary.read_text())
    assert list(run.summary) == list(json.loads(summary.read_text())), "the CLI's key order"
    assert run.vehicle.name == meta["vehicle"]["name"]


def test_iso3888_course_matches_the_cli_course_out(run_cli, tmp_path):
    scenario = ROOT / "examples" / "scenarios" / "iso3888-2-lane-change.toml"
    course = tmp_path / "course.json"
    run_cli("simulate", scenario, "--course-out", course)
    run = vdyn.simulate(str(scenario))
    assert run.course == json.loads(course.read_text())
    assert run.summary["cones_total"] > 0


def test_keyword_form_with_unit_strings_matches_the_cli_flag_form(run_cli, tmp_path):
    # ks at a constant 60 km/h and a constant steering angle of 2 deg: x = R sin(v t / R),
    # y = R (1 - cos(v t / R)) with R = L / tan(delta) (the kinematic model's closed form).
    v = 60 / 3.6
    delta = math.radians(2)
    run = vdyn.simulate(
        vehicle="bmw-320i",
        model="ks",
        duration="2 s",
        initial={"v": "60km/h", "steer": "2deg"},
        inputs=[0.0, 0.0],
        integrator={"method": "rk4", "step": "10 ms"},
    )
    wheelbase = vdyn.Vehicle.preset("bmw-320i").wheelbase
    radius = wheelbase / math.tan(delta)
    t = run.t
    assert t[0] == 0.0 and t[-1] == 2.0 and len(run) == 201
    assert np.allclose(run["x"], radius * np.sin(v * t / radius), rtol=0, atol=1e-9)
    assert np.allclose(run["y"], radius * (1 - np.cos(v * t / radius)), rtol=0, atol=1e-9)
    assert np.all(run["v"] == v) and np.all(run["steer"] == delta)
    assert run.units["x"] == "m" and run.units["v"] == "m/s"
    # The same run from the CLI's scenario file form.
    scenario = tmp_path / "ks.toml"
    scenario.write_text(
        'vehicle = "bmw-320i"\nmodel = "ks"\nduration = "2 s"\ninputs = [0.0, 0.0]\n'
        '[integrator]\nmethod = "rk4"\nstep = "10 ms"\n[initial]\nv = "60km/h"\nsteer = "2deg"\n'
    )
    out = tmp_path / "cli.csv"
    run_cli("simulate", scenario, "-o", out)
    assert run.to_csv() == out.read_text()


def test_keywords_override_a_files_keys_and_a_vehicle_object_is_used_as_given():
    scenario = ROOT / "examples" / "scenarios" / "straight-line-braking.toml"
    base = vdyn.simulate(scenario)
    shorter = vdyn.simulate(scenario, duration="1 s")
    assert shorter.t[-1] == 1.0
    assert np.array_equal(shorter.states, base.states[: len(shorter)])
    heavy = vdyn.Vehicle.preset("bmw-320i").replace(mass=1500)
    run = vdyn.simulate(scenario, vehicle=heavy, duration="1 s")
    assert run.vehicle == heavy
    assert run.to_csv().count('"mass":1500.0') == 1
    # A dict of scenario keys is the keyword form.
    keys = dict(vehicle="bmw-320i", model="st", duration="0.5 s", initial={"v": 20})
    assert np.array_equal(vdyn.simulate(keys).states, vdyn.simulate(**keys).states)


def test_a_bad_key_is_a_scenario_error_naming_it(tmp_path):
    with pytest.raises(vdyn.ScenarioError, match="durration") as e:
        vdyn.simulate(vehicle="bmw-320i", model="st", durration="1 s", duration="1 s")
    assert isinstance(e.value, ValueError) and isinstance(e.value, vdyn.VdynError)
    assert "\n" not in str(e.value)
    assert ":1:" not in str(e.value), "no line numbers of text the caller never wrote"
    with pytest.raises(vdyn.ScenarioError, match="amplitud"):
        vdyn.simulate(
            vehicle="bmw-320i", model="st", duration="1 s", steering={"maneuver": "step", "amplitud": 0.1}
        )
    with pytest.raises(vdyn.ScenarioError, match=r"missing `model`, `duration`"):
        vdyn.simulate(vehicle="bmw-320i")
    with pytest.raises(vdyn.ScenarioError, match="`model`.*unknown model `sst`"):
        vdyn.simulate(vehicle="bmw-320i", model="sst", duration="1 s")
    with pytest.raises(vdyn.ScenarioError, match="`initial.v`"):
        vdyn.simulate(vehicle="bmw-320i", model="st", duration="1 s", initial={"v": "60 kg"})
    with pytest.raises(vdyn.VehicleError, match="unknown vehicle preset `bmw-330i`"):
        vdyn.simulate(vehicle="bmw-330i", model="st", duration="1 s")
    with pytest.raises(vdyn.ScenarioError, match=r"`inputs`: model `st`: expects 2 inputs \(steer_rate, accel\), got 3"):
        vdyn.simulate(vehicle="bmw-320i", model="st", duration="1 s", inputs=[0, 0, 0])
    with pytest.raises(vdyn.ScenarioError, match="`step`.*10 million steps"):
        vdyn.simulate(vehicle="bmw-320i", model="st", duration="1000 s", integrator={"step": 1e-12})
    bad = tmp_path / "bad.toml"
    bad.write_text('vehicle = "bmw-320i"\nmodel = "st"\nduration = "1 s"\nstepp = 1\n')
    with pytest.raises(vdyn.ScenarioError, match=r"bad.toml:4:1: .*`stepp`"):
        vdyn.simulate(bad)
    with pytest.raises(vdyn.ScenarioError, match="cannot read scenario"):
        vdyn.simulate(tmp_path / "missing.toml")
    with pytest.raises(vdyn.ScenarioError, match="is not a path to a scenario file"):
        vdyn.simulate(42)


def test_run_access_errors_and_pandas(monkeypatch):
    run = vdyn.simulate(vehicle="bmw-320i", model="st", duration="0.1 s", initial={"v": "20 m/s"})
    with pytest.raises(vdyn.ColumnError, match=r'run\["speeed"\]: no such column, expected one of t, x,') as e:
        run["speeed"]
    assert isinstance(e.value, KeyError)
    assert "speed" in run and "speeed" not in run
    assert repr(run).startswith("<vdyn.Run model=st vehicle=\"bmw-320i\" rows=101")
    # Without pandas: a clear ImportError (a None entry in sys.modules makes `import` fail).
    monkeypatch.setitem(sys.modules, "pandas", None)
    with pytest.raises(ImportError, match=r"run.to_pandas\(\): pandas is not installed \(pip install pandas\)"):
        run.to_pandas()
    # With a pandas: DataFrame gets one array per column, in column order.
    fake = types.ModuleType("pandas")
    fake.DataFrame = lambda data: ("DataFrame", data)
    monkeypatch.setitem(sys.modules, "pandas", fake)
    kind, data = run.to_pandas()
    assert kind == "DataFrame" and list(data) == run.columns
    for c in run.columns:
        assert np.array_equal(data[c], run[c])


def test_to_pandas_with_the_real_pandas():
    pandas = pytest.importorskip("pandas")
    run = vdyn.simulate(vehicle="bmw-320i", model="st", duration="0.1 s", initial={"v": "20 m/s"})
    df = run.to_pandas()
    assert isinstance(df, pandas.DataFrame) and list(df.columns) == run.columns
    assert np.array_equal(df["speed"].to_numpy(), run["speed"])


def test_a_numerical_fault_raises_with_the_partial_run_the_cli_writes(vdyn_cli, tmp_path):
    # RK4 at a 0.5 s step on st is far outside its stability region: the lateral states overflow.
    # The CLI writes the rows up to the fault and its summary, then fails with the fault.
    scenario = tmp_path / "diverge.toml"
    scenario.write_text(
        'vehicle = "bmw-320i"\nmodel = "st"\nduration = "200 s"\ninputs = [0.1, 0.0]\n'
        '[integrator]\nstep = "0.5 s"\n[initial]\nv = 20\n'
    )
    out, summary = tmp_path / "cli.csv", tmp_path / "cli.json"
    p = subprocess.run(
        [str(vdyn_cli), "simulate", str(scenario), "-o", str(out), "--summary", str(summary)],
        capture_output=True,
        text=True,
    )
    assert p.returncode == 1 and "non-finite state `" in p.stderr
    with pytest.raises(vdyn.SimulationError, match="non-finite state `") as e:
        vdyn.simulate(scenario)
    assert not isinstance(e.value, ValueError), "the input is valid; the run failed"
    assert str(e.value) in p.stderr
    partial = e.value.partial
    assert isinstance(partial, vdyn.Run) and len(partial) >= 2
    assert partial.to_csv() == out.read_text()
    assert partial.summary == json.loads(summary.read_text())
    assert partial.summary["stop_reason"] == "numerical_fault"
    assert np.all(np.isfinite(partial.states))
