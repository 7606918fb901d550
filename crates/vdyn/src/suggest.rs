//! "Did you mean …?" suggestions for mistyped names and keys.
#![warn(clippy::indexing_slicing)]

/// Edit distance between two strings (by characters): insertions, deletions, substitutions
/// and transpositions of two neighbours each cost one (optimal string alignment), so that
/// `ratoi` is one edit from `ratio`.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    // Rows of the dynamic-programming table: row i holds distance(a[..i], b[..j]) for every j.
    let mut before: Vec<usize> = Vec::new();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, &ca) in a.iter().enumerate() {
        let mut cur = Vec::with_capacity(b.len() + 1);
        cur.push(i + 1);
        for (j, &cb) in b.iter().enumerate() {
            let at = |row: &[usize], k: usize| row.get(k).copied().unwrap_or(usize::MAX / 2);
            let left = cur.last().copied().unwrap_or(usize::MAX / 2);
            let mut d = (at(&prev, j) + usize::from(ca != cb)).min(at(&prev, j + 1) + 1).min(left + 1);
            let swapped = i > 0
                && j > 0
                && a.get(i - 1).is_some_and(|&p| p == cb)
                && b.get(j - 1).is_some_and(|&p| p == ca);
            if swapped {
                d = d.min(at(&before, j - 1) + 1);
            }
            cur.push(d);
        }
        before = std::mem::replace(&mut prev, cur);
    }
    prev.last().copied().unwrap_or(0)
}

/// `n` and the noun, singular for one: `1 value`, `3 values` (the noun's plural adds `s`).
pub fn count(n: usize, noun: &str) -> String {
    if n == 1 { format!("1 {noun}") } else { format!("{n} {noun}s") }
}

/// The candidate nearest to `word`, if it is close enough to be a plausible typo (at most a
/// third of the word's length in edits, and at least one).
pub fn did_you_mean<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let limit = (word.chars().count() / 3).max(1);
    candidates
        .into_iter()
        .map(|c| (edit_distance(word, c), c))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

/// `", did you mean `best`?"` for `word` among a comma-separated list of names (`"a, b, c"`), or
/// an empty string when none is close. For error messages that list the valid names.
pub fn hint_among(word: &str, comma_separated: &str) -> String {
    did_you_mean(word.trim(), comma_separated.split(',').map(str::trim))
        .map_or_else(String::new, |best| format!(", did you mean `{best}`?"))
}

/// Adds "did you mean" to a serde "unknown field `x`, expected one of `a`, `b`" message.
pub fn improve_unknown_field_message(message: &str) -> String {
    let Some(start) = message.find("unknown field `") else { return message.to_string() };
    let rest = &message[start + "unknown field `".len()..];
    let Some(end) = rest.find('`') else { return message.to_string() };
    let field = &rest[..end];
    let expected: Vec<&str> = rest[end..].split('`').skip(2).step_by(2).collect();
    match did_you_mean(field, expected.iter().copied()) {
        Some(best) => message.replacen(
            &format!("unknown field `{field}`"),
            &format!("unknown key `{field}`, did you mean `{best}`?"),
            1,
        ),
        None => message.replacen("unknown field", "unknown key", 1),
    }
}

/// A name that is none of a choice's names (`FromStr` of the library's named choices: axes,
/// shapes, Magic Formula versions, drive layouts …), with the names it could be and the nearest.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{key}: unknown value `{value}` (expected one of: {expected}){hint}")]
pub struct UnknownName {
    /// The key or option the name was given for (`convention`, `powertrain.drive` …).
    pub key: &'static str,
    /// The name given.
    pub value: String,
    /// The names it could be, comma-separated.
    pub expected: String,
    hint: String,
}

impl UnknownName {
    /// `value` given for `key`, which takes one of `names`.
    pub fn new(key: &'static str, value: &str, names: &[&str]) -> Self {
        let expected = names.join(", ");
        UnknownName { key, value: value.to_string(), hint: hint_among(value, &expected), expected }
    }
}

/// `FromStr` and `Display` for an enum of unit variants, from one table of (variant, name): the
/// name a file, a flag or a binding writes. Parsing trims the text; an unknown name is an
/// [`UnknownName`] naming `key`.
macro_rules! named_choices {
    ($ty:ident, $key:literal, { $($variant:ident => $name:literal),+ $(,)? }) => {
        impl std::str::FromStr for $ty {
            type Err = $crate::suggest::UnknownName;
            fn from_str(s: &str) -> Result<Self, Self::Err> {
                match s.trim() {
                    $($name => Ok($ty::$variant),)+
                    other => Err($crate::suggest::UnknownName::new($key, other, &[$($name),+])),
                }
            }
        }

        impl std::fmt::Display for $ty {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(match self {
                    $($ty::$variant => $name,)+
                })
            }
        }
    };
}
pub(crate) use named_choices;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances() {
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("duraton", "duration"), 1);
        assert_eq!(edit_distance("ratoi", "ratio"), 1);
        assert_eq!(edit_distance("ab", "ba"), 1);
        assert_eq!(edit_distance("abc", ""), 3);
        assert_eq!(edit_distance("flaw", "lawn"), 2);
    }

    #[test]
    fn suggestions() {
        assert_eq!(did_you_mean("duraton", ["duration", "step", "model"]), Some("duration"));
        assert_eq!(did_you_mean("xyz", ["duration", "step"]), None);
        assert_eq!(hint_among("kts", "ks, kst, st"), ", did you mean `ks`?");
        assert_eq!(hint_among("ford-escrot", "ford-escort, bmw-320i"), ", did you mean `ford-escort`?");
        assert_eq!(hint_among("zzzzzz", "ks, kst"), "");
        let msg = "unknown field `duraton`, expected one of `model`, `duration`, `step`";
        assert_eq!(
            improve_unknown_field_message(msg),
            "unknown key `duraton`, did you mean `duration`?, expected one of `model`, `duration`, `step`"
        );
    }
}

/// A one-line description of a TOML parse error: `origin:line:column: message`, with a
/// "did you mean" for a mistyped key. Lines and columns are 1-based.
pub fn describe_toml_error(origin: &str, text: &str, err: &toml::de::Error) -> String {
    let message = improve_unknown_field_message(err.message().trim());
    match err.span() {
        Some(span) => {
            let (line, column) = line_column(text, span.start);
            format!("{origin}:{line}:{column}: {message}")
        }
        None => format!("{origin}: {message}"),
    }
}

/// The 1-based line and column (in characters) of byte offset `at` in `text`.
pub fn line_column(text: &str, at: usize) -> (usize, usize) {
    let at = at.min(text.len());
    let before = text.get(..at).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

#[cfg(test)]
mod count_tests {
    #[test]
    fn one_is_singular() {
        assert_eq!(super::count(1, "value"), "1 value");
        assert_eq!(super::count(0, "value"), "0 values");
        assert_eq!(super::count(7, "component"), "7 components");
    }
}

#[cfg(test)]
mod toml_tests {
    use super::*;

    #[derive(Debug, serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Example {
        duration: f64,
        step: f64,
    }

    #[test]
    fn toml_errors_are_one_line_with_position_and_suggestion() {
        let text = "step = 0.01\nduraton = 3\n";
        let err = toml::from_str::<Example>(text).unwrap_err();
        let msg = describe_toml_error("run.toml", text, &err);
        assert!(msg.starts_with("run.toml:2:1: unknown key `duraton`, did you mean `duration`?"), "{msg}");
        assert!(!msg.contains('\n'));
        assert_eq!(line_column("ab\ncd", 4), (2, 2));
    }

    /// Every named choice reads back from its `Display` text, and agrees with its serde name
    /// where it has one (the names files and JSON use).
    #[test]
    fn named_choices_round_trip() {
        use crate::frames::{Axes, Convention};
        use crate::models::rigid6::DrivenAxle;
        use crate::performance::powertrain::{DriveLayout, ShiftPolicy};
        use crate::statics::{LimitedBy, LoadLaw, Shape};
        use crate::tire::magic_formula::{MfVersion, TireSide};
        use crate::tire::pac2002::Pac2002Variant;
        fn round_trip<T>(all: &[T])
        where
            T: std::str::FromStr + std::fmt::Display + PartialEq + std::fmt::Debug,
            T::Err: std::fmt::Debug,
        {
            for v in all {
                assert_eq!(&v.to_string().parse::<T>().unwrap(), v);
                assert_eq!(&format!("  {v} ").parse::<T>().unwrap(), v, "trimmed");
            }
        }
        fn serde_name<T: serde::Serialize + std::fmt::Display>(all: &[T]) {
            for v in all {
                assert_eq!(serde_json::to_value(v).unwrap(), serde_json::json!(v.to_string()));
            }
        }
        round_trip(&[Convention::Sae, Convention::Iso]);
        serde_name(&[Convention::Sae, Convention::Iso]);
        round_trip(&[Axes::Body, Axes::Earth]);
        serde_name(&[Axes::Body, Axes::Earth]);
        let shapes = [Shape::Disk, Shape::Ring, Shape::Sphere, Shape::Shell];
        round_trip(&shapes);
        serde_name(&shapes);
        round_trip(&[LoadLaw::StaticallyDeterminate, LoadLaw::EqualStiffness]);
        serde_name(&[LoadLaw::StaticallyDeterminate, LoadLaw::EqualStiffness]);
        round_trip(&[LimitedBy::Traction, LimitedBy::Tipping]);
        serde_name(&[LimitedBy::Traction, LimitedBy::Tipping]);
        round_trip(&[MfVersion::Mf52, MfVersion::Mf61, MfVersion::Mf62]);
        assert_eq!(MfVersion::Mf61.to_string(), MfVersion::Mf61.label());
        round_trip(&[TireSide::Left, TireSide::Right]);
        serde_name(&[TireSide::Left, TireSide::Right]);
        round_trip(&[Pac2002Variant::CommonRoad, Pac2002Variant::Standard]);
        serde_name(&[Pac2002Variant::CommonRoad, Pac2002Variant::Standard]);
        for v in [Pac2002Variant::CommonRoad, Pac2002Variant::Standard] {
            assert_eq!(Pac2002Variant::parse(&v.to_string()), Some(v));
        }
        round_trip(&[DrivenAxle::Front, DrivenAxle::Rear]);
        round_trip(&[DriveLayout::Fwd, DriveLayout::Rwd, DriveLayout::Awd { front_share: None }]);
        round_trip(&[ShiftPolicy::MaxPower, ShiftPolicy::RevLimit, ShiftPolicy::EngineSpeed(680.5)]);
        // An engine speed in other units is converted to rad/s (6000 rpm = 200π rad/s).
        let ShiftPolicy::EngineSpeed(w) = "6000rpm".parse().unwrap() else { panic!("not a speed") };
        assert!((w - 200.0 * std::f64::consts::PI).abs() < 1e-9, "{w}");
    }

    #[test]
    fn an_unknown_choice_names_its_key_the_names_and_the_nearest() {
        let e = "isp".parse::<crate::frames::Convention>().unwrap_err();
        assert_eq!(
            e.to_string(),
            "convention: unknown value `isp` (expected one of: sae, iso), did you mean `iso`?"
        );
        let e = "sphear".parse::<crate::statics::Shape>().unwrap_err().to_string();
        assert!(
            e.starts_with("shape: unknown value `sphear`") && e.ends_with("did you mean `sphere`?"),
            "{e}"
        );
        let e = "7.0".parse::<crate::tire::magic_formula::MfVersion>().unwrap_err().to_string();
        assert!(e.contains("expected one of: 5.2, 6.1, 6.2"), "{e}");
        let e = "fast".parse::<crate::performance::powertrain::ShiftPolicy>().unwrap_err().to_string();
        assert!(e.contains("`max-power`") && e.contains("`rev-limit`"), "{e}");
        assert!("hybrid".parse::<crate::performance::powertrain::DriveLayout>().is_err());
    }
}
