"""vdyn.Batch: many vehicles stepped together. Oracles: closed forms of the kinematic model, an
independent RK4 loop over the CommonRoad package's own right-hand side (bit for bit), and
single-vehicle runs for per-vehicle parameters and thread counts."""
import math

import numpy as np
import pytest

import vdyn


def test_kinematic_model_matches_its_closed_forms():
    # ks at constant speed and steering angle: yaw rate v tan(delta)/L exactly (RK4 integrates a
    # linear yaw exactly), speed v0 + a t under a constant acceleration.
    v = vdyn.Vehicle.preset("bmw-320i")
    n, speed, steer, dt, steps = 3, 10.0, 0.1, 0.01, 100
    b = vdyn.Batch("ks", v, n)
    x0 = np.array([[0, 0, steer, speed, 0]] * n, dtype=float)
    b.reset(x0)
    u = np.array([[0.0, 0.0], [0.0, 0.0], [0.0, 1.0]])
    for _ in range(steps):
        x = b.step(u, dt)
    t = dt * steps
    yaw = speed * math.tan(steer) / v.wheelbase * t
    assert x[0, 4] == pytest.approx(yaw, rel=1e-12)
    # On the circle of radius R = L/tan(delta) about (0, R): position after the arc.
    r = v.wheelbase / math.tan(steer)
    assert x[0, 0] == pytest.approx(r * math.sin(yaw), abs=1e-9)
    assert x[0, 1] == pytest.approx(r * (1 - math.cos(yaw)), abs=1e-9)
    assert x[2, 3] == pytest.approx(speed + 1.0 * t, rel=1e-14)
    assert not b.done.any()


def rk4(f, x, u, p, h):
    k1 = f(x, u, p)
    k2 = f([xi + 0.5 * h * ki for xi, ki in zip(x, k1)], u, p)
    k3 = f([xi + 0.5 * h * ki for xi, ki in zip(x, k2)], u, p)
    k4 = f([xi + h * ki for xi, ki in zip(x, k3)], u, p)
    return [xi + h / 6.0 * (a + 2.0 * b + 2.0 * c + d) for xi, a, b, c, d in zip(x, k1, k2, k3, k4)]


def test_commonroad_behaviour_is_the_package_under_rk4_bit_for_bit():
    vm = pytest.importorskip("vehiclemodels", reason="commonroad-vehicle-models 3.0.2 is not installed")
    from vehiclemodels.parameters_vehicle2 import parameters_vehicle2
    from vehiclemodels.vehicle_dynamics_st import vehicle_dynamics_st

    p = parameters_vehicle2()
    starts = [[0, 0, 0.02 * i, 0.05 + 3.0 * i, 0.1 * i, 0, 0] for i in range(5)]  # through low speed
    inputs = [[0.05 * (i - 2), 0.5 * i - 1.0] for i in range(5)]
    b = vdyn.Batch("st", "bmw-320i", 5, commonroad=True)
    b.reset(np.array(starts, dtype=float))
    h, substeps, steps = 0.001, 2, 50
    u = np.array(inputs, dtype=float)
    for _ in range(steps):
        got = b.step(u, h * substeps, substeps=substeps)
    for i in range(5):
        x = [float(v) for v in starts[i]]
        for _ in range(steps * substeps):
            x = rk4(vehicle_dynamics_st, x, inputs[i], p, h)
        assert list(got[i]) == x, i


def test_out_is_written_in_place_and_returned():
    b = vdyn.Batch("st", "bmw-320i", 4)
    b.reset(np.array([0, 0, 0, 10.0, 0, 0, 0]))
    out = np.empty((4, 7))
    first = b.step(np.zeros((4, 2)), 0.01, out=out)
    assert first is out and out[0, 0] == pytest.approx(0.1, rel=1e-14)
    kept = b.step(np.zeros((4, 2)), 0.01)
    assert kept is not out and out[0, 0] == pytest.approx(0.1, rel=1e-14), "a new array, out untouched"
    with pytest.raises(vdyn.InputError, match=r"out: .*shape \(4, 7\)"):
        b.step(np.zeros((4, 2)), 0.01, out=np.empty((4, 6)))
    with pytest.raises(vdyn.InputError, match=r"u: expected an array of shape \(4, 2\)"):
        b.step(np.zeros((4, 3)), 0.01)
    with pytest.raises(vdyn.InputError, match=r"`dt` = -0.01"):
        b.step(np.zeros((4, 2)), -0.01)
    assert b.step(np.zeros((4, 2)), "10ms")[0, 0] == pytest.approx(0.3, rel=1e-13)
    with pytest.raises(vdyn.UnitError):
        b.step(np.zeros((4, 2)), "10 m")


def test_out_sharing_memory_with_u_gets_the_states_of_u_as_given():
    # u is a view of out's first values: the step reads u as it was, then writes the states.
    x0 = np.array([0, 0, 0.02, 10.0, 0, 0.1, 0.01])
    buffer = np.zeros(4 * 7)
    out, u = buffer.reshape(4, 7), buffer[:8].reshape(4, 2)
    u[:] = [[0.1, 1.0], [0.0, -1.0], [-0.1, 0.5], [0.05, 0.0]]
    given = u.copy()
    shared, alone = vdyn.Batch("st", "bmw-320i", 4), vdyn.Batch("st", "bmw-320i", 4)
    shared.reset(x0)
    alone.reset(x0)
    assert shared.step(u, 0.01, out=out) is out
    assert np.array_equal(out, alone.step(given, 0.01))
    # A bad out is refused before the step: the states stay as they were.
    before = shared.states
    with pytest.raises(vdyn.InputError, match="out: "):
        shared.step(given, 0.01, out=np.empty((4, 7), dtype=np.float32))
    assert np.array_equal(shared.states, before)


def test_done_vehicles_are_frozen_and_flagged_until_reset():
    b = vdyn.Batch("st", "bmw-320i", 3)
    x0 = np.array([0, 0, 0, 10.0, 0, 0, 0])
    b.reset(x0)
    u = np.zeros((3, 2))
    u[1, 0] = np.nan  # an infinite input would be clipped to the limits, as CommonRoad clips it
    x = b.step(u, 0.01)
    assert list(b.done) == [False, True, False]
    assert np.array_equal(x[1], x0), "frozen at its last finite state"
    x = b.step(np.zeros((3, 2)), 0.01)
    assert np.array_equal(x[1], x0) and x[0, 0] == pytest.approx(0.2, rel=1e-14)
    b.reset(np.tile(x0, (3, 1)), mask=[False, True, False])
    assert not b.done.any()
    assert b.states[0, 0] == pytest.approx(0.2, rel=1e-14) and b.states[1, 0] == 0.0
    # kst: a jack-knifed trailer (hitch angle past 90 deg) is out of the model's domain.
    k = vdyn.Batch("kst", "semi-trailer-truck", 2)
    k.reset(np.array([[0, 0, 0, 5.0, 0, 0.5], [0, 0, 0, 5.0, 0, 2.0]]))
    assert list(k.done) == [False, True]


def test_per_vehicle_parameters_match_single_vehicle_batches():
    base = vdyn.Vehicle.preset("bmw-320i")
    vehicles = [base.replace(mass=m) for m in (900.0, 1100.0, 1400.0)]
    b = vdyn.Batch("st", vehicles, 3)
    x0 = np.array([0, 0, 0.05, 15.0, 0, 0, 0])
    b.reset(x0)
    u = np.array([[0.1, 0.0]] * 3)
    for _ in range(20):
        x = b.step(u, 0.01)
    for i, v in enumerate(vehicles):
        single = vdyn.Batch("st", v, 1)
        single.reset(x0)
        for _ in range(20):
            y = single.step(u[:1], 0.01)
        assert np.array_equal(x[i], y[0])
    assert x[0, 5] != x[2, 5]
    with pytest.raises(vdyn.InputError, match="a list of 2 vehicles for n = 3"):
        vdyn.Batch("st", vehicles[:2], 3)


def test_results_do_not_depend_on_the_thread_count():
    n = 2048
    rng = np.random.default_rng(3)
    x0 = np.zeros((n, 7))
    x0[:, 3] = rng.uniform(0.0, 30.0, n)
    x0[:, 2] = rng.uniform(-0.1, 0.1, n)
    u = np.column_stack([rng.uniform(-0.2, 0.2, n), rng.uniform(-3, 3, n)])
    results = []
    for threads in (1, 2, None):
        b = vdyn.Batch("st", "bmw-320i", n, threads=threads)
        b.reset(x0)
        for _ in range(10):
            x = b.step(u, 0.001)
        results.append(x)
    assert np.array_equal(results[0], results[1]) and np.array_equal(results[0], results[2])


def test_bad_construction_is_a_clear_error():
    with pytest.raises(vdyn.ModelError, match="unknown model"):
        vdyn.Batch("bike", "bmw-320i", 2)
    with pytest.raises(vdyn.InputError, match="at least one vehicle"):
        vdyn.Batch("st", "bmw-320i", 0)
    with pytest.raises(vdyn.InputError, match="method"):
        vdyn.Batch("st", "bmw-320i", 2, method="rk45")
    with pytest.raises(vdyn.VehicleError, match="has no `trailer`"):
        vdyn.Batch("kst", "bmw-320i", 2)
    b = vdyn.Batch("st", "bmw-320i", 2)
    assert b.state_names == ["x", "y", "steer", "v", "yaw", "yaw_rate", "slip"] and len(b) == 2
    with pytest.raises(vdyn.InputError, match=r"x0: expected an array of shape \(2, 7\)"):
        b.reset(np.zeros((3, 7)))


@pytest.mark.parametrize("model", ["std", "mb"])
def test_std_and_mb_on_the_lane_engine_are_the_one_at_a_time_engines_bits(model, monkeypatch):
    # 19 vehicles (two full groups of eight and a short one) from 0 to 30 m/s: the dynamic
    # equations in lanes and, below the hand-over band, the scalar model lane by lane.
    n = 19
    speeds = np.linspace(0.0, 30.0, n)
    x0 = np.array([vdyn.initial_state(model, [0, 0, 0.02, s, 0, 0, 0], "bmw-320i") for s in speeds])
    u = np.column_stack([np.linspace(-0.3, 0.3, n), np.linspace(-4.0, 3.0, n)])
    results = {}
    for simd in ("off", "baseline", "auto"):
        monkeypatch.setenv("VDYN_SIMD", simd)
        b = vdyn.Batch(model, "bmw-320i", n)
        b.reset(x0)
        for _ in range(5):
            x = b.step(u, 0.01, substeps=10)
        results[simd] = x.view(np.uint64).copy()
    assert np.array_equal(results["off"], results["baseline"])
    assert np.array_equal(results["off"], results["auto"])
    assert not np.array_equal(x, np.array(x0))
