"""vdyn: vehicle dynamics in Python, computed by the vdyn library (Rust).

- ``vdyn.commonroad``: a drop-in for the ``commonroad-vehicle-models`` 3.0.2 package (same
  functions, signatures and numbers, bit for bit; faster).
- ``vdyn.Vehicle``: vehicle parameters (presets, TOML files, dicts), SI inside.
- ``vdyn.models()``, ``vdyn.derivative(model, x, u, vehicle)``, ``vdyn.initial_state(...)``:
  the model right-hand sides with numpy arrays out and unit strings (``"60km/h"``) accepted in.
- ``vdyn.simulate(scenario | **keys) -> Run``: vdyn's simulation engine (scenario files or their
  keys as keyword arguments), the run as numpy arrays, a pandas DataFrame or the CLI's run file;
  ``vdyn.Scenario`` holds a scenario (``Scenario.load(path)``, ``Scenario.from_toml(text)``,
  keywords) to run or vary.
- ``vdyn.sweep(plan) -> SweepResult``: ``vdyn sweep`` (grids and Monte Carlo samples of a
  scenario, in parallel, GIL released, Ctrl-C honoured), the summary as numpy arrays.
- ``vdyn.loads``, ``vdyn.limits``, ``vdyn.wheel``, ``vdyn.friction``, ``vdyn.kinematics``,
  ``vdyn.transform``: axle and wheel loads, traction/braking/tipping limits, a rolling body, a
  block on a rough floor or incline, wheel-centre velocities and accelerations and no-side-slip
  constraints, body/earth frame transforms, as ``vdyn.Result`` dicts with the fields of
  ``vdyn loads|limits|wheel|friction|kinematics|transform --json``.
- ``vdyn.Batch(model, vehicle, n)``: many vehicles stepped together (RL environments, MPC
  rollouts), GIL released, threads for large batches.

Conventions: SI units and radians; the CommonRoad models use CommonRoad's earth axes (x east,
y north, yaw counter-clockwise, steering and slip positive to the left); ``rigid6`` uses SAE
J670 body axes (x forward, y right, z down). Errors are ``vdyn.VdynError`` subclasses; those
caused by the input are also ``ValueError``.
"""

from ._errors import (
    ColumnError,
    InputError,
    ModelError,
    ParameterError,
    ScenarioError,
    SimulationError,
    SweepWarning,
    UnitError,
    VdynError,
    VehicleError,
)
from ._result import Result
from ._sweep import SweepResult
from ._vdyn import (
    Batch,
    Run,
    Scenario,
    Vehicle,
    __version__,
    derivative,
    friction,
    initial_state,
    kinematics,
    limits,
    loads,
    models,
    quantity,
    simulate,
    sweep,
    transform,
    wheel,
)

__all__ = [
    "Batch",
    "ColumnError",
    "InputError",
    "ModelError",
    "ParameterError",
    "Result",
    "Run",
    "Scenario",
    "ScenarioError",
    "SimulationError",
    "SweepResult",
    "SweepWarning",
    "UnitError",
    "VdynError",
    "Vehicle",
    "VehicleError",
    "__version__",
    "derivative",
    "friction",
    "initial_state",
    "kinematics",
    "limits",
    "loads",
    "models",
    "quantity",
    "simulate",
    "sweep",
    "transform",
    "wheel",
]
