//! The SI units of the FMU's variables as FMI 2.0 unit definitions (`<UnitDefinitions>`):
//! each unit a name and its exponents of the SI base units (FMI 2.0 §2.2.2, `BaseUnit`: kg, m,
//! s, A, K, mol, cd, rad).

/// One unit: its name in modelDescription.xml and its exponents of kg, m, s and rad.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Unit {
    /// The name, as the variables' `unit` attribute gives it (`m/s2`).
    pub name: &'static str,
    /// Exponent of the kilogram.
    pub kg: i8,
    /// Exponent of the metre.
    pub m: i8,
    /// Exponent of the second.
    pub s: i8,
    /// Exponent of the radian.
    pub rad: i8,
}

const fn u(name: &'static str, kg: i8, m: i8, s: i8, rad: i8) -> Unit {
    Unit { name, kg, m, s, rad }
}

/// Every unit the FMU's variables use, with the spellings vdyn's model channels and vehicle
/// parameters use for it (`m/s^2` in a model's channel list is `m/s2` here).
pub const UNITS: &[(&[&str], Unit)] = &[
    (&["1", "-", ""], u("1", 0, 0, 0, 0)),
    (&["s"], u("s", 0, 0, 1, 0)),
    (&["1/s"], u("1/s", 0, 0, -1, 0)),
    (&["kg·m/s", "kg m/s", "kg.m/s"], u("kg.m/s", 1, 1, -1, 0)),
    (&["kg·m²/s", "kg m^2/s", "kg.m2/s"], u("kg.m2/s", 1, 2, -1, 0)),
    (&["m"], u("m", 0, 1, 0, 0)),
    (&["kg"], u("kg", 1, 0, 0, 0)),
    (&["rad"], u("rad", 0, 0, 0, 1)),
    (&["m/s"], u("m/s", 0, 1, -1, 0)),
    (&["m/s^2", "m/s2", "m/s²"], u("m/s2", 0, 1, -2, 0)),
    (&["m/s^3", "m/s3", "m/s³"], u("m/s3", 0, 1, -3, 0)),
    (&["m/s^4", "m/s4", "m/s⁴"], u("m/s4", 0, 1, -4, 0)),
    (&["rad/s"], u("rad/s", 0, 0, -1, 1)),
    (&["rad/s^2", "rad/s2", "rad/s²"], u("rad/s2", 0, 0, -2, 1)),
    (&["N"], u("N", 1, 1, -2, 0)),
    (&["N m", "N·m", "N.m"], u("N.m", 1, 2, -2, 0)),
    (&["kg m^2", "kg·m²", "kg.m2"], u("kg.m2", 1, 2, 0, 0)),
    (&["N/m"], u("N/m", 1, 0, -2, 0)),
    (&["N s/m", "N·s/m", "N.s/m"], u("N.s/m", 1, 0, -1, 0)),
    (&["N m/rad", "N·m/rad", "N.m/rad"], u("N.m/rad", 1, 2, -2, -1)),
    (&["m/N"], u("m/N", -1, 0, 2, 0)),
    (&["rad/m"], u("rad/m", 0, -1, 0, 1)),
    (&["1/(m s)", "1/(m·s)", "1/(m.s)"], u("1/(m.s)", 0, -1, -1, 0)),
    (&["1/(m s^2)", "1/(m·s²)", "1/(m.s2)"], u("1/(m.s2)", 0, -1, -2, 0)),
];

/// The unit vdyn spells `text`, or `None` for a spelling this table lacks.
pub fn lookup(text: &str) -> Option<Unit> {
    UNITS.iter().find(|(names, _)| names.contains(&text)).map(|(_, unit)| *unit)
}

#[cfg(test)]
mod tests {
    use super::*;
    use vdyn::models::ModelKind;

    #[test]
    fn every_model_channel_has_a_unit_definition() {
        for kind in ModelKind::ALL {
            let info = kind.info();
            for c in info.states.iter().chain(info.inputs) {
                assert!(lookup(c.unit).is_some(), "{}: `{}` [{}]", info.name, c.name, c.unit);
            }
        }
    }

    #[test]
    fn unit_names_are_unique_and_exponents_are_dimensional_analysis() {
        let mut names: Vec<_> = UNITS.iter().map(|(_, u)| u.name).collect();
        names.sort_unstable();
        let n = names.len();
        names.dedup();
        assert_eq!(names.len(), n);
        // N = kg m / s², so N/m = kg / s² and N·m/rad = kg m² s⁻² rad⁻¹.
        assert_eq!(lookup("N/m"), Some(u("N/m", 1, 0, -2, 0)));
        assert_eq!(lookup("m/N").map(|u| (u.kg, u.m, u.s)), Some((-1, 0, 2)));
        assert_eq!(lookup("furlong"), None);
    }
}
