//! Linear stability of the fixed-step integrators at a state: does the step keep every decaying
//! mode of the model decaying?
//!
//! An explicit method applied to ẋ = λx multiplies x by its stability function R(hλ) per step:
//! R(z) = 1 + z for Euler, R(z) = 1 + z + z²/2 + z³/6 + z⁴/24 for the classic RK4 (Hairer &
//! Wanner, *Solving ODEs II*, sec. IV.2). Linearised about a state, a model ẋ = f(x, u) has the
//! modes λ of its Jacobian ∂f/∂x; a mode with Re λ < 0 that the step turns into |R(hλ)| > 1 grows
//! by a factor |R| every step although the model's own motion decays: the run blows up for
//! numerical reasons alone (a slip angle of 10⁵ rad after a few steps). [`fixed_step_stability`]
//! finds such a mode and the largest step that keeps it decaying.
//!
//! The Jacobian is taken by central differences with a step of 10⁻⁶·max(1, |x_i|) per component,
//! its eigenvalues by nalgebra's real Schur decomposition. The check is local: it holds at the
//! state it is given (the run's initial state), and a model whose fastest mode grows later in a
//! run (std and mb approaching standstill) can still outgrow a step that passed here.

use crate::integrate::FixedStep;
use crate::models::{StateVector, VehicleModel};
use nalgebra::{Complex, DMatrix};

/// A decaying mode of the model that the step makes grow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnstableStep {
    /// The method.
    pub method: FixedStep,
    /// The step asked for [s].
    pub step_s: f64,
    /// The mode λ [1/s] (real part, imaginary part) with the largest growth per step.
    pub mode_per_s: (f64, f64),
    /// |R(hλ)| of that mode: its growth factor per step (> 1).
    pub growth_per_step: f64,
    /// The largest step that keeps every decaying mode at this state from growing [s].
    pub stable_step_s: f64,
}

impl std::fmt::Display for UnstableStep {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (re, im) = self.mode_per_s;
        let mode = if im.abs() > 1e-9 * re.abs().max(1.0) {
            format!("{re:.4} ± {:.4}i 1/s", im.abs())
        } else {
            format!("{re:.4} 1/s")
        };
        write!(
            f,
            "the {} step of {} s is numerically unstable for this model at its initial state: its mode λ = {mode} \
             decays, but each step multiplies it by {:.3}; the step must be at most {:.3e} s (or use dopri5)",
            self.method.name(),
            self.step_s,
            self.growth_per_step,
            self.stable_step_s
        )
    }
}

/// The modes (eigenvalues of ∂f/∂x) of `model` at (x, u) [1/s]; `None` when the derivative is not
/// finite there or the eigenvalue iteration does not converge.
pub fn modes<M: VehicleModel>(model: &M, x: &M::State, u: &M::Input) -> Option<Vec<Complex<f64>>> {
    let n = M::State::LEN;
    let mut jacobian = DMatrix::<f64>::zeros(n, n);
    for j in 0..n {
        let xj = x.as_ref()[j];
        let d = 1e-6 * xj.abs().max(1.0);
        let (mut plus, mut minus) = (*x, *x);
        plus.as_mut()[j] = xj + d;
        minus.as_mut()[j] = xj - d;
        let (fp, fm) = (model.derivative(&plus, u), model.derivative(&minus, u));
        for i in 0..n {
            let column = (fp.as_ref()[i] - fm.as_ref()[i]) / (2.0 * d);
            if !column.is_finite() {
                return None;
            }
            jacobian[(i, j)] = column;
        }
    }
    // A bounded number of QR sweeps: an unconverged decomposition (a badly scaled Jacobian) is
    // no answer, never a hang.
    let schur = nalgebra::linalg::Schur::try_new(jacobian, f64::EPSILON, 100 * n.max(10))?;
    Some(schur.complex_eigenvalues().iter().copied().collect())
}

/// The worst decaying mode of `model` at (x, u) that a step `step` [s] of `method` makes grow, or
/// `None` when every decaying mode stays decaying (or the Jacobian is not finite).
///
/// Modes with Re λ ≥ 0 grow in the model itself and are not the integrator's fault; decaying
/// modes faster than 10⁻⁹/s are ignored as round-off of the differences.
///
/// ```
/// use vdyn::models::{VehicleModel, st::SingleTrack};
/// use vdyn::integrate::FixedStep;
/// use vdyn::sim::stability::fixed_step_stability;
/// let st = SingleTrack::new(&vdyn::Vehicle::preset("bmw-320i")?)?;
/// let x = st.init(&[0.0, 0.0, 0.0, 60.0 / 3.6, 0.0, 0.0, 0.0]).unwrap();
/// let u = [0.02, 0.0];
/// assert!(fixed_step_stability(&st, &x, &u, FixedStep::Rk4, 0.001).is_none());
/// let bad = fixed_step_stability(&st, &x, &u, FixedStep::Euler, 0.5).unwrap();
/// assert!(bad.growth_per_step > 1.0 && bad.stable_step_s < 0.5);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn fixed_step_stability<M: VehicleModel>(
    model: &M,
    x: &M::State,
    u: &M::Input,
    method: FixedStep,
    step: f64,
) -> Option<UnstableStep> {
    let modes = modes(model, x, u)?;
    let decaying: Vec<Complex<f64>> = modes.into_iter().filter(|l| l.re < -1e-9).collect();
    let growth = |h: f64| {
        decaying
            .iter()
            .map(|l| (method.amplification(l * h), *l))
            .fold((0.0_f64, Complex::new(0.0, 0.0)), |a, b| if b.0 > a.0 { b } else { a })
    };
    let (worst, mode) = growth(step);
    // A small tolerance: a mode on the boundary |R| = 1 neither grows nor decays.
    if worst <= 1.0 + 1e-9 {
        return None;
    }
    // Bisect for the largest stable step (every decaying mode stable below it: the stability
    // regions of Euler and RK4 are star-shaped about 0 along each ray hλ).
    let (mut lo, mut hi) = (0.0, step);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if growth(mid).0 <= 1.0 { lo = mid } else { hi = mid }
    }
    Some(UnstableStep {
        method,
        step_s: step,
        mode_per_s: (mode.re, mode.im),
        growth_per_step: worst,
        stable_step_s: lo,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A linear test model ẋ = A x with known eigenvalues.
    #[derive(Debug, Clone, Copy)]
    struct Linear {
        a: [[f64; 2]; 2],
    }

    static INFO: crate::models::ModelInfo = crate::models::ModelInfo {
        name: "linear",
        title: "test",
        states: &[],
        inputs: &[],
        input_roles: &[],
        reference_point: "",
        source: "",
        standstill: "",
    };

    impl VehicleModel for Linear {
        type State = [f64; 2];
        type Input = [f64; 0];
        fn info(&self) -> &'static crate::models::ModelInfo {
            &INFO
        }
        fn derivative(&self, x: &[f64; 2], _u: &[f64; 0]) -> [f64; 2] {
            [self.a[0][0] * x[0] + self.a[0][1] * x[1], self.a[1][0] * x[0] + self.a[1][1] * x[1]]
        }
        fn outputs(&self, _x: &[f64; 2], _u: &[f64; 0]) -> crate::models::StandardOutputs {
            crate::models::StandardOutputs::default()
        }
    }

    #[test]
    fn euler_on_a_real_mode_is_stable_up_to_two_over_lambda() {
        // λ = −50 1/s: Euler is stable for h ≤ 2/50 = 0.04 s (|1 + hλ| ≤ 1).
        let m = Linear { a: [[-50.0, 0.0], [0.0, -1.0]] };
        assert!(fixed_step_stability(&m, &[1.0, 1.0], &[], FixedStep::Euler, 0.039).is_none());
        let bad = fixed_step_stability(&m, &[1.0, 1.0], &[], FixedStep::Euler, 0.05).unwrap();
        assert!((bad.stable_step_s - 0.04).abs() < 1e-9, "{bad:?}");
        assert!((bad.mode_per_s.0 + 50.0).abs() < 1e-6);
        assert!((bad.growth_per_step - 1.5).abs() < 1e-6, "|1 − 2.5| = 1.5: {bad:?}");
    }

    #[test]
    fn rk4_on_a_real_mode_is_stable_to_the_published_bound() {
        // RK4's stability interval on the negative real axis ends at z ≈ −2.785293563405282
        // (the real root of 1 + z + z²/2 + z³/6 + z⁴/24 = 1 other than 0).
        let m = Linear { a: [[-100.0, 0.0], [0.0, -1.0]] };
        let bad = fixed_step_stability(&m, &[0.0, 0.0], &[], FixedStep::Rk4, 0.05).unwrap();
        assert!((bad.stable_step_s * 100.0 - 2.785293563405282).abs() < 1e-6, "{bad:?}");
    }

    #[test]
    fn an_oscillating_mode_needs_the_complex_stability_region() {
        // λ = −1 ± 20i: Euler needs |1 + hλ|² = (1 − h)² + 400h² ≤ 1, i.e. h ≤ 2/401.
        let m = Linear { a: [[-1.0, 20.0], [-20.0, -1.0]] };
        let bad = fixed_step_stability(&m, &[1.0, 0.0], &[], FixedStep::Euler, 0.01).unwrap();
        assert!((bad.stable_step_s - 2.0 / 401.0).abs() < 1e-9, "{bad:?}");
        assert!((bad.mode_per_s.1.abs() - 20.0).abs() < 1e-6);
        // A growing mode of the model itself is not the integrator's fault.
        let growing = Linear { a: [[3.0, 0.0], [0.0, 2.0]] };
        assert!(fixed_step_stability(&growing, &[1.0, 1.0], &[], FixedStep::Euler, 10.0).is_none());
    }
}
