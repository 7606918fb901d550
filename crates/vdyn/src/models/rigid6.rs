//! `rigid6`: the lecture's 6-DOF rigid body in body axes, in momentum form, and its reductions.
//!
//! Source: ME5670 lecture 1–2, "Equation of Motion" (Karnopp & Margolis, *Engineering
//! Applications of Dynamics*, ch. 9): with the translational momentum p = m v and the angular
//! momentum h = J Ω, both in body axes,
//! ṗ = F − Ω × p  (ṗ_x = F_x − Ω_y p_z + Ω_z p_y, …),
//! ḣ = T − Ω × h  (ḣ_x = T_x − Ω_y h_z + Ω_z h_y, …),
//! where F and T are the external force and the torque about the CG in body axes. Position and
//! attitude in earth axes close the state: ṙ = R(q) v, q̇ = ½ q ⊗ (0, Ω), with the attitude a unit
//! quaternion q (body → earth), so there is no gimbal lock; the Euler ZYX angles (yaw, pitch,
//! roll) are an output ([`RigidBody6::euler`]).
//!
//! Axes: SAE J670 (lecture): body x forward, y right, z down; earth axes x, y horizontal, z down.
//! Gravity g acts along earth +z and is added to F (set it to zero with
//! [`RigidBody6::with_gravity`] for a free body). The [`StandardOutputs`] are converted to the
//! family's ISO earth axes (y left, yaw counter-clockwise).
//!
//! The quaternion is normalised wherever it is used, so a drifting norm in an integrator does not
//! distort the rotation; the norm itself has zero derivative in exact arithmetic.
//!
//! # Reductions
//!
//! Locking rotations turns the moment equations into algebraic conditions for the unknown contact
//! loads. [`TractionLimitedLaunch`] is the lecture's 1-DOF longitudinal example: no pitch, roll or
//! yaw, ṗ_z = 0 and ḣ_y = 0 give the axle loads, and ṗ_x = μ W_driven the acceleration.

use super::{Channel, InputRole, ModelError, ModelInfo, StandardOutputs, VehicleModel, need, need_group};
use crate::Vehicle;
use crate::frames::EulerZyx;
use nalgebra::{Matrix2, Matrix3, Quaternion, UnitQuaternion, Vector2, Vector3};

const fn s(name: &'static str, unit: &'static str, description: &'static str) -> Channel {
    Channel { name, unit, description }
}

/// The description of `rigid6`.
pub static INFO: ModelInfo = ModelInfo {
    name: "rigid6",
    title: "6-DOF rigid body in body axes, momentum form (lecture)",
    states: &[
        s("px", "kg·m/s", "translational momentum, body x (forward)"),
        s("py", "kg·m/s", "translational momentum, body y (right)"),
        s("pz", "kg·m/s", "translational momentum, body z (down)"),
        s("hx", "kg·m²/s", "angular momentum about the CG, body x"),
        s("hy", "kg·m²/s", "angular momentum about the CG, body y"),
        s("hz", "kg·m²/s", "angular momentum about the CG, body z"),
        s("x", "m", "earth x of the CG (SAE earth axes)"),
        s("y", "m", "earth y of the CG (SAE earth axes, right of x)"),
        s("z", "m", "earth z of the CG (down)"),
        s("qw", "-", "attitude quaternion body→earth, scalar part"),
        s("qx", "-", "attitude quaternion, x part"),
        s("qy", "-", "attitude quaternion, y part"),
        s("qz", "-", "attitude quaternion, z part"),
    ],
    inputs: &[
        s("fx", "N", "external force (without gravity), body x"),
        s("fy", "N", "external force (without gravity), body y"),
        s("fz", "N", "external force (without gravity), body z"),
        s("tx", "N·m", "torque about the CG, body x (roll)"),
        s("ty", "N·m", "torque about the CG, body y (pitch)"),
        s("tz", "N·m", "torque about the CG, body z (yaw)"),
    ],
    input_roles: &[
        InputRole::Force,
        InputRole::Force,
        InputRole::Force,
        InputRole::Torque,
        InputRole::Torque,
        InputRole::Torque,
    ],
    reference_point: "centre of gravity",
    source: "ME5670 lecture 1-2, Equation of Motion (Karnopp & Margolis); quaternion attitude kinematics",
    standstill: "",
};

/// The 6-DOF rigid body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBody6 {
    /// Mass m [kg].
    pub mass: f64,
    /// Inertia tensor J about the CG in body axes [kg·m²] (symmetric positive definite).
    pub inertia: Matrix3<f64>,
    /// Its inverse.
    pub inertia_inv: Matrix3<f64>,
    /// Gravity along earth +z (down) [m/s²].
    pub gravity: f64,
}

impl RigidBody6 {
    /// From a vehicle: m = `mass`, J = [[I_xx, 0, −I_xz], [0, I_yy, 0], [−I_xz, 0, I_zz]] with
    /// I_xx = `multibody.sprung_roll_inertia`, I_yy = `multibody.sprung_pitch_inertia`,
    /// I_xz = `multibody.sprung_xz_inertia`, I_zz = `yaw_inertia`; g = 9.81 m/s².
    pub fn new(v: &Vehicle) -> Result<Self, ModelError> {
        let what = "the rigid6 model (mass and inertia tensor)";
        let m = need(v, v.mass, "mass", what)?;
        let izz = need(v, v.yaw_inertia, "yaw_inertia", what)?;
        let mb = need_group(v, &v.multibody, "multibody", what)?;
        let j = Matrix3::new(
            mb.sprung_roll_inertia,
            0.0,
            -mb.sprung_xz_inertia,
            0.0,
            mb.sprung_pitch_inertia,
            0.0,
            -mb.sprung_xz_inertia,
            0.0,
            izz,
        );
        RigidBody6::with_inertia(m, j, super::st::G)
    }

    /// From a mass [kg], an inertia tensor about the CG in body axes [kg·m²] and gravity [m/s²].
    /// The tensor must be symmetric and positive definite.
    pub fn with_inertia(mass: f64, inertia: Matrix3<f64>, gravity: f64) -> Result<Self, ModelError> {
        let bad = |key: &'static str, expected: &'static str| ModelError::InvalidParameter {
            model: "rigid6",
            key,
            expected,
        };
        if !(mass.is_finite() && mass > 0.0) {
            return Err(bad("mass", "a positive mass"));
        }
        if !gravity.is_finite() {
            return Err(bad("gravity", "a finite acceleration"));
        }
        let symmetric = (inertia - inertia.transpose()).abs().max() <= 1e-12 * inertia.abs().max();
        let inv = inertia.cholesky().map(|c| c.inverse());
        match inv {
            Some(inertia_inv) if symmetric && inertia.iter().all(|x| x.is_finite()) => {
                Ok(RigidBody6 { mass, inertia, inertia_inv, gravity })
            }
            _ => Err(bad("inertia", "a symmetric positive-definite tensor")),
        }
    }

    /// The same body with another gravity [m/s²] (0 for a free body).
    pub fn with_gravity(mut self, gravity: f64) -> Self {
        self.gravity = gravity;
        self
    }

    /// The attitude (normalised quaternion body → earth) of a state.
    pub fn attitude(x: &[f64; 13]) -> UnitQuaternion<f64> {
        UnitQuaternion::from_quaternion(Quaternion::new(x[9], x[10], x[11], x[12]))
    }

    /// Body angular velocity Ω = J⁻¹ h [rad/s].
    pub fn angular_velocity(&self, x: &[f64; 13]) -> Vector3<f64> {
        self.inertia_inv * Vector3::new(x[3], x[4], x[5])
    }

    /// Body velocity of the CG v = p / m [m/s].
    pub fn velocity(&self, x: &[f64; 13]) -> Vector3<f64> {
        Vector3::new(x[0], x[1], x[2]) / self.mass
    }

    /// Kinetic energy ½ p·v + ½ h·Ω [J].
    pub fn kinetic_energy(&self, x: &[f64; 13]) -> f64 {
        let h = Vector3::new(x[3], x[4], x[5]);
        0.5 * Vector3::new(x[0], x[1], x[2]).dot(&self.velocity(x)) + 0.5 * h.dot(&self.angular_velocity(x))
    }

    /// Angular momentum in earth axes R h [kg·m²/s] (constant for a torque-free body).
    pub fn angular_momentum_earth(&self, x: &[f64; 13]) -> Vector3<f64> {
        Self::attitude(x) * Vector3::new(x[3], x[4], x[5])
    }

    /// Euler ZYX angles (yaw, pitch, roll) of the attitude, the lecture's output.
    pub fn euler(x: &[f64; 13]) -> EulerZyx {
        EulerZyx::from_body_to_earth(Self::attitude(x).to_rotation_matrix().matrix())
    }

    /// A state from body velocity [m/s], body angular velocity [rad/s], earth position [m] and
    /// Euler ZYX attitude.
    pub fn state(
        &self,
        v_body: Vector3<f64>,
        omega_body: Vector3<f64>,
        r_earth: Vector3<f64>,
        att: &EulerZyx,
    ) -> [f64; 13] {
        let p = v_body * self.mass;
        let h = self.inertia * omega_body;
        let q = UnitQuaternion::from_rotation_matrix(&att.to_rotation());
        let q = q.quaternion();
        [p.x, p.y, p.z, h.x, h.y, h.z, r_earth.x, r_earth.y, r_earth.z, q.w, q.i, q.j, q.k]
    }
}

impl VehicleModel for RigidBody6 {
    type State = [f64; 13];
    type Input = [f64; 6];

    fn info(&self) -> &'static ModelInfo {
        &INFO
    }

    #[inline]
    fn derivative(&self, x: &[f64; 13], u: &[f64; 6]) -> [f64; 13] {
        let q = Self::attitude(x);
        let p = Vector3::new(x[0], x[1], x[2]);
        let h = Vector3::new(x[3], x[4], x[5]);
        let omega = self.inertia_inv * h;
        let gravity_body = q.inverse() * Vector3::new(0.0, 0.0, self.mass * self.gravity);
        let force = Vector3::new(u[0], u[1], u[2]) + gravity_body;
        let torque = Vector3::new(u[3], u[4], u[5]);
        let dp = force - omega.cross(&p);
        let dh = torque - omega.cross(&h);
        let dr = q * (p / self.mass);
        // q̇ = ½ q ⊗ (0, Ω) on the stored (possibly unnormalised) quaternion.
        let qs = Quaternion::new(x[9], x[10], x[11], x[12]);
        let dq = qs * Quaternion::new(0.0, omega.x, omega.y, omega.z) * 0.5;
        [dp.x, dp.y, dp.z, dh.x, dh.y, dh.z, dr.x, dr.y, dr.z, dq.w, dq.i, dq.j, dq.k]
    }

    fn outputs(&self, x: &[f64; 13], u: &[f64; 6]) -> StandardOutputs {
        let f = self.derivative(x, u);
        let v = self.velocity(x);
        let omega = self.angular_velocity(x);
        let e = Self::euler(x);
        // Body acceleration of the CG: a = ṗ/m + Ω × v (the absolute acceleration in body axes).
        let a = Vector3::new(f[0], f[1], f[2]) / self.mass + omega.cross(&v);
        let speed = v.norm() * if v.x < 0.0 { -1.0 } else { 1.0 };
        StandardOutputs {
            cg_x: x[6],
            cg_y: -x[7],
            yaw: -e.yaw,
            speed,
            yaw_rate: -(Self::attitude(x) * omega).z,
            long_accel: a.x,
            lat_accel: -a.y,
            steer: 0.0,
            slip_angle: if v.x == 0.0 && v.y == 0.0 { 0.0 } else { (-v.y).atan2(v.x) },
            hitch_angle: None,
        }
    }

    /// From the ISO core state `[x, y, δ, v, ψ, ψ̇, β]`: level attitude with SAE yaw −ψ, body
    /// velocity (v cos β, −v sin β, 0), body rate (0, 0, −ψ̇), position (x, −y, 0).
    fn init(&self, c: &[f64; 7]) -> Option<[f64; 13]> {
        let [x, y, _, v, psi, dpsi, beta] = *c;
        Some(self.state(
            Vector3::new(v * beta.cos(), -v * beta.sin(), 0.0),
            Vector3::new(0.0, 0.0, -dpsi),
            Vector3::new(x, -y, 0.0),
            &EulerZyx::new(-psi, 0.0, 0.0),
        ))
    }
}

/// The planar (3-DOF) reduction: roll and pitch locked (Ω_x = Ω_y = 0) and no heave (p_z = 0),
/// body-axis velocities u, v and yaw rate r with principal yaw inertia I_zz:
/// u̇ = F_x/m + r v, v̇ = F_y/m − r u, ṙ = T_z/I_zz — the lecture's ṗ_x, ṗ_y and ḣ_z rows with
/// the locked terms struck out (the form of every single-track model). SAE axes (y right).
///
/// `state` = [u, v, r] [m/s, m/s, rad/s], `input` = [F_x, F_y, T_z] [N, N, N·m].
pub fn planar_3dof(mass: f64, yaw_inertia: f64, state: &[f64; 3], input: &[f64; 3]) -> [f64; 3] {
    let [u, v, r] = *state;
    [input[0] / mass + r * v, input[1] / mass - r * u, input[2] / yaw_inertia]
}

/// Which axle drives in [`TractionLimitedLaunch`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DrivenAxle {
    /// Front-wheel drive.
    Front,
    /// Rear-wheel drive.
    Rear,
}

crate::suggest::named_choices!(DrivenAxle, "driven_axle", { Front => "front", Rear => "rear" });

/// The lecture's 1-DOF reduction: straight-line acceleration at the traction limit with pitch,
/// roll and yaw locked (Ω = 0), the driven axle transmitting μ times its load.
///
/// From the 6-DOF equations with Ω = 0: ṗ_z = 0 gives W_f + W_r = W, ḣ_y = 0 (moments about the
/// CG) gives W_f l₁ − W_r l₂ + μ W_d h = 0 for rear drive (−μ W_f h for front drive), and
/// ṗ_x = μ W_d is the acceleration. Closed forms (lecture; Gillespie eq. 2-15/2-16):
/// rear drive W_r = l₁ W / (L − μh); front drive W_f = l₂ W / (L + μh).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TractionLimitedLaunch {
    /// Weight W = m g [N].
    pub weight: f64,
    /// CG to front axle l₁ [m].
    pub cg_to_front: f64,
    /// CG to rear axle l₂ [m].
    pub cg_to_rear: f64,
    /// CG height h [m].
    pub cg_height: f64,
    /// Friction coefficient μ [-].
    pub mu: f64,
    /// The driven axle.
    pub driven: DrivenAxle,
}

/// The result of [`TractionLimitedLaunch::solve`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LaunchResult {
    /// Front axle load W_f [N].
    pub front_load: f64,
    /// Rear axle load W_r [N].
    pub rear_load: f64,
    /// Tractive force μ W_d [N] = ṗ_x.
    pub tractive_force: f64,
    /// Acceleration ṗ_x / m [m/s²].
    pub accel: f64,
}

impl TractionLimitedLaunch {
    /// Solves the two algebraic equations of the locked rotations for W_f, W_r (a 2×2 linear
    /// system, as the lecture writes it), then ṗ_x. `None` if the system is singular (L ∓ μh = 0).
    pub fn solve(&self, gravity: f64) -> Option<LaunchResult> {
        let (l1, l2, h, mu) = (self.cg_to_front, self.cg_to_rear, self.cg_height, self.mu);
        let a = match self.driven {
            DrivenAxle::Rear => Matrix2::new(1.0, 1.0, -l1, l2 - mu * h),
            DrivenAxle::Front => Matrix2::new(1.0, 1.0, -l1 - mu * h, l2),
        };
        let w = a.lu().solve(&Vector2::new(self.weight, 0.0))?;
        let driven = match self.driven {
            DrivenAxle::Rear => w.y,
            DrivenAxle::Front => w.x,
        };
        let force = mu * driven;
        Some(LaunchResult {
            front_load: w.x,
            rear_load: w.y,
            tractive_force: force,
            accel: force * gravity / self.weight,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Classical RK4 with renormalisation-free quaternion, for the conservation tests.
    fn rk4(m: &RigidBody6, x: &[f64; 13], u: &[f64; 6], dt: f64, steps: usize) -> [f64; 13] {
        let mut x = *x;
        let add = |a: &[f64; 13], b: &[f64; 13], k: f64| {
            let mut r = *a;
            for i in 0..13 {
                r[i] += k * b[i];
            }
            r
        };
        for _ in 0..steps {
            let k1 = m.derivative(&x, u);
            let k2 = m.derivative(&add(&x, &k1, dt / 2.0), u);
            let k3 = m.derivative(&add(&x, &k2, dt / 2.0), u);
            let k4 = m.derivative(&add(&x, &k3, dt), u);
            for i in 0..13 {
                x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        x
    }

    fn body() -> RigidBody6 {
        // A general (non-diagonal) inertia tensor: principal moments 2, 3, 5 rotated.
        let d = Matrix3::from_diagonal(&Vector3::new(2.0, 3.0, 5.0));
        let r = EulerZyx::new(0.3, -0.2, 0.5).body_to_earth();
        RigidBody6::with_inertia(4.0, r * d * r.transpose(), 0.0).unwrap()
    }

    #[test]
    fn torque_free_body_conserves_energy_and_angular_momentum() {
        let m = body();
        let x0 = m.state(
            Vector3::new(1.0, -0.5, 0.2),
            Vector3::new(1.2, -0.7, 2.1),
            Vector3::zeros(),
            &EulerZyx::new(0.4, 0.1, -0.3),
        );
        let x1 = rk4(&m, &x0, &[0.0; 6], 1e-3, 20_000);
        let (e0, e1) = (m.kinetic_energy(&x0), m.kinetic_energy(&x1));
        assert!(((e1 - e0) / e0).abs() < 1e-9, "energy {e0} → {e1}");
        let (h0, h1) = (Vector3::new(x0[3], x0[4], x0[5]).norm(), Vector3::new(x1[3], x1[4], x1[5]).norm());
        assert!(((h1 - h0) / h0).abs() < 1e-9, "|h| {h0} → {h1}");
        let (he0, he1) = (m.angular_momentum_earth(&x0), m.angular_momentum_earth(&x1));
        assert!((he1 - he0).norm() < 1e-8 * he0.norm(), "earth h {he0} → {he1}");
        // Free translation: the CG moves in a straight line at constant earth velocity.
        let v_earth = RigidBody6::attitude(&x0) * m.velocity(&x0);
        assert!((Vector3::new(x1[6], x1[7], x1[8]) - v_earth * 20.0).norm() < 1e-8);
    }

    #[test]
    fn intermediate_axis_is_unstable_the_others_stable() {
        // Principal axes (diagonal tensor): spin mostly about one axis with a 1e-4 perturbation.
        let m =
            RigidBody6::with_inertia(1.0, Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0)), 0.0).unwrap();
        let spin = |axis: usize| {
            let mut w = Vector3::new(1e-4, 1e-4, 1e-4);
            w[axis] = 1.0;
            let mut x = m.state(Vector3::zeros(), w, Vector3::zeros(), &EulerZyx::new(0.0, 0.0, 0.0));
            let mut max_dev: f64 = 0.0;
            for _ in 0..200 {
                x = rk4(&m, &x, &[0.0; 6], 1e-2, 10);
                let om = m.angular_velocity(&x);
                max_dev = max_dev.max((om[axis] - 1.0).abs());
            }
            max_dev
        };
        assert!(spin(0) < 1e-3, "minor axis should be stable: {}", spin(0));
        assert!(spin(2) < 1e-3, "major axis should be stable: {}", spin(2));
        // Tennis racket: about the intermediate axis the spin reverses (deviation ≈ 2).
        assert!(spin(1) > 1.5, "intermediate axis should flip: {}", spin(1));
    }

    #[test]
    fn constant_force_gives_the_parabola() {
        // Body axes rotated by a fixed attitude, no rotation: r(t) = r0 + v0 t + ½ (R F/m + g) t².
        let m = body().with_gravity(9.81);
        let att = EulerZyx::new(0.7, 0.2, -0.1);
        let v0 = Vector3::new(3.0, 1.0, -2.0);
        let x0 = m.state(v0, Vector3::zeros(), Vector3::new(1.0, 2.0, 3.0), &att);
        let f = [10.0, -4.0, 2.0, 0.0, 0.0, 0.0];
        let t = 2.0;
        let x1 = rk4(&m, &x0, &f, 1e-3, 2000);
        let r = att.body_to_earth();
        let a = r * Vector3::new(10.0, -4.0, 2.0) / 4.0 + Vector3::new(0.0, 0.0, 9.81);
        let want = Vector3::new(1.0, 2.0, 3.0) + r * v0 * t + a * (0.5 * t * t);
        assert!((Vector3::new(x1[6], x1[7], x1[8]) - want).norm() < 1e-9, "{want}");
        // Euler angles stay at the initial attitude.
        let e = RigidBody6::euler(&x1);
        assert!((e.yaw - 0.7).abs() < 1e-12 && (e.pitch - 0.2).abs() < 1e-12 && (e.roll + 0.1).abs() < 1e-12);
    }

    #[test]
    fn one_dof_reduction_gives_the_lecture_result() {
        let (w, l1, l2, h, mu, g) = (15_000.0, 1.1, 1.5, 0.55, 0.8, 9.81);
        let rear = TractionLimitedLaunch {
            weight: w,
            cg_to_front: l1,
            cg_to_rear: l2,
            cg_height: h,
            mu,
            driven: DrivenAxle::Rear,
        }
        .solve(g)
        .unwrap();
        let l = l1 + l2;
        // Lecture closed forms: W_f = (l2 − μh) W / (L − μh), W_r = l1 W / (L − μh).
        assert!((rear.front_load - (l2 - mu * h) * w / (l - mu * h)).abs() < 1e-9);
        assert!((rear.rear_load - l1 * w / (l - mu * h)).abs() < 1e-9);
        assert!((rear.accel - mu * g * l1 / (l - mu * h)).abs() < 1e-12);
        let front = TractionLimitedLaunch {
            driven: DrivenAxle::Front,
            ..TractionLimitedLaunch {
                weight: w,
                cg_to_front: l1,
                cg_to_rear: l2,
                cg_height: h,
                mu,
                driven: DrivenAxle::Rear,
            }
        }
        .solve(g)
        .unwrap();
        assert!((front.front_load - l2 * w / (l + mu * h)).abs() < 1e-9);

        // The same loads in the full 6-DOF equations with Ω = 0 (level, at rest): the contact
        // forces (up = −z) and the tractive force at the ground (h below the CG) give ṗ_y = ṗ_z = 0,
        // ḣ = 0 and ṗ_x = μ W_r, the lecture's reduction.
        let m =
            RigidBody6::with_inertia(w / g, Matrix3::from_diagonal(&Vector3::new(500.0, 2000.0, 2200.0)), g)
                .unwrap();
        let x = m.state(
            Vector3::new(5.0, 0.0, 0.0),
            Vector3::zeros(),
            Vector3::zeros(),
            &EulerZyx::new(0.0, 0.0, 0.0),
        );
        let fx = rear.tractive_force;
        // Torque about body y (nose up positive in SAE): front load at x = +l1 pushes up (−z):
        // T_y = r × F: (l1,0,h)×(0,0,−W_f) → y: +W_f l1 … written out component by component.
        let forces = [
            (Vector3::new(l1, 0.0, h), Vector3::new(0.0, 0.0, -rear.front_load)),
            (Vector3::new(-l2, 0.0, h), Vector3::new(fx, 0.0, -rear.rear_load)),
        ];
        let (mut f, mut t) = (Vector3::zeros(), Vector3::zeros());
        for (r, fi) in forces {
            f += fi;
            t += r.cross(&fi);
        }
        let d = m.derivative(&x, &[f.x, f.y, f.z, t.x, t.y, t.z]);
        assert!((d[0] - mu * rear.rear_load).abs() < 1e-9);
        assert!(d[1].abs() < 1e-9 && d[2].abs() < 1e-9, "{d:?}");
        assert!(d[3].abs() < 1e-9 && d[4].abs() < 1e-9 && d[5].abs() < 1e-9, "{d:?}");
    }

    #[test]
    fn planar_reduction_agrees_with_the_full_body() {
        // Level attitude, diagonal tensor, Ω = (0, 0, r), v_z = 0: the full equations give
        // ṗ_x/m, ṗ_y/m, ḣ_z/I_zz equal to the planar reduction, and no roll, pitch or heave.
        let m = RigidBody6::with_inertia(
            1200.0,
            Matrix3::from_diagonal(&Vector3::new(400.0, 1600.0, 1800.0)),
            0.0,
        )
        .unwrap();
        let (u, v, r) = (15.0, -0.8, 0.3);
        let x = m.state(
            Vector3::new(u, v, 0.0),
            Vector3::new(0.0, 0.0, r),
            Vector3::zeros(),
            &EulerZyx::new(0.2, 0.0, 0.0),
        );
        let inp = [900.0, -2500.0, 0.0, 0.0, 0.0, 700.0];
        let d = m.derivative(&x, &inp);
        let want = planar_3dof(1200.0, 1800.0, &[u, v, r], &[900.0, -2500.0, 700.0]);
        assert!((d[0] / 1200.0 - want[0]).abs() < 1e-12 && (d[1] / 1200.0 - want[1]).abs() < 1e-12);
        assert!((d[5] / 1800.0 - want[2]).abs() < 1e-12);
        assert!(d[2].abs() < 1e-12 && d[3].abs() < 1e-12 && d[4].abs() < 1e-12, "{d:?}");
    }

    #[test]
    fn init_and_outputs_speak_the_family_iso_axes() {
        // The ISO core state (y left, yaw counter-clockwise) goes in; the standard outputs give it back.
        let m = body();
        let core = [3.0, -2.0, 0.0, 12.0, 0.7, 0.25, 0.05];
        let x = m.init(&core).unwrap();
        let o = m.outputs(&x, &[0.0; 6]);
        assert!((o.cg_x - 3.0).abs() < 1e-12 && (o.cg_y + 2.0).abs() < 1e-12);
        assert!((o.yaw - 0.7).abs() < 1e-12 && (o.speed - 12.0).abs() < 1e-12);
        assert!((o.yaw_rate - 0.25).abs() < 1e-12 && (o.slip_angle - 0.05).abs() < 1e-12);
        // Earth-frame velocity in ISO axes points along yaw + slip.
        let d = m.derivative(&x, &[0.0; 6]);
        assert!((d[6] - 12.0 * 0.75f64.cos()).abs() < 1e-12 && (-d[7] - 12.0 * 0.75f64.sin()).abs() < 1e-12);
    }

    #[test]
    fn rejects_a_non_physical_tensor() {
        let e = RigidBody6::with_inertia(1.0, Matrix3::from_diagonal(&Vector3::new(1.0, -2.0, 3.0)), 0.0);
        assert!(e.unwrap_err().to_string().contains("positive-definite"));
    }
}
