//! The planar quasi-static solver: a rigid body on wheel contacts in the x–z plane.
//!
//! Axes are body axes aligned with the road (SAE: x forward, z down into the road), origin at the
//! CG; the road surface is the line z = h (h = CG height). Forces on the body:
//!
//! - gravity W = M g, with components −W sin θ along x and +W cos θ along z (θ uphill positive);
//! - at contact i (at x = xᵢ, z = h): normal load Nᵢ (upward, i.e. −z) and tangential force Fᵢ (+x);
//! - known point loads (fx, fz) at (x, z), e.g. aerodynamic drag and hitch loads;
//! - optionally a lumped tractive force T at the ground, the unknown drive/brake force that a
//!   prescribed acceleration needs (all contacts lie at z = h, so its split does not change the
//!   moments: Gillespie §2 uses the same observation).
//!
//! Equations (lecture, "Equilibrium condition"; D'Alembert's inertia force −M·ax acts at the CG,
//! so it has no moment about the CG):
//!
//! ```text
//! ΣFx:  Σ Fᵢ + T + Σ fx − W sin θ − M ax = 0
//! ΣFz:  −Σ Nᵢ + Σ fz + W cos θ           = 0
//! ΣTy:  Σ (h Fᵢ + xᵢ Nᵢ) + h T + Σ (z fx − x fz) = 0     (about the CG, nose-up positive)
//! ```
//!
//! with the contact laws: free-rolling Fᵢ = 0; at the friction limit Fᵢ = ±μ Nᵢ (+ driven,
//! − braked; a kinetic coefficient for sliding); lifted off Nᵢ = Fᵢ = 0. The unknowns (the
//! non-lifted Nᵢ, and ax and/or T) must number exactly three; the 3×3 system is solved by LU.

use super::StaticsError;
use nalgebra::{Matrix3, Vector3};
use serde::Serialize;

/// The tangential law at a contact.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "law")]
#[non_exhaustive]
pub enum ContactLaw {
    /// Free-rolling: no tangential force (rolling resistance neglected).
    FreeRolling,
    /// Tangential force proportional to the normal load, F = coefficient·N: a driven wheel at the
    /// friction limit (+μ), a braked one (−μ), a sliding one (±μk), or rolling resistance (−f_r).
    Proportional {
        /// The signed coefficient [-], + forward.
        coefficient: f64,
    },
    /// Lifted off: N = 0 and F = 0 imposed (the tipping point).
    LiftedOff,
}

/// A wheel contact of the planar problem.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Contact {
    /// Position of the contact along x from the CG [m] (+ forward: the front axle is at +b).
    pub x: f64,
    /// The tangential law.
    pub law: ContactLaw,
}

/// A known external force on the body.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PointLoad {
    /// Point of application along x from the CG [m] (+ forward).
    pub x: f64,
    /// Point of application along z from the CG [m] (+ down; the ground is at z = h).
    pub z: f64,
    /// Force component along x [N] (+ forward).
    pub fx: f64,
    /// Force component along z [N] (+ down).
    pub fz: f64,
}

/// The sine and cosine used for the grade: exact, or the lecture's small-angle approximation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Grade {
    /// Grade angle θ [rad], uphill positive.
    pub angle: f64,
    /// The value used for sin θ.
    pub sin: f64,
    /// The value used for cos θ.
    pub cos: f64,
}

impl Grade {
    /// Exact trigonometry.
    pub fn exact(angle: f64) -> Grade {
        Grade { angle, sin: angle.sin(), cos: angle.cos() }
    }

    /// The lecture's small-angle approximation sin θ ≈ θ, cos θ ≈ 1 ("Loads on Grades").
    pub fn small_angle(angle: f64) -> Grade {
        Grade { angle, sin: angle, cos: 1.0 }
    }

    /// Level ground.
    pub fn level() -> Grade {
        Grade::exact(0.0)
    }
}

/// A planar quasi-static problem.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarProblem {
    /// Total mass M [kg].
    pub mass: f64,
    /// Gravity constant g [m/s²].
    pub gravity: f64,
    /// Road grade.
    pub grade: Grade,
    /// CG height h above the road [m].
    pub cg_height: f64,
    /// The wheel contacts.
    pub contacts: Vec<Contact>,
    /// Known external loads.
    pub loads: Vec<PointLoad>,
    /// Longitudinal acceleration ax [m/s²] along the road (+ forward), or `None` if unknown.
    pub accel: Option<f64>,
    /// Whether a lumped tractive force T at the ground is an unknown.
    pub lumped_traction: bool,
}

/// The solution of a [`PlanarProblem`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanarSolution {
    /// Normal load at each contact [N], in the order given (+ = ground pushes up).
    pub normal_loads: Vec<f64>,
    /// Tangential force at each contact [N] (+ forward), from its law.
    pub tangential_forces: Vec<f64>,
    /// Longitudinal acceleration ax [m/s²] (+ forward).
    pub accel: f64,
    /// The lumped tractive force T [N] (0 when not an unknown).
    pub lumped_traction: f64,
    /// Indices of contacts whose normal load came out negative: the body would lift off there and
    /// the solution is not physical.
    pub lift_off: Vec<usize>,
}

impl PlanarSolution {
    /// True when no contact would need a pulling (negative) normal load.
    pub fn is_physical(&self) -> bool {
        self.lift_off.is_empty()
    }
}

#[derive(Clone, Copy)]
enum Unknown {
    Normal(usize),
    Accel,
    Traction,
}

impl PlanarProblem {
    /// Weight W = M g [N].
    pub fn weight(&self) -> f64 {
        self.mass * self.gravity
    }

    /// Solves the three equilibrium equations for the three unknowns.
    ///
    /// ```
    /// use vdyn::statics::{Contact, ContactLaw, Grade, PlanarProblem};
    ///
    /// // Rear-wheel drive at the friction limit μ = 0.8: the acceleration is the unknown, and
    /// // the rear load is W b/(L − μ h) (Gillespie §2), b = 1.2 m, c = 1.5 m, h = 0.55 m.
    /// let p = PlanarProblem {
    ///     mass: 1500.0,
    ///     gravity: 9.81,
    ///     grade: Grade::level(),
    ///     cg_height: 0.55,
    ///     contacts: vec![
    ///         Contact { x: 1.2, law: ContactLaw::FreeRolling },
    ///         Contact { x: -1.5, law: ContactLaw::Proportional { coefficient: 0.8 } },
    ///     ],
    ///     loads: vec![],
    ///     accel: None,
    ///     lumped_traction: false,
    /// };
    /// let s = p.solve()?;
    /// let w = 1500.0 * 9.81;
    /// assert!((s.normal_loads[1] - w * 1.2 / (2.7 - 0.8 * 0.55)).abs() < 1e-9);
    /// # Ok::<(), vdyn::statics::StaticsError>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`StaticsError::NotDeterminate`] unless there are exactly three unknowns,
    /// [`StaticsError::Singular`] when the equations are (for example a CG on the ground that
    /// should tip), [`StaticsError::Invalid`] for a mass or gravity that is not positive or a
    /// negative CG height.
    pub fn solve(&self) -> Result<PlanarSolution, StaticsError> {
        super::positive("mass", self.mass)?;
        super::positive("gravity", self.gravity)?;
        super::non_negative("cg_height", self.cg_height)?;
        let w = self.weight();
        let h = self.cg_height;
        let mut unknowns = Vec::new();
        for (i, c) in self.contacts.iter().enumerate() {
            if !matches!(c.law, ContactLaw::LiftedOff) {
                unknowns.push(Unknown::Normal(i));
            }
        }
        if self.accel.is_none() {
            unknowns.push(Unknown::Accel);
        }
        if self.lumped_traction {
            unknowns.push(Unknown::Traction);
        }
        if unknowns.len() != 3 {
            return Err(StaticsError::NotDeterminate { unknowns: unknowns.len(), equations: 3 });
        }
        // Rows: Fx, Fz, Ty. Known terms go to the right-hand side.
        let mut a = Matrix3::<f64>::zeros();
        for (col, u) in unknowns.iter().enumerate() {
            let column = match *u {
                Unknown::Normal(i) => {
                    let (law, x) =
                        self.contacts.get(i).map_or((ContactLaw::FreeRolling, 0.0), |c| (c.law, c.x));
                    let k = match law {
                        ContactLaw::Proportional { coefficient } => coefficient,
                        _ => 0.0,
                    };
                    Vector3::new(k, -1.0, h * k + x)
                }
                Unknown::Accel => Vector3::new(-self.mass, 0.0, 0.0),
                Unknown::Traction => Vector3::new(1.0, 0.0, h),
            };
            a.set_column(col, &column);
        }
        let (mut fx, mut fz, mut ty) = (0.0, 0.0, 0.0);
        for l in &self.loads {
            fx += l.fx;
            fz += l.fz;
            ty += l.z * l.fx - l.x * l.fz;
        }
        let known_accel = self.accel.unwrap_or(0.0);
        let rhs =
            -Vector3::new(fx - w * self.grade.sin - self.mass * known_accel, fz + w * self.grade.cos, ty);
        let scale = a.abs().max().max(1.0);
        let lu = a.lu();
        let det = lu.determinant();
        if !det.is_finite() || det.abs() < 1e-12 * scale.powi(3) {
            return Err(StaticsError::Singular {
                reason: "the unknowns cannot be found from force and pitch balance (e.g. a CG on the ground cannot tip)",
            });
        }
        let x =
            lu.solve(&rhs).ok_or(StaticsError::Singular { reason: "the equilibrium matrix is singular" })?;
        let mut normal_loads = vec![0.0; self.contacts.len()];
        let mut accel = known_accel;
        let mut traction = 0.0;
        for (u, &value) in unknowns.iter().zip(x.iter()) {
            match *u {
                Unknown::Normal(i) => {
                    if let Some(n) = normal_loads.get_mut(i) {
                        *n = value;
                    }
                }
                Unknown::Accel => accel = value,
                Unknown::Traction => traction = value,
            }
        }
        let tangential_forces = self
            .contacts
            .iter()
            .zip(&normal_loads)
            .map(|(c, n)| match c.law {
                ContactLaw::Proportional { coefficient } => coefficient * n,
                _ => 0.0,
            })
            .collect();
        // A load below −1e-9 of the weight is a lift-off; round-off at an exact threshold is not.
        let tol = 1e-9 * w;
        let lift_off = normal_loads.iter().enumerate().filter(|(_, n)| **n < -tol).map(|(i, _)| i).collect();
        for n in &mut normal_loads {
            if n.abs() <= tol {
                *n = 0.0;
            }
        }
        Ok(PlanarSolution { normal_loads, tangential_forces, accel, lumped_traction: traction, lift_off })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_axle(b: f64, c: f64, h: f64, front: ContactLaw, rear: ContactLaw) -> PlanarProblem {
        PlanarProblem {
            mass: 1000.0,
            gravity: 9.81,
            grade: Grade::level(),
            cg_height: h,
            contacts: vec![Contact { x: b, law: front }, Contact { x: -c, law: rear }],
            loads: vec![],
            accel: None,
            lumped_traction: false,
        }
    }

    #[test]
    fn static_split_is_lever_rule() {
        let mut p = two_axle(1.0, 1.5, 0.5, ContactLaw::FreeRolling, ContactLaw::FreeRolling);
        p.accel = Some(0.0);
        p.lumped_traction = true;
        let s = p.solve().unwrap();
        let w = 9810.0;
        assert!((s.normal_loads[0] - w * 1.5 / 2.5).abs() < 1e-9);
        assert!((s.normal_loads[1] - w * 1.0 / 2.5).abs() < 1e-9);
    }

    #[test]
    fn too_many_unknowns_is_an_error() {
        let p = two_axle(1.0, 1.5, 0.5, ContactLaw::FreeRolling, ContactLaw::FreeRolling);
        let mut p2 = p.clone();
        p2.lumped_traction = true;
        assert!(matches!(p2.solve(), Err(StaticsError::NotDeterminate { unknowns: 4, .. })));
    }
}
