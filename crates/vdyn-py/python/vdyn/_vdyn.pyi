"""Type stubs of the compiled core `vdyn._vdyn`. Units: SI and radians; the CommonRoad models in
CommonRoad's earth axes (x east, y north, yaw counter-clockwise, steering positive left)."""
from os import PathLike
from typing import Any, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from . import commonroad as commonroad
from ._result import Result
from ._sweep import SweepResult

__version__: str

Quantity = Union[float, str]
"""An SI number, or a string with a unit such as ``"60km/h"``, ``"2deg"``, ``"1.2 t"``."""
VehicleLike = Union["Vehicle", str]
"""A ``Vehicle`` or the name of a preset (``"bmw-320i"``)."""

class Vehicle:
    """Vehicle parameters (SI inside; SAE J670 geometry: x forward, y right, z down; lengths
    along x from the CG). Immutable: ``replace`` returns a changed copy."""

    @staticmethod
    def preset(name: str) -> Vehicle:
        """A built-in preset: ``ford-escort``, ``bmw-320i``, ``vw-vanagon``, ``semi-trailer-truck``
        (CommonRoad vehicles 1-4)."""
    @staticmethod
    def presets() -> list[str]: ...
    @staticmethod
    def from_toml(path: Union[str, PathLike[str]]) -> Vehicle:
        """A vehicle file; errors name the file, line and key."""
    @staticmethod
    def from_dict(data: Mapping[str, Any]) -> Vehicle:
        """The keys of a vehicle file; values SI numbers or strings with units."""
    @staticmethod
    def from_commonroad(p: Any) -> Vehicle:
        """From a CommonRoad parameter object (vdyn's or the package's)."""
    def replace(self, changes: Optional[Mapping[str, Quantity]] = None, **kwargs: Quantity) -> Vehicle:
        """A copy with parameters replaced by key path (``mass``, ``"multibody.sprung_mass"``)."""
    def to_dict(self) -> dict[str, Any]: ...
    def to_toml(self) -> str: ...
    @property
    def name(self) -> str: ...
    @property
    def description(self) -> str: ...
    @property
    def source(self) -> str: ...
    @property
    def mass(self) -> Optional[float]:
        """Total mass [kg] (CommonRoad ``m``)."""
    @property
    def cg_height(self) -> Optional[float]:
        """CG height above ground [m] (CommonRoad ``h_cg``)."""
    @property
    def cg_to_front_axle(self) -> float:
        """CG to front axle [m] (CommonRoad ``a``)."""
    @property
    def cg_to_rear_axle(self) -> float:
        """CG to rear axle [m] (CommonRoad ``b``)."""
    @property
    def wheelbase(self) -> float:
        """cg_to_front_axle + cg_to_rear_axle [m]."""
    @property
    def track_front(self) -> Optional[float]:
        """Front track [m] (CommonRoad ``T_f``)."""
    @property
    def track_rear(self) -> Optional[float]:
        """Rear track [m] (CommonRoad ``T_r``)."""
    @property
    def wheel_radius(self) -> Optional[float]:
        """Effective rolling radius [m] (CommonRoad ``R_w``)."""
    @property
    def yaw_inertia(self) -> Optional[float]:
        """Yaw moment of inertia about the CG [kg·m²] (CommonRoad ``I_z``)."""
    @property
    def body(self) -> dict[str, float]:
        """``length``, ``width`` [m]."""
    @property
    def steering(self) -> dict[str, float]:
        """``min_angle``, ``max_angle`` [rad], ``min_rate``, ``max_rate`` [rad/s]."""
    @property
    def longitudinal(self) -> dict[str, float]:
        """``max_accel`` [m/s²], ``max_speed``, ``min_speed``, ``switch_speed`` [m/s]."""
    @property
    def multibody(self) -> Optional[dict[str, float]]: ...
    @property
    def tire(self) -> Optional[dict[str, float]]:
        """PAC2002 coefficients (dimensionless)."""
    @property
    def trailer(self) -> Optional[dict[str, float]]:
        """``length``, ``width``, ``hitch_length``, ``total_length``, ``wheelbase`` [m]."""

def models() -> list[dict[str, Any]]:
    """Every model: ``name``, ``title``, ``states`` and ``inputs`` (lists of dicts with ``name``,
    ``unit``, ``description``, in model order), ``reference_point``, ``source``."""

def derivative(
    model: str,
    x: Union[Sequence[Quantity], npt.NDArray[np.float64]],
    u: Union[Sequence[Quantity], npt.NDArray[np.float64]],
    vehicle: VehicleLike,
    *,
    arithmetic: str = "fast",
    commonroad: bool = False,
) -> npt.NDArray[np.float64]:
    """f(x, u) in model order (each state's unit per second)."""

def initial_state(
    model: str, core: Union[Sequence[Quantity], npt.NDArray[np.float64]], vehicle: VehicleLike
) -> npt.NDArray[np.float64]:
    """The model's state from CommonRoad's core state [x, y, steer, v, yaw, yaw_rate, slip]."""

def quantity(text: str, dimension: str) -> float:
    """A quantity with a unit in SI: ``quantity("60km/h", "velocity")``."""

class Batch:
    """``n`` vehicles of one model stepped together (RK4 or Euler), GIL released; states
    (n, nx) and inputs (n, nu) float64 in model order, SI."""

    def __init__(
        self,
        model: str,
        vehicle: Union[VehicleLike, Sequence[VehicleLike]],
        n: int,
        *,
        method: str = "rk4",
        arithmetic: str = "fast",
        commonroad: bool = False,
        threads: Optional[int] = None,
    ) -> None: ...
    def reset(self, x0: npt.ArrayLike, mask: Optional[Sequence[bool]] = None) -> None:
        """Set states (n, nx) or one state (nx,) for all; with ``mask`` only those rows."""
    def step(
        self,
        u: npt.ArrayLike,
        dt: Quantity,
        substeps: int = 1,
        out: Optional[npt.NDArray[np.float64]] = None,
    ) -> npt.NDArray[np.float64]:
        """Advance by ``dt`` [s]; returns a new (n, nx) array, or fills and returns ``out``."""
    @property
    def states(self) -> npt.NDArray[np.float64]: ...
    @property
    def done(self) -> npt.NDArray[np.bool_]:
        """Vehicles that left the model's domain since their last reset (frozen)."""
    @property
    def model(self) -> str: ...
    @property
    def state_names(self) -> list[str]: ...
    @property
    def input_names(self) -> list[str]: ...
    def __len__(self) -> int: ...

class Run:
    """A recorded run of ``simulate``, as ``vdyn simulate`` writes it. Columns: ``t`` [s], the
    model's states in model order, its inputs as ``u_<name>``, then ``cg_x``, ``cg_y`` [m],
    ``heading`` [rad], ``speed`` [m/s], ``yaw_rate_out`` [rad/s], ``long_accel``, ``lat_accel``
    [m/s²], ``steer_angle``, ``slip_angle_cg`` [rad] (and ``hitch_angle_out``, tyre loads
    ``fz_*`` [N] or Euler angles where the model has them). CommonRoad's axes: x east, y north,
    yaw counter-clockwise, steering and slip positive to the left."""

    @property
    def t(self) -> npt.NDArray[np.float64]:
        """Time of each row [s], from 0 to the end time."""
    @property
    def states(self) -> npt.NDArray[np.float64]:
        """The model's states, shape (rows, states), model order (``vdyn.models()``), SI."""
    @property
    def columns(self) -> list[str]:
        """The column names, in the run file's order."""
    @property
    def units(self) -> dict[str, str]:
        """Each column's SI unit, by column name."""
    @property
    def summary(self) -> dict[str, Any]:
        """The keys of ``vdyn simulate --summary``: ``model``, ``integrator``, ``arithmetic``,
        ``end_time_s``, ``stop_reason``, ``peak_lat_accel_mps2``, ``peak_lat_accel_g``,
        ``peak_yaw_rate_radps``, ``yaw_rate_gain_per_s``, ``lat_accel_gain_mps2_per_rad``,
        ``final_speed_mps``, ``distance_m``, ``cones_hit``, ``cones_total``,
        ``max_path_error_m``, ``rms_path_error_m``, ``steps``, ``warnings``."""
    @property
    def vehicle(self) -> Vehicle:
        """The vehicle the run used."""
    @property
    def course(self) -> Optional[dict[str, Any]]:
        """The course with its cones' hit flags (``vdyn simulate --course-out``), or ``None``."""
    def __getitem__(self, name: str) -> npt.NDArray[np.float64]:
        """One column by name (``run["speed"]``); ``ColumnError`` (a ``KeyError``) otherwise."""
    def __contains__(self, name: str) -> bool: ...
    def __len__(self) -> int:
        """The number of rows."""
    def to_pandas(self) -> Any:
        """A ``pandas.DataFrame`` with one column per run column; ``ImportError`` without pandas."""
    def to_csv(self, path: Optional[Union[str, PathLike[str]]] = None) -> Optional[str]:
        """Writes ``vdyn simulate -o``'s run file (``# vdyn run 1``, a ``# meta:`` JSON line, the
        CSV) to ``path``; without a path, returns its text."""

class Scenario:
    """A scenario: a scenario file's keys, parsed and checked by vdyn, to run (``simulate``) or
    vary (``sweep``). ``Scenario(source=None, /, **keys)`` takes what ``simulate`` takes (a
    path, a dict of keys or a ``Scenario``, with keyword arguments merged over it; quantities
    as SI numbers or strings with units; ``vehicle`` may be a ``Vehicle``). A relative vehicle
    path is relative to the file's folder (``load``), to ``base`` (``from_toml``), or to the
    working directory (keywords). Raises ``ScenarioError`` naming the file, line and key."""

    def __init__(
        self, source: Optional[ScenarioLike] = None, /, **keys: Any
    ) -> None: ...
    @staticmethod
    def load(path: Union[str, PathLike[str]]) -> Scenario:
        """Reads and checks a scenario file (see examples/scenarios/)."""
    @staticmethod
    def from_toml(text: str, base: Optional[Union[str, PathLike[str]]] = None) -> Scenario:
        """Parses a scenario file's text; errors name it ``scenario text`` with line and column;
        a relative vehicle path is relative to ``base`` (a folder), else the working directory."""
    def replace(self, **keys: Any) -> Scenario:
        """A new scenario with ``keys`` merged over this one's (tables key by key)."""
    @property
    def model(self) -> str:
        """The model's name (``"st"``)."""
    @property
    def vehicle(self) -> Vehicle:
        """The vehicle given, or the preset or vehicle file the scenario names, loaded."""
    @property
    def description(self) -> str:
        """The scenario's free-text description (``""`` when it has none)."""
    @property
    def origin(self) -> str:
        """What errors name the scenario by: its file, ``scenario text`` or the keywords."""
    def to_dict(self) -> dict[str, Any]:
        """The keys as written (numbers in SI, strings with units)."""
    def to_toml(self) -> str:
        """The keys as scenario-file TOML (``Scenario.from_toml`` reads it back)."""

ScenarioLike = Union[str, PathLike[str], Mapping[str, Any], Scenario]

def simulate(scenario: Optional[ScenarioLike] = None, /, **keys: Any) -> Run:
    """Runs a scenario with vdyn's simulation engine: a ``Scenario``, a scenario file (see
    examples/scenarios/), or a dict of its keys, or its keys as keyword arguments (``vehicle``,
    ``model``, ``duration``, ``initial``, ``steering``, ``longitudinal``, ``integrator``,
    ``record``, ``stop``, ``driver``, ``course``, ``inputs``; tables as dicts), merged over the
    scenario's. Quantities are SI numbers or strings with units (``"60km/h"``). ``vehicle`` may be
    a ``Vehicle``. The same run as ``vdyn simulate`` bit for bit. Raises ``ScenarioError`` naming
    a bad key, ``VehicleError``, ``ModelError``, ``SimulationError`` (``partial``: the run up to a
    numerical fault)."""

def sweep(
    plan: Union[str, PathLike[str], Mapping[str, Any]], *, threads: Optional[int] = None
) -> SweepResult:
    """Runs a sweep as ``vdyn sweep`` does: ``plan`` is a sweep file (see examples/sweeps/), its
    TOML text, or a dict of its keys (``scenario``: a path, or here a ``Scenario`` or a dict of
    scenario keys; ``runs``; ``sample``: ``"grid"``, ``"uniform"`` or ``"normal"``; ``seed``;
    ``vary``: a list of ``{"name": "init.v", "lo": "60 km/h", "hi": "120 km/h"}`` or of
    ``"init.v=60km/h..120km/h"`` as for ``vdyn sweep --vary``). ``threads``:
    worker threads (None: all cores). Returns the summary as numpy arrays by column
    (``SweepResult``; ``units`` gives the SI units; ``to_csv()`` is the CLI's CSV byte for byte).
    Failed runs keep their rows (``error: ...`` status, NaN values) and are counted in ``failed``
    and a ``SweepWarning``. The GIL is released while it runs; Ctrl-C raises
    ``KeyboardInterrupt`` once the runs under way finish. Raises ``ScenarioError`` naming a bad
    key or variation, ``InputError`` for a bad ``plan`` or ``threads``."""

def loads(
    vehicle: Optional[VehicleLike] = None,
    *,
    mass: Optional[Quantity] = None,
    cg_height: Optional[Quantity] = None,
    cg_to_front_axle: Optional[Quantity] = None,
    cg_to_rear_axle: Optional[Quantity] = None,
    grade: Optional[Quantity] = None,
    small_angle: bool = False,
    ax: Optional[Quantity] = None,
    ay: Optional[Quantity] = None,
    drag: Optional[Quantity] = None,
    drag_height: Optional[Quantity] = None,
    hitch_x: Optional[Quantity] = None,
    hitch_z: Optional[Quantity] = None,
    hitch_height: Optional[Quantity] = None,
    hitch_behind_rear: Optional[Quantity] = None,
    wheels: Optional[Sequence[Sequence[Quantity]]] = None,
    gravity: Optional[Quantity] = None,
) -> Result:
    """Axle loads (Gillespie eq. 2-3, 2-4), as ``vdyn loads --json``: ``front_axle_n``,
    ``rear_axle_n``, ``static_front_axle_n`` (W c/L), ``static_rear_axle_n`` (W b/L),
    ``load_transfer_to_front_n``, ``load_transfer_to_rear_n``, ``front_fraction``,
    ``tractive_force_n`` (+ driving), ``weight_n``, ``lift_off``. ``mass`` [kg], ``cg_height``
    h, ``cg_to_front_axle`` b (front axle to CG), ``cg_to_rear_axle`` c [m] replace the
    vehicle's. ``grade`` θ uphill positive (``"6%"`` rise/run, ``"3deg"``; numbers in rad);
    ``ax`` [m/s², ``"-0.5g"``] forward positive; ``drag`` D_A [N] rearward at ``drag_height``;
    ``hitch_x`` R_hx [N] rearward at ``hitch_height``; ``hitch_z`` R_hz [N] downward,
    ``hitch_behind_rear`` d_h behind the rear axle. With ``wheels=[(x, y), ...]`` (≥ 3 contacts
    from the CG [m], SAE: x forward, y right) the 3-D loads on the ``grade`` with ``ax``, a
    lateral acceleration ``ay`` [m/s², ``"0.4g"``] (+ right) and ``drag`` (no hitch loads):
    ``wheel_loads_n``, ``statically_determinate``, ``law``, ``lift_off`` (0-based indices),
    ``tips``, ``resultant_x_m``, ``resultant_y_m``, ``tip_accel_g``, ``tip_lateral_accel_g``,
    ``tip_grade_deg``, ``tractive_force_n``, ``lateral_force_n``, ``weight_n``."""

def limits(
    vehicle: Optional[VehicleLike] = None,
    *,
    mu: Quantity,
    mass: Optional[Quantity] = None,
    cg_height: Optional[Quantity] = None,
    cg_to_front_axle: Optional[Quantity] = None,
    cg_to_rear_axle: Optional[Quantity] = None,
    grade: Optional[Quantity] = None,
    small_angle: bool = False,
    drag: Optional[Quantity] = None,
    drag_height: Optional[Quantity] = None,
    hitch_x: Optional[Quantity] = None,
    hitch_z: Optional[Quantity] = None,
    hitch_height: Optional[Quantity] = None,
    hitch_behind_rear: Optional[Quantity] = None,
    rolling_resistance: Optional[Quantity] = None,
    speed: Optional[Quantity] = None,
    gravity: Optional[Quantity] = None,
) -> Result:
    """Friction and tipping limits (Gillespie §2), as ``vdyn limits --json``, in g:
    ``max_accel_rwd_g``, ``max_accel_fwd_g``, ``max_accel_awd_g`` (forward),
    ``max_decel_front_brakes_g``, ``max_decel_rear_brakes_g``, ``max_decel_all_brakes_g``
    (rearward), ``tip_decel_g`` (rear axle unloads, b/h on level ground), ``tip_accel_g``
    (front axle unloads, c/h), ``tips_at_rest``, and ``at_limits`` (``value_g``,
    ``accel_mps2``, ``front_axle_n``, ``rear_axle_n``, ``limited_by``: ``traction`` or
    ``tipping``). ``grade`` uphill positive, the vehicle facing up the slope. ``drag`` D_A [N]
    (+ rearward) at ``drag_height``, hitch loads as for ``loads``, ``rolling_resistance`` f_r on
    the free-rolling axles, or ``speed`` V [m/s, ``"120 km/h"``] for the vehicle's [road_load]
    drag ½ ρ C_D A V² and f_r at V; with any of them ``external_loads`` holds the values used."""

def wheel(
    *,
    radius: Quantity,
    mass: Optional[Quantity] = None,
    weight: Optional[Quantity] = None,
    shape: Optional[str] = None,
    inertia: Optional[Quantity] = None,
    gyration_radius: Optional[Quantity] = None,
    incline: Optional[Quantity] = None,
    force: Optional[Quantity] = None,
    force_height: Optional[Quantity] = None,
    torque: Optional[Quantity] = None,
    mu_s: Optional[Quantity] = None,
    mu_k: Optional[Quantity] = None,
    rolling_resistance_length: Optional[Quantity] = None,
    time: Optional[Quantity] = None,
    gravity: Optional[Quantity] = None,
) -> Result:
    """A wheel or rolling body, as ``vdyn wheel --json``. Axes: +x along the surface and down
    the slope, spin positive in the rolling sense. ``mass`` [kg] or ``weight`` [N], ``radius`` R
    [m]; J from ``shape`` (``disk`` default, ``ring``, ``sphere``, ``shell``), ``inertia``
    [kg·m²] or ``gyration_radius`` [m]; ``incline`` α; ``force`` P [N] along the surface, signed
    (+ down the slope, − pulls up it), at ``force_height`` H above the contact (default R);
    ``torque`` [N·m] (+ in the rolling sense, − braking); ``mu_s``, ``mu_k``;
    ``rolling_resistance_length`` a [m] (< R); ``time`` [s, default 1]. Fields:
    ``rolls_without_slip``, ``accel_mps2``, ``angular_accel_radps2``, ``r_angular_accel_mps2``,
    ``friction_n``, ``normal_n``, ``required_mu``, ``min_incline_no_slip_deg`` and
    ``max_incline_no_slip_deg`` (the band of inclines that roll without slip), ``x_m``,
    ``r_theta_m``, ``time_s``, ``rolling_friction_n``, ``rolling_resistance_force_n``,
    ``rolling_resistance_torque_nm``, ``warnings`` (the library's; the CLI adds a SLIP line)."""

def friction(
    *,
    pull: Quantity,
    mu_s: Quantity,
    weight: Optional[Quantity] = None,
    mass: Optional[Quantity] = None,
    mu_k: Optional[Quantity] = None,
    pull_angle: Optional[Quantity] = None,
    incline: Optional[Quantity] = None,
    gravity: Optional[Quantity] = None,
) -> Result:
    """A block pulled on a rough floor or incline (Coulomb friction), as ``vdyn friction
    --json``. +x along the floor, up the slope on an ``incline`` θ in [0°, 90°); ``pull`` P [N]
    signed along x, tilted by ``pull_angle`` φ away from the floor; ``weight`` [N] or ``mass``
    [kg]; ``mu_s``, ``mu_k`` (default μs). N = W cos θ − |P| sin φ, T = P cos φ − W sin θ.
    Fields: ``state`` (``static``, ``impending``, ``sliding``, ``lifts_off``), ``direction``,
    ``friction_n``, ``normal_n``, ``accel_mps2``, ``max_static_friction_n`` (``None`` when the
    block lifts off), ``drive_n``, ``lift_off_pull_n``."""

def transform(
    vector: Optional[Sequence[Quantity]] = None,
    *,
    rates: Optional[Sequence[Quantity]] = None,
    yaw: Optional[Quantity] = None,
    pitch: Optional[Quantity] = None,
    roll: Optional[Quantity] = None,
    from_: str = "body",
    to: str = "earth",
    convention: str = "sae",
) -> Result:
    """``vector`` from ``from_`` axes to ``to`` axes (``"body"``, ``"earth"``), or with ``rates``
    (body p, q, r [rad/s]) the Euler angle rates; as ``vdyn transform --json``. ZYX Euler
    angles (yaw, then pitch about the new y, then roll about the newest x); body→earth is
    Rz(yaw)·Ry(pitch)·Rx(roll). ``convention``: ``"sae"`` (J670: x forward, y right, z down) or
    ``"iso"`` (8855: x forward, y left, z up). Components: SI numbers or strings with units of
    one dimension; SI out. Fields: ``vector``, ``unit``, ``from``, ``to``, ``convention``; with
    ``rates``: ``euler_rates``, ``roll_rate_radps``, ``pitch_rate_radps``, ``yaw_rate_radps``,
    ``convention``. Gimbal lock (pitch ±90°) is an ``InputError``."""

def kinematics(
    vehicle: Optional[VehicleLike] = None,
    *,
    cg_to_front_axle: Optional[Quantity] = None,
    cg_to_rear_axle: Optional[Quantity] = None,
    track: Optional[Union[Quantity, Sequence[Quantity]]] = None,
    steer: Optional[Union[Quantity, Sequence[Quantity]]] = None,
    rear_steer: Optional[Union[Quantity, Sequence[Quantity]]] = None,
    yaw_rate: Optional[Quantity] = None,
    velocity: Optional[Sequence[Quantity]] = None,
    velocity_frame: str = "body",
    heading: Optional[Quantity] = None,
    convention: str = "sae",
    trailer_length: Optional[Union[Quantity, Sequence[Quantity]]] = None,
    hitch_behind_cg: Optional[Union[Quantity, Sequence[Quantity]]] = None,
    trailer_track: Optional[Union[Quantity, Sequence[Quantity]]] = None,
    hitch_angle: Optional[Union[Quantity, Sequence[Quantity]]] = None,
    hitch_angle_rate: Optional[Union[Quantity, Sequence[Quantity]]] = None,
    accel: Optional[Sequence[Quantity]] = None,
    yaw_accel: Optional[Quantity] = None,
) -> Result:
    """Wheel-centre velocities, slip angles and no-side-slip constraints (v_P = v_O + Ω × R), and
    trailers on a hitch, as ``vdyn kinematics --json``. ``convention="sae"`` (x forward, y right;
    yaw rate, heading, steer, hitch and slip angles clockwise seen from above) or ``"iso"`` (y
    left; counter-clockwise). ``track`` [m] one or (front, rear); ``steer``/``rear_steer`` one or
    (left, right); ``yaw_rate`` [rad/s]; ``velocity`` (v_x, v_y) [m/s] in ``velocity_frame``
    axes (``"earth"`` needs ``heading``); trailer options one value or one per trailer (a
    chain; default the vehicle's trailer). Fields: ``vehicle``, ``convention``,
    ``velocity_frame``, ``cg_to_front_axle_m``, ``cg_to_rear_axle_m``, ``track_front_m``,
    ``track_rear_m``, ``cg_velocity_body_mps``, ``yaw_rate_radps``, ``wheels`` (``name``,
    ``position_m``, ``steer_deg``, ``velocity_body``, ``velocity_wheel_mps``,
    ``lateral_velocity``, ``slip_angle_deg``, ``constraint_holds``), ``trailers``,
    ``constraints`` (``equation``, ``linear_form``, ``residual_mps``), ``warnings``; with a
    heading ``cg_velocity_earth_mps``, ``heading_deg``; with a trailer
    ``hitch_angle_rate_no_slip``. With ``accel`` (a_x, a_y) of the CG in body axes [m/s²,
    ``"0.3g"``] and/or ``yaw_accel`` ṙ [rad/s²], each wheel's ``acceleration_body_mps2`` (and
    ``acceleration_earth_mps2`` with a heading), A_p = A_o + ω̇ × r + ω × (ω × r)."""
