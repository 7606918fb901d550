"""vdyn.commonroad against the real commonroad-vehicle-models 3.0.2 package: its published unit
test vectors, random states in every regime, the parameter sets, the init functions, and ODE
solver runs of each model through both. Equality is exact (==): the drop-in is bit-identical."""
import math
import random

import pytest

import vdyn
import vdyn.commonroad as vc

vm = pytest.importorskip("vehiclemodels", reason="commonroad-vehicle-models 3.0.2 is not installed")
from vehiclemodels.init_ks import init_ks
from vehiclemodels.init_kst import init_kst
from vehiclemodels.init_mb import init_mb
from vehiclemodels.init_st import init_st
from vehiclemodels.init_std import init_std
from vehiclemodels.parameters_vehicle1 import parameters_vehicle1
from vehiclemodels.parameters_vehicle2 import parameters_vehicle2
from vehiclemodels.parameters_vehicle3 import parameters_vehicle3
from vehiclemodels.parameters_vehicle4 import parameters_vehicle4
from vehiclemodels.vehicle_dynamics_ks import vehicle_dynamics_ks
from vehiclemodels.vehicle_dynamics_kst import vehicle_dynamics_kst
from vehiclemodels.vehicle_dynamics_mb import vehicle_dynamics_mb
from vehiclemodels.vehicle_dynamics_st import vehicle_dynamics_st
from vehiclemodels.vehicle_dynamics_std import vehicle_dynamics_std

PACKAGE_PARAMETERS = [parameters_vehicle1, parameters_vehicle2, parameters_vehicle3, parameters_vehicle4]
VDYN_PARAMETERS = [vc.parameters_vehicle1, vc.parameters_vehicle2, vc.parameters_vehicle3, vc.parameters_vehicle4]
MODELS = {
    # name: (package function, vdyn function, vehicles 1..4 it applies to)
    "ks": (vehicle_dynamics_ks, vc.vehicle_dynamics_ks, [1, 2, 3, 4]),
    "kst": (vehicle_dynamics_kst, vc.vehicle_dynamics_kst, [4]),
    "st": (vehicle_dynamics_st, vc.vehicle_dynamics_st, [1, 2, 3]),
    "std": (vehicle_dynamics_std, vc.vehicle_dynamics_std, [1, 2, 3]),
    "mb": (vehicle_dynamics_mb, vc.vehicle_dynamics_mb, [1, 2, 3]),
}
GROUPS = {
    "steering": ["min", "max", "v_min", "v_max", "kappa_dot_max", "kappa_dot_dot_max"],
    "longitudinal": ["v_min", "v_max", "v_switch", "a_max", "j_max", "j_dot_max"],
    "trailer": ["l", "w", "l_hitch", "l_total", "l_wb"],
}


def same(a, b):
    """Exactly equal lists of floats (== treats 0.0 and -0.0 alike, as the parity docs allow)."""
    return len(a) == len(b) and all(float(x) == float(y) for x, y in zip(a, b))


@pytest.mark.parametrize("number", [1, 2, 3, 4])
def test_parameter_sets_match_the_package_attribute_for_attribute(number):
    theirs, ours = PACKAGE_PARAMETERS[number - 1](), VDYN_PARAMETERS[number - 1]()
    for name, value in vars(theirs).items():
        if name in GROUPS or name == "tire":
            sub_t, sub_o = value, getattr(ours, name)
            for field, v in vars(sub_t).items():
                assert getattr(sub_o, field) == v, f"{name}.{field}"
        else:
            assert getattr(ours, name) == value, name
    assert sorted(vars(theirs)) == sorted(n for n in dir(ours))


def run_package_unit_test(module, method, with_vdyn):
    """Runs one method of the package's own unit test module, with its functions and parameter
    sets swapped for vdyn's when `with_vdyn`; returns (passed, derivative computed)."""
    import unittest

    names = {
        "vehicle_dynamics_ks": vc.vehicle_dynamics_ks,
        "vehicle_dynamics_kst": vc.vehicle_dynamics_kst,
        "vehicle_dynamics_st": vc.vehicle_dynamics_st,
        "vehicle_dynamics_std": vc.vehicle_dynamics_std,
        "vehicle_dynamics_mb": vc.vehicle_dynamics_mb,
        "parameters_vehicle2": vc.parameters_vehicle2,
        "parameters_vehicle4": vc.parameters_vehicle4,
    }
    saved = {k: getattr(module, k) for k in names}
    recorded = []
    try:
        for k, f in names.items():
            original = f if with_vdyn else saved[k]
            if k.startswith("vehicle_dynamics"):
                def wrapped(*args, _f=original):
                    out = _f(*args)
                    recorded.append([float(v) for v in out])
                    return out
                setattr(module, k, wrapped)
            else:
                setattr(module, k, original)
        result = unittest.TestResult()
        module.TestDerivatives(method).run(result)
        return result.wasSuccessful(), recorded
    finally:
        for k, f in saved.items():
            setattr(module, k, f)


@pytest.mark.parametrize("method", ["test_ks", "test_kst", "test_st", "test_std", "test_mb"])
def test_the_packages_own_unit_tests_give_the_same_outcome_and_numbers(method):
    from vehiclemodels.unit_tests import test_derivatives as module

    theirs = run_package_unit_test(module, method, with_vdyn=False)
    ours = run_package_unit_test(module, method, with_vdyn=True)
    assert ours[1] and same(ours[1][0], theirs[1][0])
    # The package fails its own test_std (its reference values belong to vehicle_dynamics_std_old);
    # vdyn reproduces the package, so it fails that test identically and passes the others.
    assert ours[0] == theirs[0] == (method != "test_std")


def core_state(rng, p, regime):
    smax = p.steering.max
    speed = {
        "normal": rng.uniform(2.0, 0.9 * p.longitudinal.v_max),
        "low": rng.uniform(-0.099, 0.099),
        "blend": rng.uniform(0.1, 0.35),
        "reverse": rng.uniform(p.longitudinal.v_min, -0.1),
        "saturated": rng.uniform(0.5, p.longitudinal.v_max * 1.05),
        "stop": rng.uniform(1.0, 20.0),
    }[regime]
    steer = rng.choice([smax, -smax, 1.05 * smax]) if regime == "stop" else rng.uniform(-0.6, 0.6) * smax
    return [rng.uniform(-50, 50), rng.uniform(-50, 50), steer, speed, rng.uniform(-math.pi, math.pi),
            rng.uniform(-0.8, 0.8), rng.uniform(-0.15, 0.15)]


def random_inputs(rng, p, regime):
    if regime in ("saturated", "stop"):
        return [rng.choice([-1, 1]) * rng.uniform(1.0, 3.0) * p.steering.v_max,
                rng.choice([-1, 1]) * rng.uniform(1.0, 2.0) * p.longitudinal.a_max]
    return [rng.uniform(-1, 1) * p.steering.v_max, rng.uniform(-0.9, 0.9) * p.longitudinal.a_max]


def random_state(rng, model, p, core):
    if model == "ks":
        return init_ks(core)
    if model == "kst":
        return init_kst(core, rng.uniform(-1.2, 1.2) if rng.random() < 0.8 else rng.choice([-1.8, 1.8]))
    if model == "st":
        return list(init_st(core))
    if model == "std":
        x = init_std(list(core), p)
        x[7] *= rng.uniform(0.8, 1.2)
        x[8] *= rng.uniform(0.8, 1.2)
        return x
    x = init_mb(core, p)
    for i in range(6, 23):
        x[i] += rng.uniform(-0.05, 0.05)
    for i in range(23, 27):
        x[i] *= rng.uniform(0.9, 1.1)
    return x


@pytest.mark.parametrize("model", list(MODELS))
def test_random_states_in_every_regime_are_bit_identical(model):
    package_f, vdyn_f, vehicles = MODELS[model]
    rng = random.Random(20261)
    checked = raised = 0
    regimes = ["normal", "low", "blend", "reverse", "saturated", "stop"]
    for number in vehicles:
        theirs, ours = PACKAGE_PARAMETERS[number - 1](), VDYN_PARAMETERS[number - 1]()
        for k in range(60 if model != "mb" else 24):
            regime = regimes[k % len(regimes)]
            x = random_state(rng, model, theirs, core_state(rng, theirs, regime))
            u = random_inputs(rng, theirs, regime)
            try:
                want = package_f(list(x), list(u), theirs)
            except ZeroDivisionError:
                raised += 1  # vdyn defines these values instead (see the module docs)
                continue
            assert same(vdyn_f(x, u, ours), want), (model, number, regime, x, u)
            # The package's own parameter object gives the same numbers.
            assert same(vdyn_f(x, u, theirs), want), (model, number, regime)
            checked += 1
    assert checked >= 40 and raised < checked


def test_init_functions_match():
    rng = random.Random(7)
    for number in [1, 2, 3]:
        theirs, ours = PACKAGE_PARAMETERS[number - 1](), VDYN_PARAMETERS[number - 1]()
        for regime in ["normal", "low", "reverse"]:
            core = core_state(rng, theirs, regime)
            assert same(vc.init_ks(core), init_ks(list(core)))
            assert vc.init_st(core) is core and init_st(core) is core
            assert same(vc.init_std(core, ours), init_std(list(core), theirs))
            assert same(vc.init_std(core, theirs), init_std(list(core), theirs))
            assert same(vc.init_mb(core, ours), init_mb(list(core), theirs))
            assert same(vc.init_mb(core, theirs), init_mb(list(core), theirs))
            assert same(vc.init_kst(core, 0.3), init_kst(list(core), 0.3))


def test_attribute_changes_between_calls_take_effect_on_both_kinds_of_parameter_object():
    x = [0.0, 0.0, 0.05, 15.0, 0.1, 0.2, 0.01]
    u = [0.1, 1.0]
    theirs, ours = parameters_vehicle2(), vc.parameters_vehicle2()
    before = vc.vehicle_dynamics_st(x, u, theirs)
    # Both objects used once before the change (vdyn keeps a model built from its own object).
    assert same(vc.vehicle_dynamics_st(x, u, ours), before)
    assert same(vc.vehicle_dynamics_ks(x, u, ours), vehicle_dynamics_ks(x, u, theirs))
    theirs.tire.p_dy1 = 0.8
    ours.tire.p_dy1 = 0.8
    theirs.m = 1500.0
    ours.m = 1500.0
    want = vehicle_dynamics_st(x, u, theirs)
    assert not same(before, want)
    assert same(vc.vehicle_dynamics_st(x, u, theirs), want)
    assert same(vc.vehicle_dynamics_st(x, u, ours), want)
    # Steering stop moved below the current angle: the steering rate is cut, as in the package.
    theirs.steering.max = 0.04
    ours.steering.max = 0.04
    assert vehicle_dynamics_st(x, u, theirs)[2] == 0.0
    assert same(vc.vehicle_dynamics_st(x, u, ours), vehicle_dynamics_st(x, u, theirs))
    # ks reads the same object's other values; each function sees only its own changes.
    theirs.a, ours.a = 1.3, 1.3
    assert same(vc.vehicle_dynamics_ks(x, u, ours), vehicle_dynamics_ks(x, u, theirs))
    assert same(vc.vehicle_dynamics_ks(x, u, theirs), vehicle_dynamics_ks(x, u, theirs))
    assert same(vc.vehicle_dynamics_st(x, u, ours), vehicle_dynamics_st(x, u, theirs))
    # A group replaced by another object, then that object changed.
    other_theirs, other_ours = parameters_vehicle1(), vc.parameters_vehicle1()
    theirs.tire, ours.tire = other_theirs.tire, other_ours.tire
    assert same(vc.vehicle_dynamics_st(x, u, ours), vehicle_dynamics_st(x, u, theirs))
    other_theirs.tire.p_ky1, other_ours.tire.p_ky1 = -30.0, -30.0
    assert same(vc.vehicle_dynamics_st(x, u, ours), vehicle_dynamics_st(x, u, theirs))
    # A value read by the function set to None after use: the next call says so.
    ours.m = None
    with pytest.raises(vdyn.ParameterError, match=r"vehicle_dynamics_st: parameter `m` is None"):
        vc.vehicle_dynamics_st(x, u, ours)
    ours.m = 1500.0
    assert same(vc.vehicle_dynamics_st(x, u, ours), vehicle_dynamics_st(x, u, theirs))


def test_numpy_inputs_tuples_and_longer_states_are_read_as_the_package_reads_them():
    import numpy as np

    p = parameters_vehicle2()
    x = [1.0, 2.0, 0.05, 12.0, 0.3, 0.1, 0.02]
    u = [0.1, -0.5]
    want = vehicle_dynamics_st(x, u, p)
    assert same(vc.vehicle_dynamics_st(np.array(x), np.array(u), p), want)
    assert same(vc.vehicle_dynamics_st(tuple(x), tuple(u), p), want)
    # ks reads the first five values of a longer state, as the package does.
    assert same(vc.vehicle_dynamics_ks(x, u, p), vehicle_dynamics_ks(x, u, p))
    assert isinstance(vc.vehicle_dynamics_st(x, u, p), list)


def test_bad_inputs_raise_vdyn_errors_not_tracebacks_from_inside():
    p = vc.parameters_vehicle2()
    with pytest.raises(vdyn.ModelError, match=r"`x` has 3 values, expected 7"):
        vc.vehicle_dynamics_st([0.0, 0.0, 0.0], [0.0, 0.0], p)
    empty = vc.VehicleParameters()
    with pytest.raises(vdyn.ParameterError, match=r"parameter `a` is None"):
        vc.vehicle_dynamics_ks([0.0] * 5, [0.0, 0.0], empty)
    theirs = parameters_vehicle2()
    theirs.tire.p_dy1 = None
    with pytest.raises(ValueError, match=r"vehicle_dynamics_st: parameter `tire.p_dy1` is None"):
        vc.vehicle_dynamics_st([0.0] * 7, [0.0, 0.0], theirs)
    with pytest.raises(AttributeError):
        p.no_such_parameter = 1.0
    with pytest.raises(vdyn.ParameterError):
        p.m = "heavy"


# ODE solvers over both implementations: the same right-hand side bit for bit gives the same
# trajectory bit for bit, step-size control included.
SOLVER_CASES = {
    "ks": (2, [0.0, 0.0, 0.0, 15.0, 0.0], [0.05, 0.5]),
    "kst": (4, [0.0, 0.0, 0.0, 8.0, 0.0, 0.0], [0.05, 0.3]),
    "st": (2, [0.0, 0.0, 0.0, 15.0, 0.0, 0.0, 0.0], [0.05, 0.5]),
    "std": (2, None, [0.05, 0.5]),
    "mb": (2, None, [0.05, 0.5]),
}


def solver_initial_state(model, number):
    core = [0.0, 0.0, 0.0, 15.0, 0.0, 0.0, 0.0]
    p = PACKAGE_PARAMETERS[number - 1]()
    if model == "std":
        return init_std(core, p)
    if model == "mb":
        return init_mb(core, p)
    return SOLVER_CASES[model][1]


@pytest.mark.parametrize("model", list(MODELS))
def test_solve_ivp_runs_are_identical(model):
    import numpy as np
    from scipy.integrate import solve_ivp

    number, _, u = SOLVER_CASES[model]
    package_f, vdyn_f = MODELS[model][0], MODELS[model][1]
    theirs, ours = PACKAGE_PARAMETERS[number - 1](), VDYN_PARAMETERS[number - 1]()
    x0 = [float(v) for v in solver_initial_state(model, number)]
    span = (0.0, 1.0 if model != "mb" else 0.3)
    a = solve_ivp(lambda t, x: package_f(x, u, theirs), span, x0, rtol=1e-8, atol=1e-10)
    b = solve_ivp(lambda t, x: vdyn_f(x, u, ours), span, x0, rtol=1e-8, atol=1e-10)
    assert a.success and b.success
    assert np.array_equal(a.t, b.t) and np.array_equal(a.y, b.y)
    assert a.t.size > 5


@pytest.mark.parametrize("model", ["ks", "st", "std"])
def test_odeint_runs_are_identical(model):
    import numpy as np
    from scipy.integrate import odeint

    number, _, u = SOLVER_CASES[model]
    package_f, vdyn_f = MODELS[model][0], MODELS[model][1]
    theirs, ours = PACKAGE_PARAMETERS[number - 1](), VDYN_PARAMETERS[number - 1]()
    x0 = [float(v) for v in solver_initial_state(model, number)]
    t = np.linspace(0.0, 1.0, 51)
    a = odeint(lambda x, t: package_f(x, u, theirs), x0, t, rtol=1e-9, atol=1e-11)
    b = odeint(lambda x, t: vdyn_f(x, u, ours), x0, t, rtol=1e-9, atol=1e-11)
    assert np.array_equal(a, b)


def test_a_parameter_read_that_calls_the_function_again_gives_the_same_numbers():
    # A foreign object whose `m` is a property that itself calls vehicle_dynamics_st: the inner
    # call cannot use the vehicle the outer one is filling, and neither call sees the other's.
    x = [0.0, 0.0, 0.05, 15.0, 0.1, 0.2, 0.01]
    u = [0.1, 1.0]
    inner = parameters_vehicle1()

    class Nested:
        def __init__(self):
            self.__dict__.update({k: v for k, v in vars(parameters_vehicle2()).items() if k != "m"})

        @property
        def m(self):
            self.seen = vc.vehicle_dynamics_st(x, u, inner)
            return 1400.0

    p = Nested()
    want = parameters_vehicle2()
    want.m = 1400.0
    assert same(vc.vehicle_dynamics_st(x, u, p), vehicle_dynamics_st(x, u, want))
    assert same(p.seen, vehicle_dynamics_st(x, u, inner))
    assert same(vc.vehicle_dynamics_st(x, u, inner), vehicle_dynamics_st(x, u, inner))
