"""FMUs exported by `vdyn fmu export`, validated and run by an independent FMI tool, fmpy.

Each FMU passes `fmpy.validation.validate_fmu` with no problem reported, and fmpy's runs of it
reproduce `vdyn simulate` runs of the same inputs:

- Co-Simulation (vdyn's RK4 inside, one step per 1 ms communication step, inputs held over each
  step by fmpy) against `vdyn simulate` with the same input rows as `held_inputs` (row k held
  over step k), to 1e-9;
- Model Exchange with fmpy's forward Euler at 1 ms against `vdyn simulate --integrator euler`
  with the same held rows, to 1e-9;
- Model Exchange with fmpy's CVode (SUNDIALS, from fmpy's wheel) against vdyn's DOPRI5, to 1e-6,
  with constant raw inputs (a ramp steer): vdyn's DOPRI5 takes no per-step held inputs.

The inputs are the models' raw inputs (steering rate, longitudinal demand), sampled at the
communication points: a step steer (ISO 7401: 2 degrees of road-wheel angle with a 0.2 s rise,
so a steering rate of 0.1745 rad/s for 0.2 s), and an open-loop ISO 3888-2 steer input (the
steering rates that vdyn's path-following driver commanded to `st` through the ISO 3888-2 course
at 60 km/h, recorded once and replayed open loop to both models; at 80 km/h `mb` lifts a wheel
and, having no rollover mechanics, diverges).

The FMU's shared library is found beside the vdyn binary (target/debug, where `tools/test`
builds both with `cargo build -p vdyn-cli -p vdyn-fmu`).
"""
import csv
import io
import math
import os
import pathlib
import subprocess

import numpy as np
import pytest

fmpy = pytest.importorskip("fmpy", reason="fmpy is not installed (tools/test installs it from PyPI)")
from fmpy import simulate_fmu  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402

STEP = 1e-3
MODELS = ["st", "mb"]
STATES = {"st": ["x", "y", "steer", "v", "yaw", "yaw_rate", "slip"]}


@pytest.fixture(scope="module")
def fmu_library(vdyn_cli):
    """libvdyn_fmu.so beside the vdyn binary; built with it (`cargo build -p vdyn-cli -p
    vdyn-fmu`, a no-op when current) unless VDYN_CLI names the binary."""
    lib = pathlib.Path(vdyn_cli).parent / "libvdyn_fmu.so"
    if not os.environ.get("VDYN_CLI"):
        root = pathlib.Path(__file__).resolve().parents[3]
        subprocess.run(["cargo", "build", "--quiet", "-p", "vdyn-cli", "-p", "vdyn-fmu"], cwd=root, check=True)
    assert lib.is_file(), f"{lib}: build it with `cargo build -p vdyn-cli -p vdyn-fmu`"
    return lib


@pytest.fixture(scope="module")
def fmus(vdyn_cli, fmu_library, tmp_path_factory):
    """One FMU (both interfaces, RK4 inside) per model, exported by the command line."""
    out = tmp_path_factory.mktemp("fmu")
    paths = {}
    for model in MODELS:
        path = out / f"{model}.fmu"
        p = subprocess.run(
            [str(vdyn_cli), "fmu", "export", "--model", model, "--vehicle", "bmw-320i", "-o", str(path)],
            capture_output=True,
            text=True,
        )
        assert p.returncode == 0, p.stderr
        paths[model] = path
    return paths


def read_run(path):
    """The columns of a vdyn run file (`# ` comment lines, then the CSV) as arrays by name."""
    lines = [line for line in pathlib.Path(path).read_text().splitlines() if not line.startswith("#")]
    rows = list(csv.reader(io.StringIO("\n".join(lines))))
    header, data = rows[0], np.array([[float(v) for v in r] for r in rows[1:]])
    return {name: data[:, i] for i, name in enumerate(header)}


def state_names(run_cli, model):
    import json

    info = json.loads(run_cli("models", "show", model, "--json"))
    return [s["name"] for s in info["states"]]


def simulate_held(run_cli, tmp_path, model, rows, v0, method):
    """`vdyn simulate` with `rows` as held_inputs (one per step of STEP)."""
    body = ",\n".join(f"[{u[0]!r}, {u[1]!r}]" for u in rows)
    scenario = tmp_path / f"{model}-{method}.toml"
    scenario.write_text(
        f'vehicle = "bmw-320i"\nmodel = "{model}"\nduration = {len(rows) * STEP!r}\n'
        f"held_inputs = [\n{body}\n]\n[initial]\nv = {v0!r}\n"
        f'[integrator]\nmethod = "{method}"\nstep = {STEP!r}\n'
    )
    out = tmp_path / f"{model}-{method}.csv"
    run_cli("simulate", scenario, "-o", out)
    return read_run(out)


def input_signal(rows):
    """fmpy's input table: the rows at the communication points t_k = k STEP."""
    n = len(rows)
    sig = np.zeros(n, dtype=[("time", np.float64), ("steer_rate", np.float64), ("accel", np.float64)])
    sig["time"] = np.arange(n) * STEP
    sig["steer_rate"] = [u[0] for u in rows]
    sig["accel"] = [u[1] for u in rows]
    return sig


def step_steer_rows(duration=1.5):
    """ISO 7401 step steer as raw inputs: 2 deg road-wheel angle in 0.2 s from t = 0.1 s."""
    rate = math.radians(2.0) / 0.2
    return [[rate if 100 <= k < 300 else 0.0, 0.0] for k in range(round(duration / STEP))]


@pytest.fixture(scope="module")
def iso3888_rows(vdyn_cli, tmp_path_factory):
    """The steering rates and demands vdyn's driver commanded through the ISO 3888-2 course at
    60 km/h (st, RK4 at 1 ms), one row per step: an open-loop ISO 3888-2 input."""
    d = tmp_path_factory.mktemp("iso")
    scenario = d / "iso.toml"
    scenario.write_text(
        'vehicle = "bmw-320i"\nmodel = "st"\nduration = 4.0\n[initial]\nv = "60 km/h"\n'
        '[driver]\nspeed = "60 km/h"\n[course]\ntype = "iso3888-2"\n'
    )
    out = d / "iso.csv"
    p = subprocess.run([str(vdyn_cli), "simulate", str(scenario), "-o", str(out)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    run = read_run(out)
    rows = [[float(a), float(b)] for a, b in zip(run["u_steer_rate"][:-1], run["u_accel"][:-1])]
    assert max(abs(r[0]) for r in rows) > 0.05, "the driver steered through the lane change"
    return rows


def assert_close(fmu_result, run, names, tol):
    for name in names:
        got, want = fmu_result[name], run[name]
        assert len(got) == len(want), f"{name}: {len(got)} rows, vdyn {len(want)}"
        err = np.max(np.abs(got - want) / (1.0 + np.abs(want)))
        assert err <= tol, f"{name}: largest difference {err:.3e} (tolerance {tol:.0e})"


@pytest.mark.parametrize("model", MODELS)
def test_the_exported_fmu_passes_fmpy_validation(fmus, model):
    assert validate_fmu(str(fmus[model])) == []


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("maneuver", ["step-steer", "iso3888-2"])
def test_co_simulation_with_rk4_reproduces_vdyn_simulate(fmus, run_cli, tmp_path, iso3888_rows, model, maneuver):
    rows = step_steer_rows() if maneuver == "step-steer" else iso3888_rows
    v0 = 60 / 3.6 if maneuver == "iso3888-2" else 20.0
    result = simulate_fmu(
        str(fmus[model]),
        fmi_type="CoSimulation",
        start_values={"init.v": v0},
        stop_time=len(rows) * STEP,
        output_interval=STEP,
        input=input_signal(rows),
    )
    run = simulate_held(run_cli, tmp_path, model, rows, v0, "rk4")
    names = state_names(run_cli, model)
    assert_close(result, run, names, 1e-9)
    # The FMU's outputs that depend on the state alone are the run file's derived columns.
    assert_close(result, run, ["cg_x", "cg_y", "heading", "speed", "steer_angle", "slip_angle_cg"], 1e-9)
    # The run did something: the car turned.
    assert abs(run["yaw"][-1]) > 0.01 or abs(run["y"][-1]) > 0.5


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("maneuver", ["step-steer", "iso3888-2"])
def test_model_exchange_with_euler_reproduces_vdyn_simulate_euler(fmus, run_cli, tmp_path, iso3888_rows, model, maneuver):
    rows = step_steer_rows(1.0) if maneuver == "step-steer" else iso3888_rows
    v0 = 60 / 3.6 if maneuver == "iso3888-2" else 20.0
    result = simulate_fmu(
        str(fmus[model]),
        fmi_type="ModelExchange",
        solver="Euler",
        step_size=STEP,
        output_interval=STEP,
        start_values={"init.v": v0},
        stop_time=len(rows) * STEP,
        input=input_signal(rows),
    )
    run = simulate_held(run_cli, tmp_path, model, rows, v0, "euler")
    assert_close(result, run, state_names(run_cli, model), 1e-9)


@pytest.mark.parametrize("model", MODELS)
def test_model_exchange_with_cvode_agrees_with_vdyn_dopri5(fmus, run_cli, tmp_path, model):
    # A ramp steer: a constant steering rate of 0.05 rad/s and a drive demand of 0.5 m/s^2.
    duration, u = 1.0, [0.05, 0.5]
    result = simulate_fmu(
        str(fmus[model]),
        fmi_type="ModelExchange",
        solver="CVode",
        relative_tolerance=1e-10,
        output_interval=0.01,
        start_values={"init.v": 20.0},
        stop_time=duration,
        input=np.array([(0.0, *u), (duration, *u)], dtype=[("time", np.float64), ("steer_rate", np.float64), ("accel", np.float64)]),
    )
    scenario = tmp_path / f"{model}-dopri5.toml"
    scenario.write_text(
        f'vehicle = "bmw-320i"\nmodel = "{model}"\nduration = {duration}\ninputs = [{u[0]}, {u[1]}]\n'
        '[initial]\nv = 20.0\n[integrator]\nmethod = "dopri5"\nstep = 0.01\nrtol = 1e-10\natol = 1e-12\n'
    )
    out = tmp_path / f"{model}-dopri5.csv"
    run_cli("simulate", scenario, "-o", out)
    run = read_run(out)
    assert_close(result, run, state_names(run_cli, model), 1e-6)
    assert abs(run["steer"][-1] - 0.05) < 1e-9


def test_parameters_of_the_fmu_override_the_vehicle(fmus, run_cli, tmp_path):
    # The FMU's `mass` parameter against the same change in a vehicle file.
    rows = step_steer_rows(0.5)
    result = simulate_fmu(
        str(fmus["st"]),
        fmi_type="CoSimulation",
        start_values={"init.v": 20.0, "mass": 1500.0},
        stop_time=len(rows) * STEP,
        output_interval=STEP,
        input=input_signal(rows),
    )
    vehicle = tmp_path / "heavy.toml"
    text = run_cli("vehicles", "show", "bmw-320i")
    vehicle.write_text(text.replace("mass = 1093.2952334674046", "mass = 1500.0", 1))
    body = ",\n".join(f"[{u[0]!r}, {u[1]!r}]" for u in rows)
    scenario = tmp_path / "heavy-scenario.toml"
    scenario.write_text(
        f'vehicle = "{vehicle}"\nmodel = "st"\nduration = {len(rows) * STEP!r}\nheld_inputs = [\n{body}\n]\n'
        "[initial]\nv = 20.0\n"
    )
    out = tmp_path / "heavy.csv"
    run_cli("simulate", scenario, "-o", out)
    run = read_run(out)
    assert_close(result, run, STATES["st"], 1e-9)
    light = simulate_held(run_cli, tmp_path, "st", rows, 20.0, "rk4")
    assert abs(light["yaw_rate"][-1] - run["yaw_rate"][-1]) > 1e-4, "the mass changed the response"


def test_the_readme_fmpy_example_runs_as_written(fmus, tmp_path, monkeypatch, capsys):
    import re
    import shutil

    root = pathlib.Path(__file__).resolve().parents[3]
    section = (root / "README.md").read_text().split("\n### FMUs", 1)[1].split("\n### ", 1)[0]
    blocks = re.findall(r"```python\n(.*?)```", section, flags=re.S)
    assert len(blocks) == 1 and "simulate_fmu(" in blocks[0]
    assert "vdyn fmu export --model st --vehicle bmw-320i -o st.fmu" in section
    shutil.copy(fmus["st"], tmp_path / "st.fmu")
    monkeypatch.chdir(tmp_path)
    exec(compile(blocks[0], "README.md fmpy example", "exec"), {"__name__": "__readme__"})
    out = capsys.readouterr().out
    assert re.fullmatch(r"yaw rate after 2 s: 0\.\d{4} rad/s\n", out), out


def test_model_exchange_event_indicators_let_cvode_locate_the_low_speed_band(fmus):
    # st braking at 1 m/s^2 from 3 m/s crosses the ends of its low-speed band (1.0 and 0.5 m/s,
    # vdyn::models::st::LOW_SPEED_BAND) at t = 2.0 s and 2.5 s; fmpy's event handling records
    # the located events between the 0.3 s output points, each before and after the event.
    u = np.array([(0.0, 0.0, -1.0), (3.0, 0.0, -1.0)], dtype=[("time", np.float64), ("steer_rate", np.float64), ("accel", np.float64)])
    result = simulate_fmu(
        str(fmus["st"]),
        fmi_type="ModelExchange",
        solver="CVode",
        relative_tolerance=1e-8,
        output_interval=0.3,
        start_values={"init.v": 3.0},
        stop_time=3.0,
        input=u,
        output=["v"],
    )
    for t_event, v_event in [(2.0, 1.0), (2.5, 0.5)]:
        at = np.abs(result["time"] - t_event) < 1e-6
        assert at.sum() == 2, f"the event at {t_event} s was not located: {result['time']}"
        assert np.all(np.abs(result["v"][at] - v_event) < 1e-6)


def test_co_simulation_with_dopri5_inside_agrees_with_vdyn_dopri5(vdyn_cli, fmu_library, run_cli, tmp_path):
    # The error-controlled integrator inside, restarted at every 10 ms communication point,
    # against one vdyn DOPRI5 run, with constant inputs (a ramp steer).
    path = tmp_path / "st-dopri5.fmu"
    run_cli("fmu", "export", "--model", "st", "--integrator", "dopri5", "--rtol", "1e-10", "--atol", "1e-12", "-o", path)
    assert validate_fmu(str(path)) == []
    duration, u = 1.0, [0.05, 0.5]
    result = simulate_fmu(
        str(path),
        fmi_type="CoSimulation",
        output_interval=0.01,
        start_values={"init.v": 20.0},
        stop_time=duration,
        input=np.array([(0.0, *u), (duration, *u)], dtype=[("time", np.float64), ("steer_rate", np.float64), ("accel", np.float64)]),
    )
    scenario = tmp_path / "st-dopri5.toml"
    scenario.write_text(
        f'vehicle = "bmw-320i"\nmodel = "st"\nduration = {duration}\ninputs = [{u[0]}, {u[1]}]\n'
        '[initial]\nv = 20.0\n[integrator]\nmethod = "dopri5"\nstep = 0.01\nrtol = 1e-10\natol = 1e-12\n'
    )
    out = tmp_path / "st-dopri5.csv"
    run_cli("simulate", scenario, "-o", out)
    assert_close(result, read_run(out), STATES["st"], 1e-6)


@pytest.mark.parametrize("interface, fmi_type", [("cs", "CoSimulation"), ("me", "ModelExchange")])
def test_an_fmu_of_one_interface_validates_and_runs_in_it(run_cli, fmu_library, tmp_path, interface, fmi_type):
    path = tmp_path / f"ks-{interface}.fmu"
    run_cli("fmu", "export", "--model", "ks", "--interface", interface, "-o", path)
    assert validate_fmu(str(path)) == []
    md = fmpy.read_model_description(str(path))
    assert (md.coSimulation is not None, md.modelExchange is not None) == (interface == "cs", interface == "me")
    # ks at 10 m/s straight on, no inputs: x = 10 t exactly.
    result = simulate_fmu(str(path), fmi_type=fmi_type, start_values={"init.v": 10.0}, stop_time=0.5, output_interval=0.01, output=["x"])
    assert abs(result["x"][-1] - 5.0) < 1e-9


def test_a_vehicle_with_a_tire_property_file_travels_in_the_fmu(run_cli, fmu_library, tmp_path):
    # The BMW with a shipped MF 5.2 .tir file on both axles (`[tires] front`, the rear following
    # it): the FMU carries the file in resources/tires/ and runs as vdyn simulate does.
    import shutil
    import zipfile

    root = pathlib.Path(__file__).resolve().parents[3]
    (tmp_path / "tires").mkdir()
    shutil.copy(root / "data" / "tires" / "chrono_mf_185_80R14.tir", tmp_path / "tires" / "car.tir")
    car = tmp_path / "car.toml"
    car.write_text(run_cli("vehicles", "show", "bmw-320i") + '\n[tires]\nfront = "tires/car.tir"\n')
    path = tmp_path / "mb-tir.fmu"
    run_cli("fmu", "export", "--model", "mb", "--vehicle", car, "-o", path)
    assert validate_fmu(str(path)) == []
    assert "resources/tires/front.tir" in zipfile.ZipFile(path).namelist()
    rows = step_steer_rows(1.0)
    result = simulate_fmu(
        str(path),
        fmi_type="CoSimulation",
        start_values={"init.v": 20.0},
        stop_time=len(rows) * STEP,
        output_interval=STEP,
        input=input_signal(rows),
    )
    body = ",\n".join(f"[{u[0]!r}, {u[1]!r}]" for u in rows)
    scenario = tmp_path / "tir.toml"
    scenario.write_text(
        f'vehicle = "{car}"\nmodel = "mb"\nduration = {len(rows) * STEP!r}\nheld_inputs = [\n{body}\n]\n[initial]\nv = 20.0\n'
    )
    run_cli("simulate", scenario, "-o", tmp_path / "tir.csv")
    run = read_run(tmp_path / "tir.csv")
    assert_close(result, run, state_names(run_cli, "mb"), 1e-9)
    # Another tire than CommonRoad's PAC2002: another response.
    plain = simulate_held(run_cli, tmp_path, "mb", rows, 20.0, "rk4")
    assert abs(plain["yaw_rate"][-1] - run["yaw_rate"][-1]) > 1e-4
