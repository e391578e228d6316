//! One reader for every number a person types, in every tab: the Lab's answers, the
//! Scenarios' parameters (`set()`, links, the CLI) and the workbench's fields.
//!
//! A number is typed as people type it ([`plain_number`]: `2.5e5`, the decimal comma `2,5e5`,
//! digit groups `75 000`, the minus sign `−`), optionally followed by its unit: the field's
//! unit itself or the unit with an SI prefix on its numerator and/or denominator (`2.95 ms` for
//! s, `75 kN/m` or `75 N/mm` for N/m, `3.39 mH` for H). A text that is no number, carries
//! another unit, or does not fit an `f64` (`-1e400`, `NaN`) is refused by [`read`] with one
//! message naming the field, the text and the unit expected ([`QuantityError`]).

use std::fmt;

/// Why a typed text was refused.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Refusal {
    /// No number can be read from the text.
    NotANumber,
    /// A number, but not a finite one (overflow such as `1e400`, `inf`, `NaN`).
    NotFinite,
    /// A number followed by this unit, which is not the field's (nor it with an SI prefix).
    WrongUnit(String),
}

/// A refused text: the field, what was typed, the unit the field takes and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct QuantityError {
    /// The field (`motor.inductance`, `Stop time`, `inductor.L`).
    pub field: String,
    /// The text as typed.
    pub text: String,
    /// The unit the field takes (`1` or empty: a pure number).
    pub unit: String,
    /// Why it was refused.
    pub refusal: Refusal,
}

impl fmt::Display for QuantityError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (field, text) = (&self.field, self.text.trim());
        match &self.refusal {
            Refusal::NotANumber => write!(
                f,
                "{field}: '{text}' is not a number (type e.g. 1.5e-3, 1,5e-3 or 75 000, with or without the unit {})",
                unit_name(&self.unit)
            ),
            Refusal::NotFinite => write!(
                f,
                "{field}: '{text}' is not a finite number (a double holds magnitudes up to 1.8e308)"
            ),
            Refusal::WrongUnit(u) => write!(
                f,
                "{field}: the unit '{u}' is not {} (or it with an SI prefix such as m or k)",
                unit_name(&self.unit)
            ),
        }
    }
}

impl std::error::Error for QuantityError {}

/// The unit in words: `1` and the empty unit are a pure number.
pub fn unit_name(unit: &str) -> String {
    if unit.is_empty() || unit == "1" {
        "no unit (a pure number)".into()
    } else {
        unit.to_string()
    }
}

/// Reads a number as people type it, without a unit: `2.5e5`, the decimal comma `2,5e5`, digit
/// groups separated by spaces, thin spaces, apostrophes or underscores (`300 000`, `1'000`), a
/// leading `+`, and the minus sign `−`. A text with both a point and a comma is refused (which
/// one is the decimal?), and so is a comma followed by exactly three digits after a nonzero
/// whole part (`75,000`: 75 in Sweden, 75000 in England). `inf`, `NaN` and overflow (`1e400`)
/// read as the non-finite values they are: [`read`] refuses them, a caller with a range check
/// may let the range refuse them.
pub fn plain_number(text: &str) -> Option<f64> {
    plain_decimal(text)?.parse().ok()
}

/// The decimal text [`plain_number`] reads from `text` (`−3,39` → `-3.39`, `75 000` →
/// `75000`), or `None` where it reads none.
fn plain_decimal(text: &str) -> Option<String> {
    let cleaned: String = text
        .trim()
        .chars()
        .filter(|c| !matches!(c, ' ' | '\u{2009}' | '\u{202f}' | '\u{a0}' | '\'' | '_'))
        .map(|c| if c == '−' { '-' } else { c })
        .collect();
    if (cleaned.contains('.') && cleaned.contains(',')) || cleaned.matches(',').count() > 1 {
        return None;
    }
    if let Some((whole, frac)) = cleaned.split_once(',') {
        let digits = |s: &str| !s.is_empty() && s.chars().all(|c| c.is_ascii_digit());
        let whole = whole.trim_start_matches(['+', '-']);
        // `0,125` is a decimal either way; `75,000` could be either
        if frac.len() == 3 && digits(frac) && digits(whole) && !whole.starts_with('0') {
            return None;
        }
    }
    let decimal = cleaned.replace(',', ".");
    decimal.parse::<f64>().is_ok().then_some(decimal)
}

/// The value of decimal text `decimal` (as [`plain_decimal`] gives it) times 10^`exponent`,
/// with the power folded into the text's exponent before it is read (`3.39` and −3 read as
/// `3.39e-3`, the double nearest 0.00339, where 3.39/1000 in doubles gives
/// 0.0033900000000000002). `inf` and `NaN`, which have no exponent to fold into, are scaled.
fn scaled_decimal(decimal: &str, exponent: i32) -> Option<f64> {
    if exponent == 0 {
        return decimal.parse().ok();
    }
    let (mantissa, written) = match decimal.find(['e', 'E']) {
        Some(k) => (&decimal[..k], decimal[k + 1..].parse::<i64>().ok()),
        None => (decimal, Some(0)),
    };
    let is_decimal = !mantissa.is_empty() && mantissa.chars().all(|c| c.is_ascii_digit() || ".+-".contains(c));
    match written.and_then(|w| w.checked_add(i64::from(exponent))) {
        Some(e) if is_decimal => format!("{mantissa}e{e}").parse().ok(),
        _ => decimal.parse::<f64>().ok().map(|v| v * 10f64.powi(exponent)),
    }
}

/// SI prefixes a typed unit may carry, with their powers of ten.
const PREFIXES: &[(&str, i32)] = &[
    ("n", -9),
    ("µ", -6),
    ("μ", -6),
    ("u", -6),
    ("m", -3),
    ("c", -2),
    ("k", 3),
    ("M", 6),
    ("G", 9),
];

/// A unit as compared: no spaces or multiplication signs (MSL writes `N.m`, the lab `N·m`),
/// `^2` and `²` as `2` (MSL's `kg.m2`), `ohm` as `Ω`.
fn normalise(unit: &str) -> String {
    unit.replace("ohm", "Ω")
        .replace("Ohm", "Ω")
        .replace("^2", "2")
        .replace('²', "2")
        .chars()
        .filter(|c| !matches!(c, ' ' | '·' | '*' | '⋅' | '.'))
        .collect()
}

/// The factor from `typed` to `expected`, as a power of ten, when `typed` is `expected` or
/// `expected` with an SI prefix on its numerator and/or denominator (`kN/m` for N/m: 3).
fn unit_exponent(typed: &str, expected: &str) -> Option<i32> {
    let (t, e) = (normalise(typed), normalise(expected));
    if t == e {
        return Some(0);
    }
    let split = |s: &str| -> (String, Option<String>) {
        match s.split_once('/') {
            Some((n, d)) => (n.to_string(), Some(d.to_string())),
            None => (s.to_string(), None),
        }
    };
    let ((tn, td), (en, ed)) = (split(&t), split(&e));
    let part = |typed: &str, expected: &str| -> Option<i32> {
        if typed == expected {
            return Some(0);
        }
        PREFIXES
            .iter()
            .find(|(p, _)| typed.strip_prefix(p) == Some(expected))
            .map(|(_, f)| *f)
    };
    let num = part(&tn, &en)?;
    let den = match (td, ed) {
        (None, None) => 0,
        (Some(a), Some(b)) => part(&a, &b)?,
        _ => return None,
    };
    Some(num - den)
}

/// Reads a number with an optional unit (`2.95 ms`, `2,95e-3 s`, `75 kN/m`) as a finite value in
/// `unit` (`1` or empty: a pure number); the error names `field`, the text and the unit.
pub fn read(field: &str, text: &str, unit: &str) -> Result<f64, QuantityError> {
    let text = text.trim();
    let refuse = |refusal| QuantityError {
        field: field.to_string(),
        text: text.to_string(),
        unit: unit.to_string(),
        refusal,
    };
    // every prefix that reads as a number, longest first; the rest is the unit. Digit groups may
    // be separated by spaces (`75 000`), so `−339 1/s` also reads as −3391 with the unit `/s`:
    // the longest reading whose unit is the expected one wins
    let mut readings: Vec<(String, &str)> = text
        .char_indices()
        .skip(1)
        .map(|(i, _)| i)
        .chain(std::iter::once(text.len()))
        .filter_map(|i| plain_decimal(&text[..i]).map(|v| (v, text[i..].trim())))
        .collect();
    readings.reverse();
    let Some(&(_, first_unit)) = readings.first() else {
        return Err(refuse(Refusal::NotANumber));
    };
    for (decimal, typed) in &readings {
        let exponent = if typed.is_empty() { Some(0) } else { unit_exponent(typed, unit) };
        if let Some(e) = exponent {
            // the prefix folded into the decimal's exponent: `3.39 mH` is exactly 3.39e-3
            let value = scaled_decimal(decimal, e).ok_or_else(|| refuse(Refusal::NotANumber))?;
            if !value.is_finite() {
                return Err(refuse(Refusal::NotFinite));
            }
            return Ok(value);
        }
    }
    // a rest that no unit starts with (`1.000,5` read as 1.000 and ',5') is no unit: the text
    // is not a number
    if first_unit.starts_with(|c: char| c.is_ascii_digit() || ",.'_+-−".contains(c)) || first_unit.eq_ignore_ascii_case("e") {
        return Err(refuse(Refusal::NotANumber));
    }
    Err(refuse(Refusal::WrongUnit(first_unit.to_string())))
}

/// [`read`] with the refusal as its message (the Lab's checks, the workbench's fields).
pub fn read_value(field: &str, text: &str, unit: &str) -> Result<f64, String> {
    read(field, text, unit).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_read_with_prefixes_decimal_commas_and_the_fields_unit() {
        // typed values and their SI values, worked out by hand
        for (text, unit, si) in [
            ("3.39 mH", "H", 3.39e-3),
            ("1,5", "Ω", 1.5),
            ("100 ms", "s", 0.1),
            ("0,056 Nm/A", "N.m/A", 0.056),
            ("0,056 N·m/A", "N·m/A", 0.056),
            ("75 kN/m", "N/m", 75e3),
            ("75 N/mm", "N/m", 75e3),
            ("75 000", "N/m", 75e3),
            ("2.5e-5 kg·m²", "kg.m2", 2.5e-5),
            ("−2", "1", -2.0),
            ("4.6", "", 4.6),
        ] {
            let v = read("f", text, unit).unwrap_or_else(|e| panic!("{text}: {e}"));
            assert!((v - si).abs() <= 1e-15 * si.abs(), "{text}: {v} vs {si}");
        }
    }

    #[test]
    fn a_prefixed_value_is_the_double_nearest_the_decimal_typed() {
        // 3.39/1000 in doubles is 0.0033900000000000002; the student typed 3.39e-3
        for (text, unit, typed) in [
            ("3.39 mH", "H", "3.39e-3"),
            ("2.95 ms", "s", "2.95e-3"),
            ("2,95e-1 ms", "s", "2.95e-4"),
            ("−3.88 µN.m.s/rad", "N.m.s/rad", "-3.88e-6"),
            ("0.1 kN/m", "N/m", "0.1e3"),
            ("75 N/mm", "N/m", "75e3"),
            ("1.63e-4 kg·m²", "kg.m2", "1.63e-4"),
        ] {
            let exact: f64 = typed.parse().unwrap_or_else(|e| panic!("{typed}: {e}"));
            let v = read("f", text, unit).unwrap_or_else(|e| panic!("{text}: {e}"));
            assert_eq!(v.to_bits(), exact.to_bits(), "{text}: {v} vs {exact}");
        }
        assert_eq!(crate::modelica::print_expr(&crate::modelica::ast::Expr::number(3.39e-3)), "0.00339");
    }

    #[test]
    fn every_refusal_names_the_field_the_text_and_the_unit() {
        let e = read("Stop time", "-1e400", "s").unwrap_err();
        assert_eq!(e.refusal, Refusal::NotFinite);
        assert!(e.to_string().starts_with("Stop time: '-1e400' is not a finite number"), "{e}");
        for t in ["NaN", "inf", "1e999 ms"] {
            assert_eq!(read("x", t, "s").unwrap_err().refusal, Refusal::NotFinite, "{t}");
        }
        let e = read("inductor.L", "3.39 kg", "H").unwrap_err();
        assert_eq!(e.refusal, Refusal::WrongUnit("kg".into()));
        assert!(
            e.to_string().contains("inductor.L") && e.to_string().contains("'kg' is not H"),
            "{e}"
        );
        let e = read("resistor.R", "abc", "Ohm").unwrap_err();
        assert_eq!(e.refusal, Refusal::NotANumber);
        assert!(e.to_string().contains("resistor.R: 'abc' is not a number"), "{e}");
        for t in ["", "1.000,5", "75,000", "ms 3"] {
            assert!(read("x", t, "s").is_err(), "{t}");
        }
    }
}
