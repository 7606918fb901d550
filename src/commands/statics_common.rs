//! Shared pieces of the quasi-static subcommands: the worked-solution text (`--explain`) and
//! JSON with an optional explanation.

use crate::output::fmt_num;
use anyhow::Result;
use serde::Serialize;
use vdyn::statics::{ContactLaw, PlanarProblem, PlanarSolution};

/// A number with its unit, for worked solutions.
pub fn q(x: f64, unit: &str) -> String {
    if unit.is_empty() { fmt_num(x) } else { format!("{} {unit}", fmt_num(x)) }
}

/// A signed term `+ a` / `− a` for a sum written out.
pub fn term(x: f64, text: &str) -> String {
    if x < 0.0 { format!(" − {text}") } else { format!(" + {text}") }
}

/// A worked solution, line by line.
#[derive(Debug, Default)]
pub struct Explain {
    lines: Vec<String>,
}

impl Explain {
    /// Adds a line.
    pub fn line(&mut self, text: impl Into<String>) -> &mut Self {
        self.lines.push(text.into());
        self
    }

    /// Adds a blank line.
    pub fn blank(&mut self) -> &mut Self {
        self.lines.push(String::new());
        self
    }

    /// The lines.
    pub fn lines(&self) -> &[String] {
        &self.lines
    }

    /// The text, one line each, ending with a blank line.
    pub fn render(&self) -> String {
        let mut s = String::from("Worked solution\n");
        for l in &self.lines {
            s.push_str("  ");
            s.push_str(l);
            s.push('\n');
        }
        s.push('\n');
        s
    }
}

/// Prints a result as JSON (with its `warnings` list, and `explanation` lines when asked) or as
/// the explanation then the table. The table should already carry the warnings in words
/// ([`crate::output::Table::warnings`]).
pub fn emit<T: Serialize>(
    json: bool,
    value: &T,
    explain: Option<&Explain>,
    table: String,
    warnings: &[String],
) -> Result<()> {
    super::sink::Sink::Terminal.emit(json, value, explain, table, warnings)
}

fn law_text(name: &str, law: &ContactLaw) -> String {
    match *law {
        ContactLaw::FreeRolling => format!("F_{name} = 0 (free-rolling)"),
        ContactLaw::Proportional { coefficient } if coefficient >= 0.0 => {
            format!("F_{name} = +{}·N_{name} (driven at the friction limit, F = μN)", fmt_num(coefficient))
        }
        ContactLaw::Proportional { coefficient } => {
            format!("F_{name} = −{}·N_{name} (braked at the friction limit, F = −μN)", fmt_num(-coefficient))
        }
        ContactLaw::LiftedOff => format!("N_{name} = F_{name} = 0 (lifted off: the tipping point)"),
        _ => format!("F_{name}: other law"),
    }
}

/// Writes out the three planar equilibrium equations of `p` with its numbers, and the solution.
/// `names` name the contacts (`f`, `r`).
pub fn explain_planar(e: &mut Explain, p: &PlanarProblem, s: &PlanarSolution, names: &[&str]) {
    let w = p.weight();
    let h = p.cg_height;
    e.line(format!("W = m g = {} × {} = {}", q(p.mass, "kg"), q(p.gravity, "m/s²"), q(w, "N")));
    if p.grade.angle != 0.0 {
        e.line(format!(
            "grade θ = {} ({}); sin θ = {}, cos θ = {}{}",
            q(p.grade.angle.to_degrees(), "deg"),
            if p.grade.angle > 0.0 { "uphill" } else { "downhill" },
            fmt_num(p.grade.sin),
            fmt_num(p.grade.cos),
            if p.grade.cos == 1.0 { " (small-angle: sin θ ≈ θ, cos θ ≈ 1)" } else { "" }
        ));
    }
    e.line(format!(
        "CG height h = {}; contacts at x = {} from the CG (+ forward)",
        q(h, "m"),
        p.contacts
            .iter()
            .zip(names)
            .map(|(c, n)| format!("{n}: {}", q(c.x, "m")))
            .collect::<Vec<_>>()
            .join(", ")
    ));
    e.line("Contact laws:");
    for (c, n) in p.contacts.iter().zip(names) {
        e.line(format!("  {}", law_text(n, &c.law)));
    }
    for l in &p.loads {
        e.line(format!(
            "External load: fx = {}, fz = {} (+ down) at x = {}, z = {} (+ down) from the CG; moment z·fx − x·fz = {}",
            q(l.fx, "N"),
            q(l.fz, "N"),
            q(l.x, "m"),
            q(l.z, "m"),
            q(l.z * l.fx - l.x * l.fz, "N·m")
        ));
    }
    let (mut fx, mut fz, mut ty) = (0.0, 0.0, 0.0);
    for l in &p.loads {
        fx += l.fx;
        fz += l.fz;
        ty += l.z * l.fx - l.x * l.fz;
    }
    let a_txt = match p.accel {
        Some(a) => q(a, "m/s²"),
        None => "aₓ".into(),
    };
    // ΣFx
    let mut sx = String::new();
    for (c, n) in p.contacts.iter().zip(names) {
        if let ContactLaw::Proportional { coefficient } = c.law {
            sx.push_str(&term(coefficient, &format!("{}·N_{n}", fmt_num(coefficient.abs()))));
        }
    }
    if p.lumped_traction {
        sx.push_str(" + T");
    }
    if fx != 0.0 {
        sx.push_str(&term(fx, &format!("{} (external loads)", q(fx.abs(), "N"))));
    }
    let gx = w * p.grade.sin;
    if gx != 0.0 {
        sx.push_str(&term(-gx, &format!("{} (W sin θ)", q(gx.abs(), "N"))));
    }
    let sx = if sx.is_empty() { "0".to_string() } else { sx.trim_start_matches(" + ").to_string() };
    e.line("Equilibrium (lecture: ΣFx = M aₓ, ΣFz = 0, ΣTy = Iyy α = 0; T = lumped tractive force at the ground):");
    e.line(format!("  ΣFx: {sx} = {} · {a_txt}", q(p.mass, "kg")));
    // ΣFz
    let mut nz: Vec<String> = Vec::new();
    for (c, n) in p.contacts.iter().zip(names) {
        if !matches!(c.law, ContactLaw::LiftedOff) {
            nz.push(format!("N_{n}"));
        }
    }
    e.line(format!(
        "  ΣFz: {} = W cos θ{} = {}",
        nz.join(" + "),
        if fz != 0.0 { term(fz, &q(fz.abs(), "N (external, down)")) } else { String::new() },
        q(w * p.grade.cos + fz, "N")
    ));
    // ΣTy about the CG
    let mut st = String::new();
    for (c, n) in p.contacts.iter().zip(names) {
        if matches!(c.law, ContactLaw::LiftedOff) {
            continue;
        }
        st.push_str(&term(c.x, &format!("{}·N_{n}", q(c.x.abs(), "m"))));
        if let ContactLaw::Proportional { coefficient } = c.law {
            st.push_str(&term(coefficient, &format!("{}·{}·N_{n}", q(h, "m"), fmt_num(coefficient.abs()))));
        }
    }
    if p.lumped_traction {
        st.push_str(&format!(" + {}·T", q(h, "m")));
    }
    if ty != 0.0 {
        st.push_str(&term(ty, &format!("{} (external loads, Σ z fx − x fz)", q(ty.abs(), "N·m"))));
    }
    e.line(format!(
        "  ΣTy about the CG (nose-up +; tangential forces act at the ground, h below the CG): {} = 0",
        st.trim_start_matches(" + ")
    ));
    e.line("Solving the 3×3 linear system:");
    for (i, n) in names.iter().enumerate() {
        e.line(format!("  N_{n} = {}", q(s.normal_loads[i], "N")));
    }
    e.line(format!("  aₓ = {} = {} g", q(s.accel, "m/s²"), fmt_num(s.accel / p.gravity)));
    if p.lumped_traction {
        e.line(format!("  T = {}", q(s.lumped_traction, "N")));
    }
    for i in &s.lift_off {
        e.line(format!("  N_{} < 0: impossible — the wheels there lift off (the vehicle tips)", names[*i]));
    }
}
