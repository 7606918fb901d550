"""vdyn.Scenario. The oracles: the command-line tool's run of the same scenario file (bit for bit),
vdyn.simulate of the file path (the form checked against the CLI in test_simulate.py), and a
closed form for the keyword form (ks straight ahead at constant speed goes v·t)."""
import pathlib

import numpy as np
import pytest

import vdyn

ROOT = pathlib.Path(__file__).resolve().parents[3]
STEP_STEER = ROOT / "examples" / "scenarios" / "step-steer.toml"


def test_a_loaded_scenario_runs_as_the_cli_runs_the_file(run_cli, tmp_path):
    out = tmp_path / "cli.csv"
    run_cli("simulate", STEP_STEER, "-o", out)
    scenario = vdyn.Scenario.load(STEP_STEER)
    assert scenario.model == "st" and scenario.vehicle.name == "bmw-320i"
    assert scenario.origin == str(STEP_STEER) and scenario.description.startswith("ISO 7401")
    assert vdyn.simulate(scenario).to_csv() == out.read_text()


def test_from_toml_and_the_keyword_form_are_the_file():
    text = STEP_STEER.read_text()
    want = vdyn.simulate(STEP_STEER)
    assert vdyn.simulate(vdyn.Scenario.from_toml(text)).to_csv() == want.to_csv()
    keys = vdyn.Scenario.load(STEP_STEER).to_dict()
    assert keys["initial"] == {"v": "80 km/h"}
    assert vdyn.simulate(vdyn.Scenario(**keys)).to_csv() == want.to_csv()
    assert vdyn.simulate(vdyn.Scenario(keys)).to_csv() == want.to_csv()
    assert vdyn.Scenario.from_toml(vdyn.Scenario(**keys).to_toml()).to_dict() == keys


def test_keywords_merge_over_a_scenario_as_over_its_file():
    scenario = vdyn.Scenario.load(STEP_STEER)
    merged = vdyn.simulate(scenario, duration="1 s", initial={"v": "60 km/h"})
    assert merged.to_csv() == vdyn.simulate(STEP_STEER, duration="1 s", initial={"v": "60 km/h"}).to_csv()
    replaced = scenario.replace(duration="1 s", initial={"v": "60 km/h"})
    assert vdyn.simulate(replaced).to_csv() == merged.to_csv()
    assert scenario.to_dict()["duration"] == "4 s", "replace returns a new scenario"
    car = vdyn.Vehicle.preset("bmw-320i").replace(mass="1.5 t")
    heavy = vdyn.Scenario.load(STEP_STEER).replace(vehicle=car)
    assert heavy.vehicle.mass == 1500.0
    assert vdyn.simulate(heavy).vehicle.mass == 1500.0


def test_the_keyword_form_matches_the_closed_form():
    s = vdyn.Scenario(vehicle="bmw-320i", model="ks", duration="3 s", inputs=[0.0, 0.0], initial={"v": "72km/h"})
    run = vdyn.simulate(s)
    assert run["x"][-1] == pytest.approx(60.0, rel=1e-12)
    assert np.allclose(run["y"], 0.0, atol=1e-12)
    assert "Scenario keywords" in repr(s)


def test_a_relative_vehicle_path_is_resolved_against_base(tmp_path):
    (tmp_path / "cars").mkdir()
    (tmp_path / "cars" / "car.toml").write_text((ROOT / "data" / "vehicles" / "bmw-320i.toml").read_text())
    text = 'vehicle = "car.toml"\nmodel = "ks"\nduration = "1 s"\ninputs = [0.0, 0.0]\n[initial]\nv = "10 m/s"\n'
    s = vdyn.Scenario.from_toml(text, base=tmp_path / "cars")
    assert vdyn.simulate(s)["x"][-1] == pytest.approx(10.0, rel=1e-12)
    with pytest.raises(vdyn.VehicleError, match="car.toml"):
        vdyn.Scenario.from_toml(text).vehicle


def test_errors_name_the_file_the_line_and_the_key(tmp_path):
    with pytest.raises(vdyn.ScenarioError, match=r"scenario text:3:1: unknown key `duraton`") as e:
        vdyn.Scenario.from_toml('vehicle = "bmw-320i"\nmodel = "st"\nduraton = "1 s"\n')
    assert isinstance(e.value, ValueError)
    bad = tmp_path / "bad.toml"
    bad.write_text('vehicle = "bmw-320i"\nmodel = "st"\nduraton = "1 s"\n')
    with pytest.raises(vdyn.ScenarioError, match=r"bad.toml:3:1: unknown key `duraton`"):
        vdyn.Scenario.load(bad)
    with pytest.raises(vdyn.ScenarioError, match=r"cannot read scenario .*nowhere.toml"):
        vdyn.Scenario.load(tmp_path / "nowhere.toml")
    with pytest.raises(vdyn.ScenarioError, match=r"Scenario keywords: missing `duration`"):
        vdyn.Scenario(vehicle="bmw-320i", model="st")
    with pytest.raises(vdyn.ScenarioError, match=r"Scenario keywords: unknown key `duraton`"):
        vdyn.Scenario(vehicle="bmw-320i", model="st", duration=1, duraton=2)
    with pytest.raises(vdyn.ScenarioError, match=r"scenario: 3 is not a path"):
        vdyn.Scenario(3)
