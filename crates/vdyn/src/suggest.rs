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
}
