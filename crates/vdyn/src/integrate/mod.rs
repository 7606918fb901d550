//! Integrators for ẏ = f(t, y) on fixed-size state vectors: explicit Euler, classic RK4, and the
//! adaptive Dormand–Prince 5(4) pair with dense output and event location.
//!
//! # Conventions
//!
//! Time `t` in seconds; the state is any [`StateVector`] (`[f64; N]`), so every step is
//! monomorphised and allocation-free. The right-hand side is a closure `f(t, &y) -> ẏ`.
//!
//! # Methods
//!
//! - [`euler_step`]: y₁ = y₀ + h f(t₀, y₀), global order 1 (for teaching and checks).
//! - [`rk4_step`]: the classic four-stage Runge–Kutta method, global order 4 (Hairer, Nørsett,
//!   Wanner, *Solving ODEs I*, §II.1, Table 1.2 right).
//! - [`Dopri5`]: Dormand & Prince, "A family of embedded Runge–Kutta formulae", J. Comp. Appl.
//!   Math. 6 (1980); 5th-order solution with a 4th-order embedded error estimate, FSAL, step-size
//!   control h_new = h · clamp(0.9 · err^(−1/5), 0.2, 10) on the weighted RMS norm
//!   err = √(mean((e_i / (atol + rtol · max(|y₀ᵢ|, |y₁ᵢ|)))²)) (Hairer I, §II.4, eq. 4.11), and
//!   Hairer's 4th-order continuous extension for dense output (Hairer I, §II.6, `contd5`).
//!
//! Event location ([`locate_event`]) brackets a sign change of g(t, y) over one step and refines
//! it on the step's interpolant by the Illinois variant of regula falsi.
//!
//! Why our own: `DESIGN.md` records the measurement (lower per-step overhead than the crates, a
//! step-by-step API, no stored history).

use crate::models::StateVector;

/// Errors of the integrators.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum IntegrateError {
    /// The adaptive step fell below the smallest allowed step.
    #[error(
        "step size {step} s at t = {time} s fell below the minimum {min_step} s (stiff or singular right-hand side?)"
    )]
    StepSizeTooSmall {
        /// Time where it happened [s].
        time: f64,
        /// The rejected step [s].
        step: f64,
        /// The minimum step [s].
        min_step: f64,
    },
    /// The right-hand side returned NaN or infinity.
    #[error("the state became non-finite at t = {time} s (component {component})")]
    NonFinite {
        /// Time where it happened [s].
        time: f64,
        /// Index of the first non-finite component.
        component: usize,
    },
    /// A tolerance or step is not positive and finite.
    #[error("invalid integrator setting `{name}` = {value}: expected {expected}")]
    InvalidSetting {
        /// The setting's name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What was expected.
        expected: &'static str,
    },
    /// A method name that is none of the known ones.
    #[error("`{name}` is not one of {expected}")]
    UnknownMethod {
        /// The name given.
        name: String,
        /// The known names.
        expected: &'static str,
    },
    /// Too many steps.
    #[error("more than {max_steps} steps before t = {time} s")]
    TooManySteps {
        /// Time reached [s].
        time: f64,
        /// The step limit.
        max_steps: usize,
    },
}

/// A right-hand side ẏ = f(t, y). Every closure `FnMut(f64, &S) -> S` is one; a struct with an
/// `#[inline(always)]` [`RightHandSide::eval`] guarantees that the model is inlined into each
/// stage (the simulation engine uses one: closures are inlined at the compiler's discretion).
pub trait RightHandSide<S> {
    /// ẏ at (t, y).
    fn eval(&mut self, t: f64, y: &S) -> S;
}

impl<S, F: FnMut(f64, &S) -> S> RightHandSide<S> for F {
    #[inline(always)]
    fn eval(&mut self, t: f64, y: &S) -> S {
        self(t, y)
    }
}

#[inline]
fn axpy<S: StateVector>(y: &S, terms: &[(f64, &S)]) -> S {
    let mut out = *y;
    for (c, k) in terms {
        for (o, ki) in out.as_mut().iter_mut().zip(k.as_ref()) {
            *o += c * ki;
        }
    }
    out
}

fn check_finite<S: StateVector>(t: f64, y: &S) -> Result<(), IntegrateError> {
    match y.as_ref().iter().position(|v| !v.is_finite()) {
        Some(component) => Err(IntegrateError::NonFinite { time: t, component }),
        None => Ok(()),
    }
}

/// One explicit Euler step: y₁ = y₀ + h f(t₀, y₀).
#[inline(always)]
pub fn euler_step<S: StateVector>(f: &mut impl RightHandSide<S>, t: f64, y: &S, h: f64) -> S {
    let k1 = f.eval(t, y);
    axpy(y, &[(h, &k1)])
}

/// [`euler_step`] with ẏ₀ = f(t, y) already known (no evaluation of f at all).
#[inline]
pub fn euler_step_from<S: StateVector>(y: &S, k1: &S, h: f64) -> S {
    axpy(y, &[(h, k1)])
}

/// One classic RK4 step: k₁ = f(t, y), k₂ = f(t + h/2, y + h k₁/2), k₃ = f(t + h/2, y + h k₂/2),
/// k₄ = f(t + h, y + h k₃), y₁ = y + h (k₁ + 2k₂ + 2k₃ + k₄)/6.
#[inline(always)]
pub fn rk4_step<S: StateVector>(f: &mut impl RightHandSide<S>, t: f64, y: &S, h: f64) -> S {
    let k1 = f.eval(t, y);
    rk4_step_from(f, t, y, &k1, h)
}

/// [`rk4_step`] with its first stage k₁ = f(t, y) already known: a stepping loop that needs
/// f(t₁, y₁) anyway (for dense output or events) passes it on as the next step's k₁, so that
/// each step costs four evaluations of f, not five.
#[inline(always)]
pub fn rk4_step_from<S: StateVector>(f: &mut impl RightHandSide<S>, t: f64, y: &S, k1: &S, h: f64) -> S {
    let k1 = *k1;
    let k2 = f.eval(t + 0.5 * h, &axpy(y, &[(0.5 * h, &k1)]));
    let k3 = f.eval(t + 0.5 * h, &axpy(y, &[(0.5 * h, &k2)]));
    let k4 = f.eval(t + h, &axpy(y, &[(h, &k3)]));
    // y + h/6 (k₁ + 2k₂ + 2k₃ + k₄), in this order: the textbook's (and CommonRoad's) rounding.
    let mut out = *y;
    let sixth = h / 6.0;
    for (i, o) in out.as_mut().iter_mut().enumerate() {
        let (a, b, c, d) = (k1.as_ref()[i], k2.as_ref()[i], k3.as_ref()[i], k4.as_ref()[i]);
        *o += sixth * (a + 2.0 * b + 2.0 * c + d);
    }
    out
}

/// The cubic Hermite interpolant between (t₀, y₀, ẏ₀) and (t₁, y₁, ẏ₁), third order accurate;
/// the dense output of the fixed-step methods.
pub fn hermite<S: StateVector>(t0: f64, y0: &S, d0: &S, t1: f64, y1: &S, d1: &S, t: f64) -> S {
    let h = t1 - t0;
    if h == 0.0 {
        return *y0;
    }
    let s = (t - t0) / h;
    let h00 = (1.0 + 2.0 * s) * (1.0 - s) * (1.0 - s);
    let h10 = s * (1.0 - s) * (1.0 - s);
    let h01 = s * s * (3.0 - 2.0 * s);
    let h11 = s * s * (s - 1.0);
    let mut out = S::zeros();
    for i in 0..S::LEN {
        out.as_mut()[i] =
            h00 * y0.as_ref()[i] + h10 * h * d0.as_ref()[i] + h01 * y1.as_ref()[i] + h11 * h * d1.as_ref()[i];
    }
    out
}

/// The integration method of a run: the fixed-step methods [`Method::Euler`] and
/// [`Method::Rk4`], or the error-controlled [`Method::Dopri5`]. Each runs as a [`Stepper`]
/// ([`FixedStepper`], [`Dopri5`]); [`Method::fixed`] names the fixed-step ones.
///
/// Names (`FromStr`, `Display`, JSON): `euler`, `rk4`, `dopri5`.
///
/// ```
/// use vdyn::integrate::{FixedStep, Method};
/// let m: Method = "dopri5".parse()?;
/// assert_eq!((m, m.to_string(), m.fixed()), (Method::Dopri5, "dopri5".to_string(), None));
/// assert_eq!("rk4".parse::<Method>()?.fixed(), Some(FixedStep::Rk4));
/// assert!("rk5".parse::<Method>().unwrap_err().to_string().contains("euler, rk4, dopri5"));
/// # Ok::<(), vdyn::integrate::IntegrateError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Explicit Euler, fixed step.
    Euler,
    /// Classic RK4, fixed step (the default).
    #[default]
    Rk4,
    /// Adaptive Dormand–Prince 5(4), output on the dense-output interpolant.
    Dopri5,
}

impl Method {
    /// The names, for help texts and errors.
    pub const NAMES: &'static str = "euler, rk4, dopri5";

    /// Every method, in the order of [`Method::NAMES`].
    pub const ALL: [Method; 3] = [Method::Euler, Method::Rk4, Method::Dopri5];

    /// The name: `euler`, `rk4` or `dopri5`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Euler => "euler",
            Method::Rk4 => "rk4",
            Method::Dopri5 => "dopri5",
        }
    }

    /// The fixed-step method this is, or `None` for the adaptive DOPRI5.
    pub fn fixed(self) -> Option<FixedStep> {
        match self {
            Method::Euler => Some(FixedStep::Euler),
            Method::Rk4 => Some(FixedStep::Rk4),
            Method::Dopri5 => None,
        }
    }
}

impl std::str::FromStr for Method {
    type Err = IntegrateError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Method::ALL
            .into_iter()
            .find(|m| m.name() == s.trim())
            .ok_or_else(|| IntegrateError::UnknownMethod { name: s.to_string(), expected: Method::NAMES })
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl From<FixedStep> for Method {
    fn from(m: FixedStep) -> Method {
        match m {
            FixedStep::Euler => Method::Euler,
            FixedStep::Rk4 => Method::Rk4,
        }
    }
}

/// A fixed-step method: classic RK4 (the default) or explicit Euler. The stepping loops of the
/// run engine and of [`crate::batch`] take one and step with [`FixedStep::step`] or
/// [`FixedStep::step_from`], which inline into the loop; [`FixedStepper`] runs one as a
/// [`Stepper`].
///
/// Names (`FromStr`, `Display`): `euler`, `rk4`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FixedStep {
    /// Classic RK4 (the default), as `vdyn simulate`'s `rk4`.
    #[default]
    Rk4,
    /// Explicit Euler.
    Euler,
}

impl FixedStep {
    /// Parses `rk4` or `euler`.
    pub fn parse(name: &str) -> Option<Self> {
        match name {
            "rk4" => Some(FixedStep::Rk4),
            "euler" => Some(FixedStep::Euler),
            _ => None,
        }
    }

    /// The name: `rk4` or `euler`.
    pub fn name(self) -> &'static str {
        Method::from(self).name()
    }

    /// |R(z)| of the method's stability function at z = hλ: the factor by which one step
    /// multiplies the solution of ẋ = λx. R(z) = 1 + z for Euler, R(z) = 1 + z + z²/2 + z³/6 +
    /// z⁴/24 for the classic RK4 (Hairer & Wanner, *Solving ODEs II*, sec. IV.2).
    pub fn amplification(self, z: nalgebra::Complex<f64>) -> f64 {
        let one = nalgebra::Complex::new(1.0, 0.0);
        match self {
            FixedStep::Euler => (one + z).norm(),
            FixedStep::Rk4 => (one + z * (one + z * (0.5 + z * (1.0 / 6.0 + z / 24.0)))).norm(),
        }
    }

    /// One step of `h` from (t, y): [`rk4_step`] or [`euler_step`].
    #[inline(always)]
    pub fn step<S: StateVector>(self, f: &mut impl RightHandSide<S>, t: f64, y: &S, h: f64) -> S {
        match self {
            FixedStep::Rk4 => rk4_step(f, t, y, h),
            FixedStep::Euler => euler_step(f, t, y, h),
        }
    }

    /// One step of `h` from (t, y) with k₁ = f(t, y) known: [`rk4_step_from`] or
    /// [`euler_step_from`].
    #[inline(always)]
    pub fn step_from<S: StateVector>(
        self,
        f: &mut impl RightHandSide<S>,
        t: f64,
        y: &S,
        k1: &S,
        h: f64,
    ) -> S {
        match self {
            FixedStep::Rk4 => rk4_step_from(f, t, y, k1, h),
            FixedStep::Euler => euler_step_from(y, k1, h),
        }
    }
}

impl std::str::FromStr for FixedStep {
    type Err = IntegrateError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        FixedStep::parse(s.trim())
            .ok_or_else(|| IntegrateError::UnknownMethod { name: s.to_string(), expected: "euler, rk4" })
    }
}

impl std::fmt::Display for FixedStep {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The fixed-step grid from `t0` to `t_end`: steps of exactly `h` but the last, which lands on
/// `t_end` (see [`fixed_step_count`]). Step `i` (from 0) ends at t₀ + (i + 1) h, the last at
/// `t_end`; every fixed-step loop of vdyn takes its times from here, so that they agree to the bit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedGrid {
    /// Start [s].
    pub t0: f64,
    /// End [s].
    pub t_end: f64,
    /// Step [s].
    pub h: f64,
    /// Number of steps.
    pub n: usize,
}

impl FixedGrid {
    /// The grid of steps `h` over [t0, t_end].
    pub fn new(t0: f64, t_end: f64, h: f64) -> FixedGrid {
        FixedGrid { t0, t_end, h, n: fixed_step_count(t_end - t0, h) }
    }

    /// The end time of step `i` (from 0): t₀ + (i + 1) h, or `t_end` for the last step.
    #[inline(always)]
    pub fn end_of(&self, i: usize) -> f64 {
        if i + 1 >= self.n { self.t_end } else { self.t0 + (i + 1) as f64 * self.h }
    }

    /// Steps along the grid from `y0` with `method`, calling `after(i, t, y)` after each step
    /// `i` with its end (t, y); `after` returning `Break` ends the loop there. Returns the last
    /// state reached and the number of steps taken.
    ///
    /// The plain loop of vdyn's fixed-step runs (no event location, no dense output): the state
    /// stays in registers, four evaluations of f per RK4 step.
    ///
    /// # Errors
    ///
    /// `Err(b)` with the value `after` broke with.
    ///
    /// ```
    /// use std::ops::ControlFlow;
    /// use vdyn::integrate::{FixedGrid, FixedStep};
    /// // ẏ = 1 from y = 0 by Euler (exact): stop where y first exceeds 0.25.
    /// let grid = FixedGrid::new(0.0, 1.0, 0.1);
    /// let first_above =
    ///     grid.run(&mut |_t, _y: &[f64; 1]| [1.0], [0.0], FixedStep::Euler, |i, t, y, _, _| {
    ///         if y[0] > 0.25 { ControlFlow::Break((i, t)) } else { ControlFlow::Continue(()) }
    ///     });
    /// let (i, t) = first_above.unwrap_err();
    /// assert_eq!(i, 2);
    /// assert!((t - 0.3).abs() < 1e-15);
    /// ```
    #[inline(always)]
    pub fn run<S: StateVector, B>(
        &self,
        f: &mut impl RightHandSide<S>,
        y0: S,
        method: FixedStep,
        mut after: impl FnMut(usize, f64, &S, f64, &S) -> std::ops::ControlFlow<B>,
    ) -> Result<(S, usize), B> {
        let (mut t, mut y) = (self.t0, y0);
        for i in 0..self.n {
            let t1 = self.end_of(i);
            // Every step is exactly h but the last, which lands on t_end.
            let h = if i + 1 == self.n { t1 - t } else { self.h };
            let y1 = method.step(f, t, &y, h);
            if let std::ops::ControlFlow::Break(b) = after(i, t1, &y1, t, &y) {
                return Err(b);
            }
            t = t1;
            y = y1;
        }
        Ok((y, self.n))
    }
}

/// Fixed-step integration from `t0` to `t_end` with steps of `h` (the last one shortened to land
/// exactly on `t_end`) by `method`. Returns the final state.
///
/// ```
/// use vdyn::integrate::{FixedStep, integrate_fixed};
/// // ẏ = −y from y(0) = 1: y(1) = e⁻¹, RK4's error at h = 0.01 is far below 1e-9.
/// let y = integrate_fixed(&mut |_t, y: &[f64; 1]| [-y[0]], 0.0, [1.0], 1.0, 0.01, FixedStep::Rk4);
/// assert!((y[0] - (-1.0f64).exp()).abs() < 1e-9);
/// ```
pub fn integrate_fixed<S: StateVector>(
    f: &mut impl RightHandSide<S>,
    t0: f64,
    y0: S,
    t_end: f64,
    h: f64,
    method: FixedStep,
) -> S {
    let grid = FixedGrid::new(t0, t_end, h);
    match grid.run(f, y0, method, |_, _, _, _, _| std::ops::ControlFlow::<()>::Continue(())) {
        Ok((y, _)) => y,
        Err(()) => y0,
    }
}

/// A time-stepping method in the manner of an ODE solver object: it holds (t, y) and its stop
/// time, [`Stepper::step`] takes one accepted step (never past the stop time), and
/// [`Stepper::interpolate`] evaluates the solution anywhere in the last step, so that output
/// times and event times need not be step times.
///
/// [`FixedStepper`] (Euler, RK4, with the cubic Hermite interpolant) and [`Dopri5`] (its
/// 4th-order continuous extension) implement it; the run engine drives either through one loop.
pub trait Stepper<S: StateVector> {
    /// Current time [s].
    fn t(&self) -> f64;
    /// Current state.
    fn y(&self) -> &S;
    /// Start of the last step [s] (the start time before the first step).
    fn t_prev(&self) -> f64;
    /// State at the start of the last step.
    fn y_prev(&self) -> &S;
    /// The stop time [s]: no step goes past it.
    fn t_stop(&self) -> f64;
    /// Steps taken so far.
    fn steps(&self) -> usize;
    /// Takes one step towards the stop time. A fixed-step method may return a non-finite state
    /// (the caller checks it, so that its error can name the state); DOPRI5 never accepts one.
    ///
    /// # Errors
    ///
    /// The adaptive method's [`IntegrateError`]s (step size underflow, too many steps).
    fn step(&mut self, f: &mut impl RightHandSide<S>) -> Result<(), IntegrateError>;
    /// The solution at `t` in [`Stepper::t_prev`], [`Stepper::t`]; exactly [`Stepper::y`] at
    /// t = [`Stepper::t`].
    fn interpolate(&self, t: f64) -> S;
    /// True when the stop time is reached.
    fn done(&self) -> bool {
        self.t() >= self.t_stop()
    }
}

/// A fixed-step method ([`FixedStep`]) on a [`FixedGrid`] as a [`Stepper`]: each step also
/// evaluates f at its end, which is the next step's first stage (four evaluations per RK4 step)
/// and the end slope of the cubic Hermite interpolant ([`hermite`], third order) used for output
/// and events between steps.
#[derive(Debug, Clone)]
pub struct FixedStepper<S: StateVector> {
    method: FixedStep,
    grid: FixedGrid,
    i: usize,
    t: f64,
    y: S,
    dy: S,
    t_prev: f64,
    y_prev: S,
    dy_prev: S,
}

impl<S: StateVector> FixedStepper<S> {
    /// Starts `method` at (t0, y0) on steps of `h` to `t_end` (evaluating f once, at t0).
    ///
    /// ```
    /// use vdyn::integrate::{FixedStep, FixedStepper, Stepper};
    /// // ẏ = −y from y(0) = 1 to t = 1 in steps of 0.1: y = e^(−t) at the steps and between them.
    /// let mut f = |_t: f64, y: &[f64; 1]| [-y[0]];
    /// let mut s = FixedStepper::new(&mut f, FixedStep::Rk4, 0.0, [1.0], 1.0, 0.1);
    /// while !s.done() {
    ///     s.step(&mut f)?;
    ///     let mid = 0.5 * (s.t_prev() + s.t());
    ///     assert!((s.interpolate(mid)[0] - (-mid).exp()).abs() < 1e-6);
    /// }
    /// assert_eq!((s.t(), s.steps()), (1.0, 10));
    /// assert!((s.y()[0] - (-1.0f64).exp()).abs() < 1e-6);
    /// # Ok::<(), vdyn::integrate::IntegrateError>(())
    /// ```
    pub fn new(f: &mut impl RightHandSide<S>, method: FixedStep, t0: f64, y0: S, t_end: f64, h: f64) -> Self {
        let dy = f.eval(t0, &y0);
        Self {
            method,
            grid: FixedGrid::new(t0, t_end, h),
            i: 0,
            t: t0,
            y: y0,
            dy,
            t_prev: t0,
            y_prev: y0,
            dy_prev: dy,
        }
    }

    /// The grid it steps on.
    pub fn grid(&self) -> &FixedGrid {
        &self.grid
    }
}

impl<S: StateVector> Stepper<S> for FixedStepper<S> {
    fn t(&self) -> f64 {
        self.t
    }
    fn y(&self) -> &S {
        &self.y
    }
    fn t_prev(&self) -> f64 {
        self.t_prev
    }
    fn y_prev(&self) -> &S {
        &self.y_prev
    }
    fn t_stop(&self) -> f64 {
        self.grid.t_end
    }
    fn steps(&self) -> usize {
        self.i
    }
    fn done(&self) -> bool {
        self.i >= self.grid.n
    }

    #[inline(always)]
    fn step(&mut self, f: &mut impl RightHandSide<S>) -> Result<(), IntegrateError> {
        if self.i >= self.grid.n {
            return Ok(());
        }
        let t1 = self.grid.end_of(self.i);
        let h = if self.i + 1 == self.grid.n { t1 - self.t } else { self.grid.h };
        // dy = f(t, y) is known from the previous step (FSAL): four evaluations per RK4 step.
        let y1 = self.method.step_from(f, self.t, &self.y, &self.dy, h);
        (self.t_prev, self.y_prev, self.dy_prev) = (self.t, self.y, self.dy);
        self.t = t1;
        self.y = y1;
        // A non-finite state is the caller's to report; f is not evaluated there.
        if y1.as_ref().iter().all(|v| v.is_finite()) {
            self.dy = f.eval(t1, &y1);
        }
        self.i += 1;
        Ok(())
    }

    fn interpolate(&self, t: f64) -> S {
        if t == self.t {
            return self.y;
        }
        hermite(self.t_prev, &self.y_prev, &self.dy_prev, self.t, &self.y, &self.dy, t)
    }
}

/// Number of fixed steps of size `h` that cover `span`, the last possibly shortened; a remainder
/// below 1e-9 h is absorbed so that round-off never adds a sliver step.
pub fn fixed_step_count(span: f64, h: f64) -> usize {
    if span <= 0.0 || h <= 0.0 {
        return 0;
    }
    let n = (span / h - 1e-9).ceil();
    n.max(1.0) as usize
}

// Dormand–Prince 5(4) coefficients (Hairer I, Table II.5.2).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output (Hairer's `contd5`).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Settings of the adaptive integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dopri5Settings {
    /// Relative tolerance (per component).
    pub rtol: f64,
    /// Absolute tolerance (per component, in the state's units).
    pub atol: f64,
    /// Largest step [s].
    pub max_step: f64,
    /// Smallest step before giving up [s].
    pub min_step: f64,
    /// First trial step [s]; `None` picks one from the tolerances (Hairer I, §II.4).
    pub first_step: Option<f64>,
    /// Step limit per call of [`Dopri5::advance_to`].
    pub max_steps: usize,
}

impl Default for Dopri5Settings {
    fn default() -> Self {
        Self {
            rtol: 1e-6,
            atol: 1e-8,
            max_step: f64::INFINITY,
            min_step: 1e-12,
            first_step: None,
            max_steps: 1_000_000,
        }
    }
}

impl Dopri5Settings {
    /// Checks that tolerances and steps are positive.
    pub fn validate(&self) -> Result<(), IntegrateError> {
        let bad = |name, value, expected| Err(IntegrateError::InvalidSetting { name, value, expected });
        if !(self.rtol > 0.0 && self.rtol.is_finite()) {
            return bad("rtol", self.rtol, "a positive number");
        }
        if !(self.atol > 0.0 && self.atol.is_finite()) {
            return bad("atol", self.atol, "a positive number");
        }
        if self.max_step.is_nan() || self.max_step <= 0.0 {
            return bad("max_step", self.max_step, "a positive time");
        }
        Ok(())
    }
}

/// The adaptive Dormand–Prince 5(4) integrator, stepped one accepted step at a time.
///
/// After each [`Dopri5::step`], [`Dopri5::dense`] interpolates anywhere in the last step
/// [`Dopri5::t_prev`], [`Dopri5::t`] with 4th-order accuracy.
#[derive(Debug, Clone)]
pub struct Dopri5<S: StateVector> {
    settings: Dopri5Settings,
    t: f64,
    y: S,
    k1: S,
    h: f64,
    t_prev: f64,
    // Dense-output coefficients of the last accepted step.
    r1: S,
    r2: S,
    r3: S,
    r4: S,
    r5: S,
    h_last: f64,
    // The stop time of the `Stepper` interface.
    t_stop: f64,
    /// Accepted steps so far.
    pub accepted: usize,
    /// Rejected steps so far.
    pub rejected: usize,
    /// Right-hand-side evaluations so far.
    pub evaluations: usize,
}

impl<S: StateVector> Dopri5<S> {
    /// Starts at (t0, y0).
    pub fn new(
        f: &mut impl RightHandSide<S>,
        t0: f64,
        y0: S,
        settings: Dopri5Settings,
    ) -> Result<Self, IntegrateError> {
        settings.validate()?;
        check_finite(t0, &y0)?;
        let k1 = f.eval(t0, &y0);
        check_finite(t0, &k1)?;
        let h = match settings.first_step {
            Some(h) => h,
            None => {
                // Hairer I, §II.4 "starting step size", simplified: h = 0.01 ‖y‖/‖f‖.
                let mut d0: f64 = 0.0;
                let mut d1: f64 = 0.0;
                for (yi, fi) in y0.as_ref().iter().zip(k1.as_ref()) {
                    let sc = settings.atol + settings.rtol * yi.abs();
                    d0 += (yi / sc).powi(2);
                    d1 += (fi / sc).powi(2);
                }
                let n = S::LEN.max(1) as f64;
                let (d0, d1) = ((d0 / n).sqrt(), (d1 / n).sqrt());
                if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 }
            }
        }
        .min(settings.max_step);
        Ok(Self {
            settings,
            t: t0,
            y: y0,
            k1,
            h,
            t_prev: t0,
            r1: y0,
            r2: S::zeros(),
            r3: S::zeros(),
            r4: S::zeros(),
            r5: S::zeros(),
            h_last: 0.0,
            t_stop: f64::INFINITY,
            accepted: 0,
            rejected: 0,
            evaluations: 1,
        })
    }

    /// The same integrator with the stop time `t_stop` of its [`Stepper`] interface (no stop
    /// time by default; [`Dopri5::step`] takes its own).
    ///
    /// ```
    /// use vdyn::integrate::{Dopri5, Dopri5Settings, Stepper};
    /// // ẍ = −x from x = 1, ẋ = 0: x = cos t, on the dense output at t = 0.25, 0.5, …
    /// let mut f = |_t: f64, y: &[f64; 2]| [y[1], -y[0]];
    /// let tight = Dopri5Settings { rtol: 1e-9, atol: 1e-12, ..Default::default() };
    /// let mut d = Dopri5::new(&mut f, 0.0, [1.0, 0.0], tight)?.until(3.0);
    /// let mut k = 1;
    /// while !d.done() {
    ///     Stepper::step(&mut d, &mut f)?;
    ///     while 0.25 * k as f64 <= d.t() {
    ///         let t = 0.25 * k as f64;
    ///         assert!((d.interpolate(t)[0] - t.cos()).abs() < 1e-7);
    ///         k += 1;
    ///     }
    /// }
    /// assert_eq!((d.t(), k), (3.0, 13));
    /// # Ok::<(), vdyn::integrate::IntegrateError>(())
    /// ```
    pub fn until(self, t_stop: f64) -> Self {
        Self { t_stop, ..self }
    }

    /// Current time [s].
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Start of the last accepted step [s].
    pub fn t_prev(&self) -> f64 {
        self.t_prev
    }

    /// Current state.
    pub fn y(&self) -> &S {
        &self.y
    }

    /// Derivative at the current state (first stage of the next step).
    pub fn dy(&self) -> &S {
        &self.k1
    }

    /// Takes one accepted step, never past `t_stop`. Returns the new time.
    pub fn step(&mut self, f: &mut impl RightHandSide<S>, t_stop: f64) -> Result<f64, IntegrateError> {
        let s = self.settings;
        let mut reject_streak = false;
        loop {
            let remaining = t_stop - self.t;
            if remaining <= 0.0 {
                return Ok(self.t);
            }
            let mut h = self.h.min(s.max_step);
            let last = h >= remaining * (1.0 - 1e-12);
            if last {
                h = remaining;
            }
            if h < s.min_step && !last {
                return Err(IntegrateError::StepSizeTooSmall { time: self.t, step: h, min_step: s.min_step });
            }
            let (t, y, k1) = (self.t, self.y, self.k1);
            let k2 = f.eval(t + C2 * h, &axpy(&y, &[(h * A21, &k1)]));
            let k3 = f.eval(t + C3 * h, &axpy(&y, &[(h * A31, &k1), (h * A32, &k2)]));
            let k4 = f.eval(t + C4 * h, &axpy(&y, &[(h * A41, &k1), (h * A42, &k2), (h * A43, &k3)]));
            let k5 = f.eval(
                t + C5 * h,
                &axpy(&y, &[(h * A51, &k1), (h * A52, &k2), (h * A53, &k3), (h * A54, &k4)]),
            );
            let k6 = f.eval(
                t + h,
                &axpy(&y, &[(h * A61, &k1), (h * A62, &k2), (h * A63, &k3), (h * A64, &k4), (h * A65, &k5)]),
            );
            let y1 =
                axpy(&y, &[(h * A71, &k1), (h * A73, &k3), (h * A74, &k4), (h * A75, &k5), (h * A76, &k6)]);
            let t1 = if last { t_stop } else { t + h };
            let k7 = f.eval(t1, &y1);
            self.evaluations += 6;
            let mut sum = 0.0;
            let mut finite = true;
            for i in 0..S::LEN {
                let e = h
                    * (E1 * k1.as_ref()[i]
                        + E3 * k3.as_ref()[i]
                        + E4 * k4.as_ref()[i]
                        + E5 * k5.as_ref()[i]
                        + E6 * k6.as_ref()[i]
                        + E7 * k7.as_ref()[i]);
                let sc = s.atol + s.rtol * y.as_ref()[i].abs().max(y1.as_ref()[i].abs());
                sum += (e / sc).powi(2);
                finite &= y1.as_ref()[i].is_finite() && k7.as_ref()[i].is_finite();
            }
            let err = (sum / S::LEN.max(1) as f64).sqrt();
            if !finite || !err.is_finite() {
                // Halve and retry; a right-hand side that is non-finite everywhere ends in StepSizeTooSmall.
                self.h = 0.25 * h;
                self.rejected += 1;
                if self.h < s.min_step {
                    check_finite(t1, &y1)?;
                    check_finite(t1, &k7)?;
                    return Err(IntegrateError::StepSizeTooSmall {
                        time: t,
                        step: self.h,
                        min_step: s.min_step,
                    });
                }
                continue;
            }
            let fac = if err == 0.0 { 10.0 } else { (0.9 * err.powf(-0.2)).clamp(0.2, 10.0) };
            if err <= 1.0 {
                // Dense-output coefficients.
                let mut r2 = S::zeros();
                let mut r3 = S::zeros();
                let mut r4 = S::zeros();
                let mut r5 = S::zeros();
                for i in 0..S::LEN {
                    let dy = y1.as_ref()[i] - y.as_ref()[i];
                    let bspl = h * k1.as_ref()[i] - dy;
                    r2.as_mut()[i] = dy;
                    r3.as_mut()[i] = bspl;
                    r4.as_mut()[i] = dy - h * k7.as_ref()[i] - bspl;
                    r5.as_mut()[i] = h
                        * (D1 * k1.as_ref()[i]
                            + D3 * k3.as_ref()[i]
                            + D4 * k4.as_ref()[i]
                            + D5 * k5.as_ref()[i]
                            + D6 * k6.as_ref()[i]
                            + D7 * k7.as_ref()[i]);
                }
                self.r1 = y;
                self.r2 = r2;
                self.r3 = r3;
                self.r4 = r4;
                self.r5 = r5;
                self.h_last = t1 - t;
                self.t_prev = t;
                self.t = t1;
                self.y = y1;
                self.k1 = k7;
                self.accepted += 1;
                // No growth right after a rejection (Hairer's safeguard).
                let fac = if reject_streak { fac.min(1.0) } else { fac };
                if !last || fac < 1.0 {
                    self.h = h * fac;
                }
                return Ok(t1);
            }
            self.rejected += 1;
            reject_streak = true;
            self.h = h * fac;
            if self.h < s.min_step {
                return Err(IntegrateError::StepSizeTooSmall { time: t, step: self.h, min_step: s.min_step });
            }
        }
    }

    /// The dense output at `t` inside the last accepted step (4th order).
    pub fn dense(&self, t: f64) -> S {
        if self.h_last == 0.0 {
            return self.y;
        }
        let th = (t - self.t_prev) / self.h_last;
        let th1 = 1.0 - th;
        let mut out = S::zeros();
        for i in 0..S::LEN {
            out.as_mut()[i] = self.r1.as_ref()[i]
                + th * (self.r2.as_ref()[i]
                    + th1 * (self.r3.as_ref()[i] + th * (self.r4.as_ref()[i] + th1 * self.r5.as_ref()[i])));
        }
        out
    }

    /// Steps until `t_end` is reached exactly. Returns the final state.
    pub fn advance_to(&mut self, f: &mut impl RightHandSide<S>, t_end: f64) -> Result<S, IntegrateError> {
        let mut n = 0;
        while self.t < t_end {
            self.step(f, t_end)?;
            n += 1;
            if n > self.settings.max_steps {
                return Err(IntegrateError::TooManySteps {
                    time: self.t,
                    max_steps: self.settings.max_steps,
                });
            }
        }
        Ok(self.y)
    }
}

impl<S: StateVector> Stepper<S> for Dopri5<S> {
    fn t(&self) -> f64 {
        self.t
    }
    fn y(&self) -> &S {
        &self.y
    }
    fn t_prev(&self) -> f64 {
        self.t_prev
    }
    fn y_prev(&self) -> &S {
        // The dense output's constant term is the state at the start of the last step.
        &self.r1
    }
    fn t_stop(&self) -> f64 {
        self.t_stop
    }
    fn steps(&self) -> usize {
        self.accepted
    }

    /// One accepted step towards [`Dopri5::until`]'s stop time, then the step limit
    /// ([`Dopri5Settings::max_steps`]).
    fn step(&mut self, f: &mut impl RightHandSide<S>) -> Result<(), IntegrateError> {
        Dopri5::step(self, f, self.t_stop)?;
        if self.accepted > self.settings.max_steps {
            return Err(IntegrateError::TooManySteps { time: self.t, max_steps: self.settings.max_steps });
        }
        Ok(())
    }

    fn interpolate(&self, t: f64) -> S {
        if t == self.t { self.y } else { self.dense(t) }
    }
}

/// Finds the time in [t0, t1] where the event function `g` changes sign, given g(t0) = g0 and
/// g(t1) = g1 of opposite signs (or g1 = 0) and an interpolant `y(t)` over the step. Illinois
/// regula falsi to `tol` seconds. Returns the event time.
pub fn locate_event<S: StateVector>(
    interp: impl Fn(f64) -> S,
    g: impl Fn(f64, &S) -> f64,
    (t0, g0): (f64, f64),
    (t1, g1): (f64, f64),
    tol: f64,
) -> f64 {
    let (mut a, mut fa, mut b, mut fb) = (t0, g0, t1, g1);
    if fb == 0.0 {
        return b;
    }
    let mut side = 0i8;
    for _ in 0..100 {
        if (b - a).abs() <= tol {
            break;
        }
        let c = (a * fb - b * fa) / (fb - fa);
        let c = if c.is_finite() && c > a.min(b) && c < a.max(b) { c } else { 0.5 * (a + b) };
        let fc = g(c, &interp(c));
        if fc == 0.0 {
            return c;
        }
        if (fc > 0.0) == (fb > 0.0) {
            b = c;
            fb = fc;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        } else {
            a = c;
            fa = fc;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        }
    }
    // The first time at or after the sign change, within tol.
    b
}

#[cfg(test)]
mod tests;
