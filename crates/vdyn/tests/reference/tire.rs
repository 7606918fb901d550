//! The tire models against independent oracles: a second evaluation of MF 6.1 written here from
//! the book, closed forms, symmetries, the brush model integrated over its contact patch, the
//! two PAC2002 variants, and every shipped property file over a grid.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "tests fail loudly on broken fixtures")]

use std::collections::HashMap;
use std::path::PathBuf;
use vdyn::tire::magic_formula::TireSide;
use vdyn::tire::pac2002::{self, CommonRoadPac2002};
use vdyn::tire::{Brush, Clamped, Fiala, MagicFormula, MfVersion, TirFile, TireInput, TireModel};

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../data/tires").join(name)
}

fn tire(name: &str) -> MagicFormula {
    let bytes = std::fs::read(data(name)).unwrap();
    MagicFormula::from_tir(&TirFile::parse_bytes(&bytes, name).unwrap()).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1.0)
}

/// A second, independent evaluation of the MF 6.1 steady-state forces, transcribed for this test
/// from Pacejka, *Tire and Vehicle Dynamics*, 3rd ed. (2012), eqs. (4.E1)–(4.E67), reviewed line
/// by line against the book. It shares no code with the library: its own minimal reader of
/// `KEY = value` lines, coefficients looked up by name, no clamping, no mirroring, ζ_i = 1,
/// λ_μV = 0, A_μ = 1 (λ'_μ = λ*_μ = λ_μ).
mod book {
    use std::collections::HashMap;

    pub struct Mf61 {
        p: HashMap<String, f64>,
    }

    impl Mf61 {
        /// Reads every `KEY = number` line (comments after `$` or `!`), whatever its section.
        pub fn read(text: &str) -> Mf61 {
            let mut p = HashMap::new();
            for line in text.lines() {
                let line = line.split(['$', '!']).next().unwrap_or("");
                if let Some((k, v)) = line.split_once('=')
                    && let Ok(x) = v.trim().parse::<f64>()
                {
                    // [INERTIA] MASS and [UNITS] MASS share a name; neither is used here.
                    p.insert(k.trim().to_string(), x);
                }
            }
            Mf61 { p }
        }

        fn g(&self, k: &str) -> f64 {
            match self.p.get(k) {
                Some(v) => *v,
                // TNO's defaults for absent keys: scaling factors 1, the rest 0.
                None if k.starts_with('L') => 1.0,
                None => 0.0,
            }
        }

        /// (F_x0, F_y0, F_x, F_y) at F_z [N], κ, α [rad], γ [rad], pressure p [Pa].
        pub fn forces(
            &self,
            fz: f64,
            kappa: f64,
            alpha: f64,
            gamma: f64,
            pressure: f64,
        ) -> (f64, f64, f64, f64) {
            let g = |k: &str| self.g(k);
            // (4.E1)–(4.E4)
            let fz0_prime = g("LFZO") * g("FNOMIN");
            let dfz = (fz - fz0_prime) / fz0_prime;
            let dpi = (pressure - g("NOMPRES")) / g("NOMPRES");
            let a_star = alpha.tan();
            let g_star = gamma.sin();
            let (lmux, lmuy) = (g("LMUX"), g("LMUY"));

            // Longitudinal, pure slip (4.E9)–(4.E18)
            let shx = (g("PHX1") + g("PHX2") * dfz) * g("LHX");
            let kx = kappa + shx;
            let cx = g("PCX1") * g("LCX");
            let mux = (g("PDX1") + g("PDX2") * dfz)
                * (1.0 + g("PPX3") * dpi + g("PPX4") * dpi.powi(2))
                * (1.0 - g("PDX3") * gamma.powi(2))
                * lmux;
            let dx = mux * fz;
            let sign_kx = if kx >= 0.0 { 1.0 } else { -1.0 };
            let ex = ((g("PEX1") + g("PEX2") * dfz + g("PEX3") * dfz.powi(2))
                * (1.0 - g("PEX4") * sign_kx)
                * g("LEX"))
            .min(1.0);
            let kxk = fz
                * (g("PKX1") + g("PKX2") * dfz)
                * (g("PKX3") * dfz).exp()
                * (1.0 + g("PPX1") * dpi + g("PPX2") * dpi.powi(2))
                * g("LKX");
            let bx = kxk / (cx * dx);
            let svx = fz * (g("PVX1") + g("PVX2") * dfz) * g("LVX") * lmux;
            let fx0 = dx * (cx * (bx * kx - ex * (bx * kx - (bx * kx).atan())).atan()).sin() + svx;

            // Lateral, pure slip (4.E19)–(4.E30)
            let kya = g("PKY1")
                * fz0_prime
                * (1.0 + g("PPY1") * dpi)
                * (1.0 - g("PKY3") * g_star.abs())
                * (g("PKY4")
                    * ((fz / fz0_prime)
                        / ((g("PKY2") + g("PKY5") * g_star.powi(2)) * (1.0 + g("PPY2") * dpi)))
                        .atan())
                .sin()
                * g("LKY");
            let svyg = fz * (g("PVY3") + g("PVY4") * dfz) * g_star * g("LKYC") * lmuy;
            let kyg0 = fz * (g("PKY6") + g("PKY7") * dfz) * (1.0 + g("PPY5") * dpi) * g("LKYC");
            let shy = (g("PHY1") + g("PHY2") * dfz) * g("LHY") + (kyg0 * g_star - svyg) / kya;
            let svy = fz * (g("PVY1") + g("PVY2") * dfz) * g("LVY") * lmuy + svyg;
            let ay = a_star + shy;
            let cy = g("PCY1") * g("LCY");
            let muy = (g("PDY1") + g("PDY2") * dfz)
                * (1.0 + g("PPY3") * dpi + g("PPY4") * dpi.powi(2))
                * (1.0 - g("PDY3") * g_star.powi(2))
                * lmuy;
            let dy = muy * fz;
            let sign_ay = if ay >= 0.0 { 1.0 } else { -1.0 };
            let ey = ((g("PEY1") + g("PEY2") * dfz)
                * (1.0 + g("PEY5") * g_star.powi(2) - (g("PEY3") + g("PEY4") * g_star) * sign_ay)
                * g("LEY"))
            .min(1.0);
            let by = kya / (cy * dy);
            let fy0 = dy * (cy * (by * ay - ey * (by * ay - (by * ay).atan())).atan()).sin() + svy;

            // Longitudinal, combined slip (4.E50)–(4.E57)
            let shxa = g("RHX1");
            let a_s = a_star + shxa;
            let bxa = (g("RBX1") + g("RBX3") * g_star.powi(2)) * (g("RBX2") * kappa).atan().cos() * g("LXAL");
            let cxa = g("RCX1");
            let exa = (g("REX1") + g("REX2") * dfz).min(1.0);
            let gxa0 = (cxa * (bxa * shxa - exa * (bxa * shxa - (bxa * shxa).atan())).atan()).cos();
            let gxa = (cxa * (bxa * a_s - exa * (bxa * a_s - (bxa * a_s).atan())).atan()).cos() / gxa0;
            let fx = gxa * fx0;

            // Lateral, combined slip (4.E58)–(4.E67)
            let dvyk = muy
                * fz
                * (g("RVY1") + g("RVY2") * dfz + g("RVY3") * g_star)
                * (g("RVY4") * a_star).atan().cos();
            let svyk = dvyk * (g("RVY5") * (g("RVY6") * kappa).atan()).sin() * g("LVYKA");
            let shyk = g("RHY1") + g("RHY2") * dfz;
            let ks = kappa + shyk;
            let byk = (g("RBY1") + g("RBY4") * g_star.powi(2))
                * (g("RBY2") * (a_star - g("RBY3"))).atan().cos()
                * g("LYKA");
            let cyk = g("RCY1");
            let eyk = (g("REY1") + g("REY2") * dfz).min(1.0);
            let gyk0 = (cyk * (byk * shyk - eyk * (byk * shyk - (byk * shyk).atan())).atan()).cos();
            let gyk = (cyk * (byk * ks - eyk * (byk * ks - (byk * ks).atan())).atan()).cos() / gyk0;
            let fy = gyk * fy0 + svyk;
            (fx0, fy0, fx, fy)
        }
    }
}

/// A copy of a tire without its ranges, evaluated uncombined or combined.
fn unclamped(t: &MagicFormula, combined: bool) -> MagicFormula {
    let mut t = t.clone();
    t.ranges = Default::default();
    t.combined = combined;
    t
}

#[test]
fn mf61_matches_the_book_over_a_grid_pure_and_combined() {
    let text = std::fs::read_to_string(data("externdata_sample.tir")).unwrap();
    let book = book::Mf61::read(&text);
    let t = tire("externdata_sample.tir");
    let (pure, comb) = (unclamped(&t, false), unclamped(&t, true));
    let mut n = 0;
    let mut worst: f64 = 0.0;
    for fz in [1500.0, 4000.0, 7000.0] {
        for gamma in [-0.05, 0.0, 0.08] {
            for p in [180_000.0, 200_000.0, 225_000.0] {
                for i in -6..=6 {
                    let alpha = 0.04 * i as f64;
                    for j in -5..=5 {
                        let kappa = 0.06 * j as f64;
                        let (fx0, fy0, fx, fy) = book.forces(fz, kappa, alpha, gamma, p);
                        let mut input = TireInput::new(fz, kappa, alpha).with_camber(gamma);
                        input.pressure = Some(p);
                        let a = pure.evaluate(&input);
                        let b = comb.evaluate(&input);
                        for (got, want) in [(a.fx, fx0), (a.fy, fy0), (b.fx, fx), (b.fy, fy)] {
                            let e = rel(got, want);
                            worst = worst.max(e);
                            assert!(
                                e < 1e-12,
                                "Fz {fz} γ {gamma} p {p} α {alpha} κ {kappa}: {got} vs {want}"
                            );
                        }
                        n += 1;
                    }
                }
            }
        }
    }
    assert_eq!(n, 3 * 3 * 3 * 13 * 11);
    eprintln!("MF 6.1 vs the book: {n} points, worst relative difference {worst:e}");
}

#[test]
fn peak_factor_and_slope_at_the_lateral_shift() {
    // Closed forms from the file's coefficients (Pacejka 4.E22, 4.E25): at F_z = F_z0, γ = 0,
    // p = p_0: D_y = p_Dy1 F_z; K_yα = p_Ky1 F_z0 sin(p_Ky4 atan(1/p_Ky2)) = B C D; the curve passes
    // through S_Vy at α* = −S_Hy with slope K_yα.
    let t = unclamped(&tire("externdata_sample.tir"), false);
    let fz = 4000.0;
    let (pdy1, pky1, pky2, pky4): (f64, f64, f64, f64) = (0.8785, -15.324, 1.715, 2.0005);
    let k_file = pky1 * fz * (pky4 * (1.0 / pky2).atan()).sin();
    let curve = t.lateral_curve(fz, 0.0);
    assert!((curve.d - pdy1 * fz).abs() < 1e-9);
    assert!(rel(curve.stiffness, k_file) < 1e-12, "{} vs {k_file}", curve.stiffness);
    // Numerically: the peak of |F_y0 − S_Vy| over α is D_y (C_y = 1.337 > 1 reaches the sine's 1).
    let peak = (0..=40_000)
        .map(|i| {
            let a = -0.6 + 1.2 * i as f64 / 40_000.0;
            (t.evaluate(&TireInput::new(fz, 0.0, a)).fy - curve.shift_v).abs()
        })
        .fold(0.0, f64::max);
    assert!((peak - pdy1 * fz).abs() < 1e-3 * fz, "{peak}");
    // At α* = tan α = −S_Hy: F_y0 = S_Vy, and dF_y0/dα* = K_yα there.
    let a0 = (-curve.shift_h).atan();
    let f0 = t.evaluate(&TireInput::new(fz, 0.0, a0)).fy;
    assert!((f0 - curve.shift_v).abs() < 1e-9, "{f0} vs {}", curve.shift_v);
    let h = 1e-6;
    let fy_at = |ta: f64| t.evaluate(&TireInput::new(fz, 0.0, ta.atan())).fy;
    let slope = (fy_at(-curve.shift_h + h) - fy_at(-curve.shift_h - h)) / (2.0 * h);
    assert!(rel(slope, k_file) < 1e-6, "{slope} vs {k_file}");
    // The longitudinal curve at F_z0: D_x = p_Dx1 F_z, K_xκ = p_Kx1 F_z (dfz = 0).
    let k = t.longitudinal_curve_at(fz, 0.0).unwrap();
    assert!((k.d - 1.0422 * fz).abs() < 1e-9 && rel(k.stiffness, 21.687 * fz) < 1e-14);
}

#[test]
fn combined_slip_reduces_to_pure_slip() {
    for name in ["externdata_sample.tir", "chrono_mf_185_80R14.tir", "chrono_335_65R22_5_G275MSA_60psi.tir"] {
        let t = tire(name);
        let (pure, comb) = (unclamped(&t, false), unclamped(&t, true));
        for fz in [0.5 * t.fnomin, t.fnomin, 1.5 * t.fnomin] {
            for g in [0.0, 0.03] {
                for x in [-0.3, -0.05, 0.02, 0.1, 0.4] {
                    // α = 0: G_xα = 1 exactly, so F_x = F_x0.
                    let i = TireInput::new(fz, x, 0.0).with_camber(g);
                    assert_eq!(comb.evaluate(&i).fx, pure.evaluate(&i).fx, "{name} κ {x}");
                    // κ = 0: G_yκ = 1 and S_Vyκ = 0, so F_y = F_y0.
                    let i = TireInput::new(fz, 0.0, x).with_camber(g);
                    assert_eq!(comb.evaluate(&i).fy, pure.evaluate(&i).fy, "{name} α {x}");
                }
            }
            // And combined slip weakens both (at κ = −0.1, α = 0.1 both are below their pure
            // values), except where a file has no combined lateral law (the trucks: RCY1 = 0).
            let i = TireInput::new(fz, -0.1, 0.1);
            let (a, b) = (pure.evaluate(&i), comb.evaluate(&i));
            assert!(b.fx.abs() < a.fx.abs() && b.fy.abs() <= a.fy.abs(), "{name}: {a:?} {b:?}");
            if t.c.rcy1 != 0.0 {
                assert!(b.fy.abs() < a.fy.abs(), "{name}");
            }
        }
    }
}

#[test]
fn tyreside_mirroring_is_a_symmetry() {
    let left = tire("externdata_sample.tir");
    assert_eq!(left.data_side, TireSide::Left);
    let right = left.for_side(TireSide::Right);
    for (a, g, k) in [(0.05, 0.02, 0.03), (-0.1, 0.0, -0.2), (0.2, -0.05, 0.0)] {
        let l = left.evaluate(&TireInput::new(4000.0, k, a).with_camber(g));
        let r = right.evaluate(&TireInput::new(4000.0, k, -a).with_camber(-g));
        assert_eq!(r.fx, l.fx);
        assert_eq!(r.fy, -l.fy);
        assert_eq!(r.mz, -l.mz);
        assert_eq!(r.mx, -l.mx);
        assert_eq!(r.my, l.my);
    }
    // A file that says RIGHT gives, on the left, the mirror of itself on the right.
    let text = std::fs::read_to_string(data("externdata_sample.tir")).unwrap().replace("'Left'", "'RIGHT'");
    let r_file = MagicFormula::from_tir_text(&text, "right.tir").unwrap();
    assert_eq!(r_file.data_side, TireSide::Right);
    let i = TireInput::new(4000.0, 0.05, 0.07).with_camber(0.01);
    assert_eq!(r_file.for_side(TireSide::Right).evaluate(&i), left.evaluate(&i));
    assert_eq!(r_file.for_side(TireSide::Left).evaluate(&i), right.evaluate(&i));
}

#[test]
fn the_same_tire_in_mm_kn_and_degrees_gives_the_same_forces() {
    let si = tire("externdata_sample.tir");
    let mm = tire("externdata_sample_mm_kN_deg.tir");
    assert!((mm.fnomin - 4000.0).abs() < 1e-9 && (mm.unloaded_radius - 0.3135).abs() < 1e-15);
    assert!((mm.nompres.unwrap() - 200_000.0).abs() < 1e-6);
    let (lo, hi) = mm.ranges.slip_angle.unwrap();
    assert!((lo + 0.5).abs() < 1e-15 && (hi - 0.5).abs() < 1e-15);
    assert!((mm.longvl - 16.7).abs() < 1e-12);
    for fz in [50.0, 2000.0, 4000.0, 12_000.0] {
        for (k, a, g) in [(0.0, 0.1, 0.0), (0.1, -0.05, 0.03), (-0.4, 0.7, -0.3)] {
            let i = TireInput::new(fz, k, a).with_camber(g);
            let (x, y) = (si.evaluate(&i), mm.evaluate(&i));
            for (u, v) in [(x.fx, y.fx), (x.fy, y.fy), (x.mx, y.mx), (x.my, y.my), (x.mz, y.mz)] {
                assert!(rel(u, v) < 1e-12, "{fz} {k} {a}: {u} vs {v}");
            }
            assert_eq!(x.clamped, y.clamped);
        }
    }
}

#[test]
fn an_mf62_file_reads_its_keys_and_gives_the_mf61_forces() {
    let t61 = tire("externdata_sample.tir");
    let t62 = tire("externdata_sample_mf62.tir");
    assert_eq!(t62.version, MfVersion::Mf62);
    // The 6.2 keys are known: no unknown-key warnings.
    let unknown: Vec<String> =
        t62.warnings.iter().filter(|w| w.message.contains("unknown")).map(|w| w.to_string()).collect();
    assert!(unknown.is_empty(), "{unknown:?}");
    for (k, a, g) in [(0.0, 0.1, 0.0), (0.1, -0.05, 0.03), (-0.2, 0.3, -0.1)] {
        let i = TireInput::new(3000.0, k, a).with_camber(g);
        assert_eq!(t62.evaluate(&i), t61.evaluate(&i));
    }
}

#[test]
fn every_shipped_file_gives_finite_forces_of_the_right_sign_within_its_ranges() {
    let mut files: Vec<_> = std::fs::read_dir(data(""))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "tir"))
        .collect();
    files.sort();
    assert_eq!(files.len(), 7);
    for path in files {
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let t = tire(&name);
        let (fz_lo, fz_hi) = t.ranges.load.unwrap();
        let (k_lo, k_hi) = t.ranges.slip_ratio.unwrap();
        let (a_lo, a_hi) = t.ranges.slip_angle.unwrap();
        let (g_lo, g_hi) = t.ranges.camber.unwrap();
        let mut points = 0;
        for i in 0..=6 {
            let fz = fz_lo + (fz_hi - fz_lo) * (0.05 + 0.9 * i as f64 / 6.0);
            for j in -4..=4 {
                let alpha = 0.95 * j as f64 / 4.0 * if j < 0 { -a_lo } else { a_hi };
                for m in -4..=4 {
                    let kappa = 0.95 * m as f64 / 4.0 * if m < 0 { -k_lo } else { k_hi };
                    for g in [0.5 * g_lo, 0.0, 0.5 * g_hi] {
                        let f = t.evaluate(&TireInput::new(fz, kappa, alpha).with_camber(g));
                        assert!(
                            [f.fx, f.fy, f.mx, f.my, f.mz].iter().all(|v| v.is_finite()),
                            "{name}: {f:?}"
                        );
                        assert!(f.clamped.is_empty(), "{name}: inside the ranges, nothing is clamped");
                        // The resultant stays within 1.5 times the file's peak friction (the
                        // κ-induced side force S_Vyκ and the shifts can add to the pure peak).
                        let (mux, muy) = t.friction(fz).unwrap();
                        let mu = mux.max(muy);
                        assert!(f.fx.hypot(f.fy) <= 1.5 * mu * fz, "{name} {fz} {kappa} {alpha}: {f:?}");
                        points += 1;
                    }
                }
            }
        }
        // Signs, at zero camber, away from the shifts: driving slip pushes forward, braking
        // backward; a positive slip angle pushes right (ISO-W, negative F_y) with an aligning
        // (positive) moment at small α; a forward-rolling tire has M_y < 0.
        let fz = t.fnomin;
        let at = |k: f64, a: f64| t.evaluate(&TireInput::new(fz, k, a));
        assert!(at(-0.1, 0.0).fx < 0.0, "{name}");
        if k_hi > 0.0 {
            assert!(at(0.1, 0.0).fx > 0.0, "{name}");
        } else {
            // The truck files were fitted to braking data only (KPUMAX = 0): driving slip is
            // clamped to zero, and the evaluation says so.
            assert!(at(0.1, 0.0).clamped.has(Clamped::SLIP_RATIO), "{name}");
        }
        assert!(at(0.0, 0.1).fy < 0.0 && at(0.0, -0.1).fy > 0.0, "{name}");
        assert!(at(0.0, 0.03).mz > 0.0 && at(0.0, -0.03).mz < 0.0, "{name}");
        assert!(at(0.0, 0.0).my <= 0.0, "{name}");
        assert!(points > 1000);
    }
}

#[test]
fn out_of_range_inputs_are_clamped_and_flagged() {
    let t = tire("externdata_sample.tir");
    // ALPMAX = 0.5 rad: 0.8 rad evaluates at 0.5.
    let a = t.evaluate(&TireInput::new(4000.0, 0.0, 0.8));
    let b = t.evaluate(&TireInput::new(4000.0, 0.0, 0.5));
    assert!(a.clamped.has(Clamped::SLIP_ANGLE) && a.fy == b.fy);
    // FZMAX = 10 kN.
    let a = t.evaluate(&TireInput::new(15_000.0, 0.0, 0.1));
    let b = t.evaluate(&TireInput::new(10_000.0, 0.0, 0.1));
    assert!(a.clamped.has(Clamped::LOAD_HIGH) && a.fy == b.fy);
    // Below FZMIN = 100 N, forces scale with the load down to zero.
    let a = t.evaluate(&TireInput::new(50.0, 0.0, 0.1));
    let b = t.evaluate(&TireInput::new(100.0, 0.0, 0.1));
    assert!(a.clamped.has(Clamped::LOAD_LOW) && rel(a.fy, 0.5 * b.fy) < 1e-15);
    let mut i = TireInput::new(4000.0, 0.0, 0.1);
    i.pressure = Some(300_000.0);
    assert!(t.evaluate(&i).clamped.has(Clamped::PRESSURE));
}

fn commonroad() -> vdyn::vehicle::Pac2002Coefficients {
    vdyn::Vehicle::preset("bmw-320i").unwrap().tire.unwrap()
}

#[test]
fn commonroad_variant_is_todays_pac2002() {
    // The trait's evaluation composes today's functions in the order std and mb call them.
    let p = commonroad();
    let t = CommonRoadPac2002::new(p);
    for fz in [1000.0, 4000.0, 6500.0] {
        for s in [-0.4, -0.05, 0.0, 0.03, 0.3] {
            for a in [-0.2, 0.0, 0.07] {
                for g in [-0.03, 0.0, 0.05] {
                    let f0x = pac2002::longitudinal(s, g, fz, &p);
                    let (f0y, mu) = pac2002::lateral(a, g, fz, &p);
                    let fx = pac2002::longitudinal_combined(s, a, f0x, &p);
                    let fy = pac2002::lateral_combined(s, a, g, mu, fz, f0y, &p);
                    let got = t.evaluate(&TireInput::new(fz, -s, a).with_camber(g));
                    assert!(rel(got.fx, fx) < 1e-12 && rel(got.fy, fy) < 1e-12);
                }
            }
        }
    }
}

#[test]
fn standard_variant_differs_from_commonroad_by_exactly_the_listed_terms() {
    let p = commonroad();
    let cr = CommonRoadPac2002::new(p);
    // At 4 kN and zero slip: S_Vx inside the sine (CommonRoad) against outside (standard).
    let fz = 4000.0;
    let std4k = pac2002::standard_from_commonroad(&p, fz, 1.0, 0.3).unwrap();
    let mut pure = std4k.clone();
    pure.combined = false;
    let x_cr = pac2002::longitudinal(0.0, 0.0, fz, &p);
    let x_std = pure.evaluate(&TireInput::new(fz, 0.0, 0.0)).fx;
    assert!((x_cr + 55.8).abs() < 0.05, "{x_cr}");
    // The sine term alone is 109.683 N; with S_Vx = −0.035 N added outside it, 109.648 N.
    assert!((x_std - 109.648).abs() < 5e-4, "{x_std}");
    // Exactly the placement: both from the same D, C, B, E and S_Hx, S_Vx.
    let (d, c, b, e) = (p.p_dx1 * fz, p.p_cx1, p.p_kx1 / (p.p_cx1 * p.p_dx1), p.p_ex1);
    let (kx, svx) = (p.p_hx1, p.p_vx1 * fz);
    let core = c * (b * kx - e * (b * kx - (b * kx).atan())).atan();
    assert!((x_cr - d * (core + svx).sin()).abs() < 1e-9);
    assert!((x_std - (d * core.sin() + svx)).abs() < 1e-9);
    assert!((x_std - x_cr - 165.5).abs() < 0.1);
    // Lateral: with F_z0 = F_z and p_Ky2 = 1, K_y = p_ky1 F_z, so at γ ≥ 0 (where sgn γ shifts
    // and linear shifts agree; at γ = 0 both have no camber shift only if p_hy1 = p_vy1 = 0) the
    // pure lateral forces agree to rounding.
    for fz in [1500.0, 4000.0, 7000.0] {
        let t = pac2002::standard_from_commonroad(&p, fz, 1.0, 0.3).unwrap();
        let mut t_pure = t.clone();
        t_pure.combined = false;
        for a in [-0.3, -0.05, 0.01, 0.2] {
            for g in [0.01, 0.05] {
                let (want, _) = pac2002::lateral(a, g, fz, &p);
                let got = t_pure.evaluate(&TireInput::new(fz, 0.0, a).with_camber(g)).fy;
                assert!(rel(got, want) < 1e-12, "Fz {fz} α {a} γ {g}: {got} vs {want}");
            }
            // At γ < 0 the sgn γ shift flips p_hy1 and p_vy1 in CommonRoad's: they differ.
            let (cr_neg, _) = pac2002::lateral(a, -0.05, fz, &p);
            let std_neg = t_pure.evaluate(&TireInput::new(fz, 0.0, a).with_camber(-0.05)).fy;
            let p_flipped = vdyn::vehicle::Pac2002Coefficients { p_hy1: -p.p_hy1, p_vy1: -p.p_vy1, ..p };
            let t_flip = pac2002::standard_from_commonroad(&p_flipped, fz, 1.0, 0.3).unwrap();
            let mut t_flip_pure = t_flip.clone();
            t_flip_pure.combined = false;
            let std_flip = t_flip_pure.evaluate(&TireInput::new(fz, 0.0, a).with_camber(-0.05)).fy;
            assert!(rel(std_flip, cr_neg) < 1e-12, "{std_flip} vs {cr_neg}");
            assert!((std_neg - cr_neg).abs() > 1e-3);
            // Combined lateral law at CommonRoad's s = −κ: the standard at −κ is CommonRoad at κ.
            let (f0y, mu) = pac2002::lateral(a, 0.05, fz, &p);
            for kappa in [-0.1, 0.05] {
                let s = -kappa;
                let cr_comb = pac2002::lateral_combined(s, a, 0.05, mu, fz, f0y, &p);
                let std_comb = t.evaluate(&TireInput::new(fz, s, a).with_camber(0.05)).fy;
                // The standard evaluated at κ' = s reproduces CommonRoad's lateral law at κ; its
                // pure force is κ-independent, so only the weighting and S_Vyκ see the slip.
                assert!(rel(std_comb, cr_comb) < 1e-12, "{std_comb} vs {cr_comb}");
            }
        }
    }
    // And CommonRoad's variant through the trait is unchanged by all of this.
    let f = cr.evaluate(&TireInput::new(4000.0, 0.0, 0.0));
    assert!((f.fx - x_cr).abs() < 1e-12);
}

/// The brush model integrated numerically over its contact patch: bristle deflections grow
/// linearly from the leading edge, stick while c_p |σ| (a − x) ≤ μ q(x) with the parabolic
/// pressure q(x) = (3F_z/4a)(1 − x²/a²), and slide at μ q(x) beyond (isotropic brush: the force
/// is along σ in both regions).
fn brush_integrated(c_stiff: f64, mu: f64, a: f64, fz: f64, kappa: f64, alpha: f64) -> (f64, f64, f64) {
    let cp = c_stiff / (2.0 * a * a);
    let sx = kappa / (1.0 + kappa);
    let sy = alpha.tan() / (1.0 + kappa);
    let s = (sx * sx + sy * sy).sqrt();
    let n = 200_000;
    let (mut fx, mut fy, mut mz) = (0.0, 0.0, 0.0);
    for i in 0..n {
        // Midpoint rule over x from a (leading edge) to −a.
        let x = a - 2.0 * a * (i as f64 + 0.5) / n as f64;
        let dx = 2.0 * a / n as f64;
        let q = 3.0 * fz / (4.0 * a) * (1.0 - x * x / (a * a));
        let stick = cp * s * (a - x);
        let mag = stick.min(mu * q);
        if s > 0.0 {
            let (qx, qy) = (mag * sx / s, -mag * sy / s);
            fx += qx * dx;
            fy += qy * dx;
            mz += x * qy * dx;
        }
    }
    (fx, fy, mz)
}

#[test]
fn brush_and_fiala_match_the_integrated_brush() {
    let (c, mu, a, fz) = (80_000.0, 1.0, 0.07, 4000.0);
    let brush = Brush::new(c, c, mu, a).unwrap();
    let fiala = Fiala::new(c, c, mu, a).unwrap();
    for (k, al) in
        [(0.0, 0.02), (0.0, 0.1), (0.05, 0.0), (-0.1, 0.0), (0.03, 0.04), (-0.05, 0.08), (0.2, 0.2)]
    {
        let (fx, fy, mz) = brush_integrated(c, mu, a, fz, k, al);
        let f = brush.evaluate(&TireInput::new(fz, k, al));
        assert!((f.fx - fx).abs() < 1e-3 * fz, "κ {k} α {al}: {} vs {fx}", f.fx);
        assert!((f.fy - fy).abs() < 1e-3 * fz, "κ {k} α {al}: {} vs {fy}", f.fy);
        assert!((f.mz - mz).abs() < 1e-3 * fz * a, "κ {k} α {al}: {} vs {mz}", f.mz);
        if k == 0.0 {
            // Pure side slip: Fiala's law is the brush's.
            let g = fiala.evaluate(&TireInput::new(fz, 0.0, al));
            assert!((g.fy - fy).abs() < 1e-3 * fz && (g.mz - mz).abs() < 1e-3 * fz * a);
        }
    }
}

#[test]
fn cornering_stiffness_of_every_model_is_the_slope_at_zero() {
    let models: Vec<(String, vdyn::tire::AnyTire)> = vec![
        ("mf61".into(), vdyn::tire::AnyTire::MagicFormula(tire("externdata_sample.tir"))),
        ("brush".into(), vdyn::tire::AnyTire::Brush(Brush::new(70_000.0, 90_000.0, 1.0, 0.07).unwrap())),
        ("fiala".into(), vdyn::tire::AnyTire::Fiala(Fiala::new(70_000.0, 90_000.0, 1.0, 0.07).unwrap())),
        ("commonroad".into(), vdyn::tire::AnyTire::CommonRoad(CommonRoadPac2002::new(commonroad()))),
    ];
    let mut seen = HashMap::new();
    for (name, m) in &models {
        let h = 1e-5;
        let slope = -(m.evaluate(&TireInput::new(4000.0, 0.0, h)).fy
            - m.evaluate(&TireInput::new(4000.0, 0.0, -h)).fy)
            / (2.0 * h);
        let c = m.cornering_stiffness(4000.0);
        assert!(rel(c, slope) < 1e-3, "{name}: {c} vs {slope}");
        assert!(c > 0.0);
        seen.insert(name.clone(), c);
    }
    assert_eq!(seen.len(), 4);
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 64, ..Default::default() })]
    /// Mutated property files (bytes replaced, lines dropped) read as a tire or an error, and a
    /// tire evaluates without panicking.
    #[test]
    fn mutated_files_never_panic(edits in proptest::collection::vec((0usize..20_588, 0u8..=255), 0..40), drop in 0usize..257) {
        let mut bytes = std::fs::read(data("externdata_sample.tir")).unwrap();
        for (at, b) in edits {
            if let Some(slot) = bytes.get_mut(at) {
                *slot = b;
            }
        }
        let text = String::from_utf8_lossy(&bytes).to_string();
        let kept: Vec<&str> = text.lines().enumerate().filter(|(i, _)| *i != drop).map(|(_, l)| l).collect();
        if let Ok(file) = TirFile::parse(&kept.join("\n"), "mutated.tir")
            && let Ok(t) = MagicFormula::from_tir(&file)
        {
            let _ = t.evaluate(&TireInput::new(t.fnomin, 0.1, 0.1).with_camber(0.01));
        }
    }
}
