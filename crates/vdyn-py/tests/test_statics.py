"""vdyn.loads and vdyn.limits. Oracles: closed forms evaluated here (Gillespie eq. 2-3/2-4, the
static split W c/L, the tipping and friction limits of Gillespie §2) and the command-line tool's
`--json` output for the same inputs, field by field."""
import json
import math

import pytest

import vdyn

G = vdyn.quantity("1g", "acceleration")  # the standard gravity vdyn uses (9.81 m/s²)


def cli_json(run_cli, *args):
    out = json.loads(run_cli(*args, "--json"))
    out.pop("warnings")  # the tool's words about the result; the fields are the result
    return out


def test_static_axle_loads_are_w_c_over_l():
    v = vdyn.Vehicle.preset("bmw-320i")
    r = vdyn.loads(v)
    w = v.mass * G
    b, c = v.cg_to_front_axle, v.cg_to_rear_axle
    assert r.weight_n == pytest.approx(w, rel=1e-15)
    assert r.front_axle_n == pytest.approx(w * c / (b + c), rel=1e-12)
    assert r.rear_axle_n == pytest.approx(w * b / (b + c), rel=1e-12)
    assert r.static_front_axle_n == pytest.approx(w * c / (b + c), rel=1e-15)
    assert r["front_fraction"] == pytest.approx(c / (b + c), rel=1e-12)
    assert r.lift_off == [] and abs(r.tractive_force_n) < 1e-9 * w


def test_braking_on_a_grade_matches_gillespie_2_3_and_2_4():
    # Custom vehicle by its quantities, with units: 1500 kg, b = 1.2 m, c = 1.5 m, h = 0.55 m,
    # braking at 0.5 g up a 6 % grade.
    m, b, c, h = 1500.0, 1.2, 1.5, 0.55
    theta, ax = math.atan(0.06), -0.5 * G
    r = vdyn.loads(mass="1.5 t", cg_to_front_axle=b, cg_to_rear_axle="150 cm", cg_height=h, grade="6%", ax="-0.5g")
    w, l = m * G, b + c
    wf = (w * c * math.cos(theta) - m * ax * h - w * h * math.sin(theta)) / l
    wr = (w * b * math.cos(theta) + m * ax * h + w * h * math.sin(theta)) / l
    assert r.front_axle_n == pytest.approx(wf, rel=1e-12)
    assert r.rear_axle_n == pytest.approx(wr, rel=1e-12)
    assert r.tractive_force_n == pytest.approx(m * ax + w * math.sin(theta), rel=1e-12)
    small = vdyn.loads(mass=m, cg_to_front_axle=b, cg_to_rear_axle=c, cg_height=h, grade=0.06, small_angle=True)
    assert small.front_axle_n == pytest.approx((w * c - w * h * 0.06) / l, rel=1e-12)


def test_three_wheel_loads_are_statically_determinate():
    # Front wheel 1 m ahead of the CG, rear pair 0.5 m behind: moments give N_f = W/3 each way.
    r = vdyn.loads(mass="300 kg", wheels=[(1, 0), ("-50 cm", 0.6), (-0.5, -0.6)])
    w = 300 * G
    assert r.statically_determinate is True
    assert r.wheel_loads_n == pytest.approx([w / 3, w / 3, w / 3], rel=1e-12)
    assert vdyn.loads(mass=300, wheels=[(-1, 0), (-0.5, 0.6), (-0.5, -0.6)]).lift_off == [0]


def test_three_wheeler_cornering_and_its_tipping_point():
    # The same three-wheeler, CG 0.5 m high, turning right at a_y: moments about the x axis in the
    # contact plane give N_RR − N_RL = −m a_y h / d (d = 0.6 m, the rear half-track) and the front
    # load is unchanged. The body tips when the resultant Y = −a_y h/g leaves the triangle: its
    # left edge from (1, 0) to (−0.5, −0.6) is at Y = −0.6 (1 − X) / 1.5 = −0.4 m at X = 0, so at
    # a_y = 0.4/0.5 g = 0.8 g.
    w, h, d = 300 * G, 0.5, 0.6
    wheels = [(1, 0), (-0.5, 0.6), (-0.5, -0.6)]
    r = vdyn.loads(mass=300, cg_height=h, ay="0.3g", wheels=wheels)
    front, right, left = r.wheel_loads_n
    assert front == pytest.approx(w / 3, rel=1e-12)
    assert right - left == pytest.approx(-300 * 0.3 * G * h / d, rel=1e-12)
    assert r.resultant_y_m == pytest.approx(-0.3 * h, rel=1e-12)
    tipped = vdyn.loads(mass=300, cg_height=h, ay="0.9g", wheels=wheels)
    assert tipped.tips is True and tipped.wheel_loads_n == [None, None, None]
    assert tipped.tip_lateral_accel_g == pytest.approx(0.8, rel=1e-9)


@pytest.mark.parametrize(
    "kwargs, flags",
    [
        (dict(vehicle="bmw-320i"), ["--vehicle", "bmw-320i"]),
        (dict(vehicle="bmw-320i", ax="-0.5g", grade="6%"), ["--vehicle", "bmw-320i", "--ax", "-0.5g", "--grade", "6%"]),
        (
            dict(vehicle="vw-vanagon", drag="800 N", drag_height="0.9 m", hitch_x=2000, hitch_z=500,
                 hitch_height=0.5, hitch_behind_rear=1.0),
            ["--vehicle", "vw-vanagon", "--drag", "800N", "--drag-height", "0.9m", "--hitch-x", "2000",
             "--hitch-z", "500", "--hitch-height", "0.5", "--hitch-behind-rear", "1.0"],
        ),
        (dict(vehicle="bmw-320i", ax="1.2g"), ["--vehicle", "bmw-320i", "--ax", "1.2g"]),
        (
            dict(vehicle="bmw-320i", ax="-0.3g", gravity="1.62 m/s^2"),
            ["--vehicle", "bmw-320i", "--ax", "-0.3g", "--gravity", "1.62m/s^2"],
        ),
        (
            dict(mass=300, wheels=[(1, 0.1), (-0.5, 0.6), (-0.5, -0.6), (0.2, 0.0)]),
            ["--mass", "300", "--wheel", "1,0.1", "--wheel", "-0.5,0.6", "--wheel", "-0.5,-0.6", "--wheel", "0.2,0"],
        ),
        (
            dict(mass=300, cg_height="40 cm", ax="-0.4g", ay="0.5g", grade="4%", drag=200, drag_height=0.7,
                 wheels=[(1, 0.1), (-0.5, 0.6), (-0.5, -0.6), (0.2, 0.0)]),
            ["--mass", "300", "--cg-height", "40cm", "--ax", "-0.4g", "--ay", "0.5g", "--grade", "4%", "--drag", "200",
             "--drag-height", "0.7", "--wheel", "1,0.1", "--wheel", "-0.5,0.6", "--wheel", "-0.5,-0.6", "--wheel", "0.2,0"],
        ),
        (
            dict(mass=300, cg_height=0.5, ay="1.5g", wheels=[(1, 0), (-0.5, 0.6), (-0.5, -0.6)]),
            ["--mass", "300", "--cg-height", "0.5", "--ay", "1.5g", "--wheel", "1,0", "--wheel", "-0.5,0.6",
             "--wheel", "-0.5,-0.6"],
        ),
    ],
)
def test_loads_fields_are_the_cli_json(kwargs, flags, run_cli):
    assert vdyn.loads(**kwargs) == cli_json(run_cli, "loads", *flags)


def test_limits_match_gillespie_closed_forms():
    v = vdyn.Vehicle.preset("bmw-320i")
    m, b, c, h = v.mass, v.cg_to_front_axle, v.cg_to_rear_axle, v.cg_height
    l, mu = b + c, 0.9
    r = vdyn.limits(v, mu=mu)
    assert r.max_accel_rwd_g == pytest.approx(mu * b / (l - mu * h), rel=1e-12)
    assert r.max_accel_fwd_g == pytest.approx(mu * c / (l + mu * h), rel=1e-12)
    assert r.max_accel_awd_g == pytest.approx(mu, rel=1e-12)
    assert r.max_decel_front_brakes_g == pytest.approx(mu * c / (l - mu * h), rel=1e-12)
    assert r.max_decel_rear_brakes_g == pytest.approx(mu * b / (l + mu * h), rel=1e-12)
    # Tipping forward: the rear axle unloads at d/g = b/h; backward at a/g = c/h.
    assert r.tip_decel_g == pytest.approx(b / h, rel=1e-12)
    assert r.tip_accel_g == pytest.approx(c / h, rel=1e-12)
    assert r.at_limits.tip_decel.rear_axle_n == pytest.approx(0.0, abs=1e-9 * m * G)
    assert r.at_limits.max_accel_awd.limited_by == "traction" and r.tips_at_rest is False
    # A high CG and high friction: the front-brake limit is the tipping point.
    tall = vdyn.limits(mass=1000, cg_to_front_axle=1.0, cg_to_rear_axle=1.0, cg_height=1.5, mu=1.2)
    assert tall.at_limits.max_decel_front_brakes.limited_by == "tipping"
    assert tall.max_decel_front_brakes_g == pytest.approx(1.0 / 1.5, rel=1e-12)
    theta = math.radians(10)
    up = vdyn.limits(v, mu=mu, grade="10deg")
    assert up.tip_decel_g == pytest.approx((b * math.cos(theta) + h * math.sin(theta)) / h, rel=1e-12)


def test_limits_with_drag_and_rolling_resistance_match_the_closed_forms():
    # Level ground, drag D at h_a, f_r on the free axle. Moments about the rear contact:
    # W_f L = W c − M a h − D h_a = K − M a h. RWD at μ: M a = μ (W − W_f) − f_r W_f − D, so
    # M a [1 − (μ + f_r) h/L] = μ W − (μ + f_r) K/L − D. All brakes: M a = −μ W − D.
    m, b, c, h, mu, d, ha, fr = 1200.0, 1.1, 1.4, 0.5, 0.8, 500.0, 0.6, 0.015
    w, l = m * G, b + c
    r = vdyn.limits(mass=m, cg_to_front_axle=b, cg_to_rear_axle=c, cg_height=h, mu=mu, drag=d, drag_height=ha,
                    rolling_resistance=fr)
    k = w * c - d * ha
    rwd = (mu * w - (mu + fr) * k / l - d) / (m * (1 - (mu + fr) * h / l))
    assert r.at_limits.max_accel_rwd.accel_mps2 == pytest.approx(rwd, rel=1e-12)
    assert r.max_decel_all_brakes_g == pytest.approx(mu + d / w, rel=1e-12)
    assert r.external_loads.drag == d and r.external_loads.rolling_resistance == fr
    assert "external_loads" not in vdyn.limits(mass=m, cg_to_front_axle=b, cg_to_rear_axle=c, cg_height=h, mu=mu)
    with pytest.raises(vdyn.InputError, match=r"^drag_height: required"):
        vdyn.limits("bmw-320i", mu=0.9, drag=100)
    with pytest.raises(vdyn.InputError, match=r"^speed: give speed="):
        vdyn.limits("mazda-mx5-nd", mu=0.9, drag=100, speed=30)
    with pytest.raises(vdyn.InputError, match=r"^speed: vehicle `bmw-320i` has no \[road_load\]"):
        vdyn.limits("bmw-320i", mu=0.9, speed=30)


@pytest.mark.parametrize(
    "kwargs, flags",
    [
        (dict(vehicle="bmw-320i", mu=0.9), ["--vehicle", "bmw-320i", "--mu", "0.9"]),
        (dict(vehicle="vw-vanagon", mu=0.7, grade="-8%"), ["--vehicle", "vw-vanagon", "--mu", "0.7", "--grade", "-8%"]),
        (
            dict(mass="1 t", cg_to_front_axle=1, cg_to_rear_axle=1, cg_height="150 cm", mu=1.2, grade=0.1, small_angle=True),
            ["--mass", "1t", "--cg-to-front", "1", "--cg-to-rear", "1", "--cg-height", "150cm", "--mu", "1.2",
             "--grade", "0.1", "--small-angle"],
        ),
        (
            dict(vehicle="vw-vanagon", mu=0.8, drag="600 N", drag_height=1.0, hitch_x=1500, hitch_z=400,
                 hitch_height=0.5, hitch_behind_rear="90 cm", rolling_resistance=0.012),
            ["--vehicle", "vw-vanagon", "--mu", "0.8", "--drag", "600N", "--drag-height", "1.0", "--hitch-x", "1500",
             "--hitch-z", "400", "--hitch-height", "0.5", "--hitch-behind-rear", "90cm", "--rolling-resistance",
             "0.012"],
        ),
        (
            dict(vehicle="mazda-mx5-nd", mu=0.9, speed="120 km/h", drag_height="50 cm"),
            ["--vehicle", "mazda-mx5-nd", "--mu", "0.9", "--speed", "120km/h", "--drag-height", "50cm"],
        ),
    ],
)
def test_limits_fields_are_the_cli_json(kwargs, flags, run_cli):
    assert vdyn.limits(**kwargs) == cli_json(run_cli, "limits", *flags)


def test_statics_errors_name_the_argument_and_the_value():
    with pytest.raises(vdyn.InputError, match=r"^mu: -0.1 must be ≥ 0$"):
        vdyn.limits("bmw-320i", mu=-0.1)
    with pytest.raises(vdyn.InputError, match=r"^grade: .* is outside -90 deg..90 deg"):
        vdyn.loads("bmw-320i", grade="95deg")
    with pytest.raises(vdyn.UnitError, match=r"^ax: .*`kg` is a mass"):
        vdyn.loads("bmw-320i", ax="3 kg")
    with pytest.raises(vdyn.InputError, match=r"^cg_height: vehicle `custom` has none"):
        vdyn.loads(mass=1000, cg_to_front_axle=1, cg_to_rear_axle=1.5, ax=1)
    with pytest.raises(vdyn.InputError, match=r"^drag_height: required"):
        vdyn.loads("bmw-320i", drag=100)
    with pytest.raises(vdyn.InputError, match=r"^wheels: give three or more wheel positions \(got 2\)"):
        vdyn.loads(mass=300, wheels=[(1, 0), (-1, 0)])
    with pytest.raises(vdyn.InputError, match=r"^hitch_x: hitch loads do not apply with wheels="):
        vdyn.loads(mass=300, wheels=[(1, 0), (-1, 0.5), (-1, -0.5)], hitch_x=1)
    with pytest.raises(vdyn.InputError, match=r"^cg_height: give cg_height="):
        vdyn.loads(mass=300, wheels=[(1, 0), (-1, 0.5), (-1, -0.5)], ay="0.2g")
    with pytest.raises(vdyn.InputError, match=r"^ay: a lateral acceleration needs the track"):
        vdyn.loads("bmw-320i", ay="0.2g")
    with pytest.raises(vdyn.InputError, match=r"^vehicle: the CG position is not fixed"):
        vdyn.loads(mass=1000)
    with pytest.raises(vdyn.InputError, match=r"^mass: -5 must be positive"):
        vdyn.loads("bmw-320i", mass=-5)
    with pytest.raises(vdyn.VehicleError, match="unknown vehicle preset `bmw-330i`"):
        vdyn.limits("bmw-330i", mu=1)
    with pytest.raises(AttributeError, match="has no field `front_axle`"):
        vdyn.loads("bmw-320i").front_axle


def test_wheel_rolling_and_sliding_down_an_incline_match_the_closed_forms():
    alpha = math.radians(30)
    # A disk (J = m R²/2) rolls without slip: a = g sin α / (1 + 1/2), it needs μ = tan α / 3.
    r = vdyn.wheel(mass="10 kg", radius="30 cm", incline="30deg")
    assert r.rolls_without_slip is True
    assert r.accel_mps2 == pytest.approx(2 / 3 * G * math.sin(alpha), rel=1e-12)
    assert r.r_angular_accel_mps2 == pytest.approx(r.accel_mps2, rel=1e-12)
    assert r.required_mu == pytest.approx(math.tan(alpha) / 3, rel=1e-12)
    assert r.x_m == pytest.approx(r.accel_mps2 / 2, rel=1e-12) and r.time_s == 1.0
    # Below tan α / 3 it slides: a = g (sin α − μk cos α), friction −μk N up the slope.
    s = vdyn.wheel(mass=10, radius=0.3, incline="30deg", mu_s=0.1, time="2 s")
    assert s.rolls_without_slip is False
    assert s.accel_mps2 == pytest.approx(G * (math.sin(alpha) - 0.1 * math.cos(alpha)), rel=1e-12)
    assert s.friction_n == pytest.approx(-0.1 * 10 * G * math.cos(alpha), rel=1e-12)
    assert s.max_incline_no_slip_deg == pytest.approx(math.degrees(math.atan(0.3)), rel=1e-12)
    assert s.x_m == pytest.approx(s.accel_mps2 * 2.0, rel=1e-12)
    # A ring (J = m R²): a = g sin α / 2; a given inertia is used as it is.
    ring = vdyn.wheel(mass=2, radius=0.5, shape="ring", incline=alpha)
    assert ring.accel_mps2 == pytest.approx(G * math.sin(alpha) / 2, rel=1e-12)
    same = vdyn.wheel(mass=2, radius=0.5, inertia="0.5 kg*m^2", incline=alpha)
    assert same.accel_mps2 == pytest.approx(ring.accel_mps2, rel=1e-12)


@pytest.mark.parametrize(
    "kwargs, flags",
    [
        (dict(mass=10, radius=0.3, incline="30deg", mu_s=0.1), ["--mass", "10", "--radius", "0.3", "--incline", "30deg", "--mu-s", "0.1"]),
        (
            dict(weight="200 N", radius="0.4 m", shape="sphere", force=50, force_height=0.8, mu_s=0.6, mu_k=0.4, time="3 s"),
            ["--weight", "200N", "--radius", "0.4m", "--shape", "sphere", "--force", "50", "--force-height", "0.8",
             "--mu-s", "0.6", "--mu-k", "0.4", "--time", "3s"],
        ),
        (
            dict(mass=1200, radius=0.3, gyration_radius=0.25, torque="300 N*m", rolling_resistance_length="40 mm"),
            ["--mass", "1200", "--radius", "0.3", "--gyration-radius", "0.25", "--torque", "300N*m",
             "--rolling-resistance-length", "40mm"],
        ),
        # Pulled up the slope (a negative pull: +x is down it) and a driven disc's no-slip band.
        (
            dict(mass=20, radius=0.3, incline="10deg", force=-60, force_height=0.6, mu_s=0.5, mu_k=0.4),
            ["--mass", "20", "--radius", "0.3", "--incline", "10deg", "--force=-60", "--force-height", "0.6",
             "--mu-s", "0.5", "--mu-k", "0.4"],
        ),
        (
            dict(mass=20, radius=0.3, torque="-25 N*m", incline="5deg", mu_s=0.5),
            ["--mass", "20", "--radius", "0.3", "--torque=-25N*m", "--incline", "5deg", "--mu-s", "0.5"],
        ),
    ],
)
def test_wheel_fields_are_the_cli_json(kwargs, flags, run_cli):
    cli = json.loads(run_cli("wheel", *flags, "--json"))
    r = vdyn.wheel(**kwargs)
    cli_warnings = cli.pop("warnings")
    warnings = r.pop("warnings")
    assert r == cli
    assert cli_warnings[: len(warnings)] == warnings, "the library's warnings, then the tool's own words"


def test_driven_disc_no_slip_band_is_the_closed_form():
    # A uniform disc (κ = 1/3) with a braking torque T = −25 N·m: F₀ = 2T/(3R), and rolling holds
    # while |F₀ − κ W sin α| ≤ μs W cos α. With ρ = W √(κ² + μs²), φ = atan(μs/κ):
    # α_max = φ + asin(F₀/ρ), α_min = max(0, asin(F₀/ρ) − φ).
    m, r, t, mu = 20.0, 0.3, -25.0, 0.5
    w, kappa = m * G, 1 / 3
    f0 = 2 * t / (3 * r)
    rho, phi = w * math.hypot(kappa, mu), math.atan(mu / kappa)
    s = vdyn.wheel(mass=m, radius=r, torque=t, mu_s=mu)
    assert s.max_incline_no_slip_deg == pytest.approx(math.degrees(phi + math.asin(f0 / rho)), rel=1e-9)
    assert s.min_incline_no_slip_deg == pytest.approx(max(0.0, math.degrees(math.asin(f0 / rho) - phi)), abs=1e-9)


def test_friction_matches_the_closed_forms_and_the_cli(run_cli):
    # 100 N block up a 10° incline, pulled up the slope by 80 N at 20° above it, μs = 0.4, μk = 0.3:
    # N = W cos θ − P sin φ, T = P cos φ − W sin θ > μs N, so it slides up with a = (T − μk N)/m.
    w, p, th, ph, mus, muk = 100.0, 80.0, math.radians(10), math.radians(20), 0.4, 0.3
    r = vdyn.friction(weight=w, pull=p, pull_angle="20deg", incline="10deg", mu_s=mus, mu_k=muk)
    n = w * math.cos(th) - p * math.sin(ph)
    t = p * math.cos(ph) - w * math.sin(th)
    assert r.normal_n == pytest.approx(n, rel=1e-12) and r.drive_n == pytest.approx(t, rel=1e-12)
    assert r.state == "sliding" and r.direction == "up_slope"
    assert r.accel_mps2 == pytest.approx((t - muk * n) / (w / G), rel=1e-12)
    cli = cli_json(run_cli, "friction", "--weight", "100N", "--pull", "80N", "--pull-angle", "20deg",
                   "--incline", "10deg", "--mu-s", "0.4", "--mu-k", "0.3")
    assert r == cli
    # Held: a small pull on level ground is balanced by static friction; μk defaults to μs.
    held = vdyn.friction(mass="10 kg", pull=20, mu_s=0.5)
    assert held.state == "static" and held.friction_n == pytest.approx(-20, rel=1e-12)
    assert held == cli_json(run_cli, "friction", "--mass", "10kg", "--pull", "20", "--mu-s", "0.5")
    # Lifted: the pull's vertical part exceeds the weight, no load, the pull where lift-off begins.
    up = vdyn.friction(weight=100, pull=300, pull_angle="30deg", mu_s=0.4)
    assert up.state == "lifts_off" and up.normal_n is None
    assert up.lift_off_pull_n == pytest.approx(100 / math.sin(math.radians(30)), rel=1e-12)
    with pytest.raises(vdyn.InputError, match=r"^incline: .* is outside 0 deg..90 deg"):
        vdyn.friction(weight=100, pull=10, mu_s=0.4, incline="-5deg")
    with pytest.raises(vdyn.InputError, match=r"^mu_k: 0.6 exceeds mu_s 0.4"):
        vdyn.friction(weight=100, pull=10, mu_s=0.4, mu_k=0.6)
    with pytest.raises(vdyn.InputError, match=r"^weight: give weight= or mass="):
        vdyn.friction(pull=10, mu_s=0.4)


def test_wheel_errors_name_the_argument():
    with pytest.raises(vdyn.InputError, match=r"^mass: give mass= or weight="):
        vdyn.wheel(radius=0.3)
    with pytest.raises(vdyn.InputError, match=r"^mu_k: 0.5 exceeds mu_s 0.3"):
        vdyn.wheel(mass=1, radius=0.3, mu_s=0.3, mu_k=0.5)
    with pytest.raises(vdyn.InputError, match=r"^shape: `cube` is not known, expected one of disk"):
        vdyn.wheel(mass=1, radius=0.3, shape="cube")
    with pytest.raises(vdyn.InputError, match=r"^shape, inertia: give one of"):
        vdyn.wheel(mass=1, radius=0.3, shape="ring", inertia=1)
    with pytest.raises(vdyn.InputError, match=r"^wheel: .*rolling_resistance_length"):
        vdyn.wheel(mass=1, radius=0.3, rolling_resistance_length=0.5)
    with pytest.raises(vdyn.InputError, match=r"^wheel: .*radius"):
        vdyn.wheel(mass=1, radius=-0.3)
