"""vdyn.kinematics. Oracles: the rigid-body velocity v_P = v_O + Ω × R and the no-side-slip
constraints written out here (SAE: x forward, y right, yaw rate clockwise seen from above), the
kinematic trailer equation, and the fields of `vdyn kinematics --json` for the same inputs."""
import json
import math

import pytest

import vdyn


def test_wheel_velocities_are_v_plus_omega_cross_r():
    v = vdyn.Vehicle.preset("bmw-320i")
    a, b = v.cg_to_front_axle, v.cg_to_rear_axle
    wf, wr = v.track_front, v.track_rear
    vx, vy, r = 20.0, 1.0, 0.2
    delta = math.radians(3)
    k = vdyn.kinematics(v, velocity=["72km/h", 1], yaw_rate=r, steer="3deg")
    wheels = {w.name: w for w in k.wheels}
    assert [w.name for w in k.wheels] == ["front_left", "front_right", "rear_left", "rear_right"]
    # SAE, y right: a point at (x, y) moves at (v_x - r y, v_y + r x).
    for name, (x, y) in {
        "front_left": (a, -wf / 2),
        "front_right": (a, wf / 2),
        "rear_left": (-b, -wr / 2),
        "rear_right": (-b, wr / 2),
    }.items():
        w = wheels[name]
        assert w.position_m == pytest.approx([x, y], rel=1e-15)
        assert w.velocity_body == pytest.approx([vx - r * y, vy + r * x], rel=1e-14)
    # The rear rows: v_y - b r; the front rows: (v_y + a r) cos δ - (v_x -/+ (w/2) r) sin δ.
    assert wheels["rear_left"].lateral_velocity == pytest.approx(vy - b * r, rel=1e-13)
    fr = (vy + a * r) * math.cos(delta) - (vx - wf / 2 * r) * math.sin(delta)
    assert wheels["front_right"].lateral_velocity == pytest.approx(fr, rel=1e-12)
    fl = (vy + a * r) * math.cos(delta) - (vx + wf / 2 * r) * math.sin(delta)
    assert wheels["front_left"].lateral_velocity == pytest.approx(fl, rel=1e-12)
    assert wheels["front_left"].slip_angle_deg == pytest.approx(
        math.degrees(math.atan2(*reversed(wheels["front_left"].velocity_wheel_mps))), rel=1e-12
    )
    # v_y = b r: the rear wheels roll without side slip.
    ok = vdyn.kinematics(v, velocity=[20, b * 0.2], yaw_rate=0.2)
    assert all(w.constraint_holds for w in ok.wheels if w.name.startswith("rear"))


def test_trailer_hitch_rate_is_the_kinematic_trailer_equation():
    vx, vy, r, h, lt, gamma = 10.0, 0.0, 0.3, 2.0, 5.0, math.radians(10)
    k = vdyn.kinematics(
        cg_to_front_axle=1.2, cg_to_rear_axle=1.5, track=1.5, velocity=[vx, vy], yaw_rate=r,
        trailer_length=lt, hitch_behind_cg=h, hitch_angle="10deg",
    )
    expected = ((vy - h * r) * math.cos(gamma) - vx * math.sin(gamma)) / lt - r
    assert k.hitch_angle_rate_no_slip == pytest.approx(expected, rel=1e-13)
    assert k.trailers[0].hitch_angle_rate_no_slip == pytest.approx(expected, rel=1e-13)
    assert k.trailers[0].hitch_velocity_towing_mps == pytest.approx([vx, vy - h * r], rel=1e-14)
    held = vdyn.kinematics(
        cg_to_front_axle=1.2, cg_to_rear_axle=1.5, track=1.5, velocity=[vx, vy], yaw_rate=r,
        trailer_length=lt, hitch_behind_cg=h, hitch_angle="10deg", hitch_angle_rate=expected,
    )
    assert all(w.constraint_holds for w in held.wheels if w.name.startswith("trailer"))


@pytest.mark.parametrize(
    "kwargs, flags",
    [
        (
            dict(vehicle="bmw-320i", velocity=[20, 1], yaw_rate=0.2, steer="3deg"),
            ["--vehicle", "bmw-320i", "--velocity", "20,1", "--yaw-rate", "0.2", "--steer", "3deg"],
        ),
        (
            dict(vehicle="bmw-320i", velocity=["50km/h", 0], velocity_frame="earth", heading="30deg",
                 yaw_rate="10deg/s", steer=["4deg", "3deg"], rear_steer="-1deg", convention="iso"),
            ["--vehicle", "bmw-320i", "--velocity", "50km/h,0", "--velocity-frame", "earth", "--heading", "30deg",
             "--yaw-rate", "10deg/s", "--steer", "4deg,3deg", "--rear-steer", "-1deg", "--convention", "iso"],
        ),
        (
            dict(vehicle="semi-trailer-truck", track="2 m", velocity=[8, 0], yaw_rate=0.1, steer="5deg", hitch_angle="-4deg"),
            ["--vehicle", "semi-trailer-truck", "--track", "2m", "--velocity", "8,0", "--yaw-rate", "0.1", "--steer", "5deg",
             "--hitch-angle", "-4deg"],
        ),
        (
            dict(cg_to_front_axle=1.2, cg_to_rear_axle=1.5, track=[1.5, 1.6], velocity=[10, 0], yaw_rate=0.3,
                 trailer_length=[5, 4], hitch_behind_cg=[2, 1], hitch_angle=["10deg", "-5deg"],
                 hitch_angle_rate=[0.1, 0], heading="15deg"),
            ["--cg-to-front", "1.2", "--cg-to-rear", "1.5", "--track", "1.5,1.6", "--velocity", "10,0",
             "--yaw-rate", "0.3", "--trailer-length", "5,4", "--hitch-behind-cg", "2,1", "--hitch-angle",
             "10deg,-5deg", "--hitch-angle-rate", "0.1,0", "--heading", "15deg"],
        ),
        (dict(vehicle="bmw-320i"), ["--vehicle", "bmw-320i"]),
        (
            dict(vehicle="bmw-320i", velocity=[15, 0.5], yaw_rate=0.25, steer="4deg", accel=["-2 m/s^2", "0.3g"],
                 yaw_accel="0.5 rad/s^2", heading="20deg"),
            ["--vehicle", "bmw-320i", "--velocity", "15,0.5", "--yaw-rate", "0.25", "--steer", "4deg",
             "--accel=-2m/s^2,0.3g", "--yaw-accel", "0.5rad/s^2", "--heading", "20deg"],
        ),
        (
            dict(vehicle="bmw-320i", velocity=[10, 0], yaw_accel=1.0),
            ["--vehicle", "bmw-320i", "--velocity", "10,0", "--yaw-accel", "1"],
        ),
    ],
)
def test_kinematics_fields_are_the_cli_json(kwargs, flags, run_cli):
    assert vdyn.kinematics(**kwargs) == json.loads(run_cli("kinematics", *flags, "--json"))


def test_wheel_centre_accelerations_are_a_o_plus_euler_and_centripetal_terms():
    # A point fixed in the body at (x, y) from the CG, ω = r about z, ω̇ = ṙ (SAE, body axes):
    # A_p = (A_ox − ṙ y − r² x, A_oy + ṙ x − r² y).
    ax, ay, r, rdot = -2.0, 1.5, 0.3, 0.8
    k = vdyn.kinematics("bmw-320i", velocity=[12, 0], yaw_rate=r, accel=[ax, ay], yaw_accel=rdot)
    for w in k.wheels:
        x, y = w.position_m
        want = [ax - rdot * y - r * r * x, ay + rdot * x - r * r * y]
        assert w.acceleration_body_mps2 == pytest.approx(want, rel=1e-12, abs=1e-12)
    with pytest.raises(vdyn.InputError, match=r"^accel: 3 values, expected two"):
        vdyn.kinematics("bmw-320i", accel=[1, 2, 3])
    with pytest.raises(vdyn.UnitError, match=r"^yaw_accel: "):
        vdyn.kinematics("bmw-320i", yaw_accel="3 m")


def test_kinematics_errors_name_the_argument():
    with pytest.raises(vdyn.InputError, match=r"^heading: velocity_frame=\"earth\" needs the heading"):
        vdyn.kinematics("bmw-320i", velocity=[10, 0], velocity_frame="earth")
    with pytest.raises(vdyn.InputError, match=r"^steer: 95(\.0+\d*)? deg is not a steer angle"):
        vdyn.kinematics("bmw-320i", steer="95deg")
    with pytest.raises(vdyn.InputError, match=r"^steer: 3 values, expected one \(both sides\) or two"):
        vdyn.kinematics("bmw-320i", steer=[0, 0, 0])
    with pytest.raises(vdyn.InputError, match=r"^hitch_angle: describes a trailer, but there is none"):
        vdyn.kinematics("bmw-320i", hitch_angle="5deg")
    with pytest.raises(vdyn.InputError, match=r"^hitch_angle: 3 values for 2 trailer\(s\)"):
        vdyn.kinematics("bmw-320i", trailer_length=[5, 4], hitch_angle=[0, 0, 0])
    with pytest.raises(vdyn.InputError, match=r"^velocity_frame: `world` is not known"):
        vdyn.kinematics("bmw-320i", velocity_frame="world")
    with pytest.raises(vdyn.UnitError, match=r"^velocity\[0\]: .*expected a speed"):
        vdyn.kinematics("bmw-320i", velocity=["3 kg", 0])
