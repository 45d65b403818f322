//! "Did you mean": the known name closest to a mistyped one, and what a number with a unit
//! stuck to it (`P=1e5kN`) would be in the unit the command line takes.

/// The edit distance (insertions, deletions, substitutions) between two names.
fn distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let next = (row[j + 1] + 1).min(row[j] + 1).min(diagonal + usize::from(ca != cb));
            diagonal = row[j + 1];
            row[j + 1] = next;
        }
    }
    row[b.len()]
}

/// The known name a mistyped `name` most likely meant: the same but for case, else the one
/// closest in edits when it is close (at most one edit in three characters: a name of one or two
/// characters is too short to guess from).
pub fn closest<'a>(name: &str, known: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let known: Vec<&str> = known.into_iter().collect();
    if let Some(k) = known.iter().find(|k| k.eq_ignore_ascii_case(name)) {
        return Some(k);
    }
    let lower = name.to_ascii_lowercase();
    let limit = name.chars().count() / 3;
    known
        .iter()
        .map(|k| (distance(&lower, &k.to_ascii_lowercase()), *k))
        .filter(|&(d, _)| d <= limit)
        .min_by_key(|&(d, _)| d)
        .map(|(_, k)| k)
}

/// ` (did you mean 'K_b'?)`, or nothing.
pub fn did_you_mean<'a>(name: &str, known: impl IntoIterator<Item = &'a str>) -> String {
    closest(name, known).map_or_else(String::new, |k| format!(" (did you mean '{k}'?)"))
}

/// The SI prefixes a unit may carry.
const PREFIXES: [(&str, f64); 6] = [("G", 1e9), ("M", 1e6), ("k", 1e3), ("", 1.0), ("m", 1e-3), ("u", 1e-6)];

/// Spellings of a unit in FMI notation (`N.m`) that a user may type.
fn spellings(unit: &str) -> Vec<String> {
    let mut out = vec![unit.to_string()];
    if unit.contains('.') {
        out.push(unit.replace('.', ""));
        out.push(unit.replace('.', " "));
        out.push(unit.replace('.', "*"));
    }
    out
}

/// For a value typed with a unit (`1e5kN`, `80 mm`), why it is refused and what to type instead,
/// given the unit the name takes (`N`): `values take no unit: P is in N, so 1e5kN is P=1e8`.
pub fn unit_hint(name: &str, text: &str, unit: &str) -> Option<String> {
    let text = text.trim();
    let split = text
        .char_indices()
        .find(|&(k, c)| c.is_ascii_alphabetic() && !matches!(&text[..k], "" | "-" | "+") && !is_exponent(text, k))
        .map(|(k, _)| k)?;
    let (number, suffix) = (text[..split].trim(), text[split..].trim());
    let value: f64 = number.parse().ok().filter(|v: &f64| v.is_finite())?;
    let in_unit = if unit.is_empty() {
        String::new()
    } else {
        format!(": {name} is in {unit}")
    };
    for (prefix, factor) in PREFIXES {
        for spelling in spellings(unit) {
            if !unit.is_empty() && suffix == format!("{prefix}{spelling}") {
                return Some(format!(
                    "values take no unit{in_unit}, so {text} is {name}={:e}",
                    value * factor
                ));
            }
        }
    }
    Some(format!("values take no unit{in_unit}"))
}

/// Whether the letter at byte k of `text` is the exponent of a number (`1e5`, `2E-3`).
fn is_exponent(text: &str, k: usize) -> bool {
    let bytes = text.as_bytes();
    matches!(bytes[k], b'e' | b'E')
        && k > 0
        && bytes[k - 1].is_ascii_digit()
        && bytes.get(k + 1).is_some_and(|c| {
            c.is_ascii_digit() || ((*c == b'-' || *c == b'+') && bytes.get(k + 2).is_some_and(u8::is_ascii_digit))
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    const NAMES: [&str; 6] = ["M_b", "I_b", "K_b", "D_b", "theta", "mu"];

    #[test]
    fn a_name_off_by_case_or_an_edit_is_found() {
        assert_eq!(closest("K_B", NAMES), Some("K_b"));
        assert_eq!(closest("thta", NAMES), Some("theta"));
        assert_eq!(closest("mu", NAMES), Some("mu"));
        // Too short to guess from, or far from every name: no guess.
        assert_eq!(closest("X", NAMES), None);
        assert_eq!(closest("stiffness", NAMES), None);
        assert_eq!(did_you_mean("stiffness", NAMES), "");
        assert_eq!(did_you_mean("K_B", NAMES), " (did you mean 'K_b'?)");
    }

    #[test]
    fn a_value_with_a_unit_says_what_to_type() {
        assert_eq!(
            unit_hint("P", "1e5kN", "N").as_deref(),
            Some("values take no unit: P is in N, so 1e5kN is P=1e8")
        );
        assert_eq!(
            unit_hint("stroke", "80 mm", "m").as_deref(),
            Some("values take no unit: stroke is in m, so 80 mm is stroke=8e-2")
        );
        assert_eq!(
            unit_hint("T_0", "8kNm", "N.m").as_deref(),
            Some("values take no unit: T_0 is in N.m, so 8kNm is T_0=8e3")
        );
        assert_eq!(
            unit_hint("P", "1e5 lbf", "N").as_deref(),
            Some("values take no unit: P is in N")
        );
        // Not a number with a unit: no hint.
        assert_eq!(unit_hint("P", "abc", "N"), None);
        assert_eq!(unit_hint("P", "1e5", "N"), None);
        assert_eq!(unit_hint("P", "NaN", "N"), None);
    }
}
