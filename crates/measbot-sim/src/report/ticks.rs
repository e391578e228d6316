//! Axis ticks on 1-2-5 steps: the one tick rule of the app's live plots (through
//! `egui_plot`'s grid spacer) and of the exported figures.

/// One tick: its value and the coarsest of three nested steps that divides it (which sets how
/// strong its grid line is and whether a plot labels it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tick {
    /// Position on the axis, in the axis' unit.
    pub value: f64,
    /// The coarsest nested step (of [`nested_steps`]) that divides `value`.
    pub step: f64,
}

/// The finest 1-2-5 step at or above `base` and two coarser steps that it divides:
/// (s, 5s, 10s) for a step of 1·10ⁿ, (2s, 10s, 20s) for 2·10ⁿ, (5s, 10s, 50s) for 5·10ⁿ.
/// `None` for a non-finite or non-positive base.
pub fn nested_steps(base: f64) -> Option<[f64; 3]> {
    if !(base.is_finite() && base > 0.0) {
        return None;
    }
    let decade = 10f64.powf(base.log10().floor());
    let mantissa = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .find(|m| m * decade >= base * (1.0 - 1e-9))
        .unwrap_or(10.0);
    let fine = mantissa * decade;
    Some(match mantissa as u32 {
        2 => [fine, 5.0 * fine, 10.0 * fine],
        5 => [fine, 2.0 * fine, 10.0 * fine],
        _ => [fine, 5.0 * fine, 10.0 * fine],
    })
}

/// Every multiple of the finest step of [`nested_steps`]`(base)` inside `[lo, hi]`, each with
/// the coarsest nested step that divides it. Empty for a non-finite range or base, or when that
/// would be more than 10⁴ ticks.
pub fn ticks(lo: f64, hi: f64, base: f64) -> Vec<Tick> {
    let (lo, hi) = if lo <= hi { (lo, hi) } else { (hi, lo) };
    let Some(steps) = nested_steps(base) else { return Vec::new() };
    let fine = steps[0];
    if !(lo.is_finite() && hi.is_finite()) || (hi - lo) / fine > 1e4 {
        return Vec::new();
    }
    // at most about 1e4 ticks (checked above), so the indices fit
    let (first, last) = ((lo / fine - 1e-9).ceil() as i64, (hi / fine + 1e-9).floor() as i64);
    (first..=last)
        .map(|k| {
            let value = k as f64 * fine;
            let step = steps
                .iter()
                .rev()
                .copied()
                .find(|s| ((value / s).round() * s - value).abs() <= 1e-9 * s)
                .unwrap_or(fine);
            Tick { value, step }
        })
        .collect()
}

/// The ticks of `[lo, hi]` on the finest 1-2-5 step that gives at most `max_count` of them.
pub fn ticks_at_most(lo: f64, hi: f64, max_count: usize) -> Vec<Tick> {
    let span = (hi - lo).abs();
    if !(span.is_finite() && span > 0.0) {
        return Vec::new();
    }
    let mut base = span / max_count.max(1) as f64;
    for _ in 0..4 {
        let t = ticks(lo, hi, base);
        if t.len() <= max_count.max(1) + 1 {
            return t;
        }
        base = nested_steps(base).map_or(base * 2.0, |s| s[0] * 1.0001);
    }
    ticks(lo, hi, base)
}

/// A tick label with as many decimals as the step needs (`0.25` on a 0.05 step, `1500` on a
/// 500 step), in exponent notation for steps below 10⁻⁴ or values of 10⁶ and more; never `-0`.
pub fn label(value: f64, step: f64) -> String {
    let v = if value.abs() < step.abs() * 1e-6 { 0.0 } else { value };
    if v != 0.0 && (step.abs() < 1e-4 || v.abs() >= 1e6) {
        let digits = ((v.abs().log10().floor() - step.abs().log10().floor()).max(0.0) as usize).min(6);
        let s = format!("{v:.digits$e}");
        return s.replace("e-", "e−").replace('-', "−");
    }
    let decimals = (-(step.abs().log10() + 1e-9).floor()).clamp(0.0, 9.0) as usize;
    let s = format!("{v:.decimals$}");
    // a typographic minus, as the lab text prints it
    s.replace('-', "−")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_are_1_2_5_and_nested() {
        assert_eq!(nested_steps(0.3), Some([0.5, 1.0, 5.0]));
        assert_eq!(nested_steps(1.0), Some([1.0, 5.0, 10.0]));
        assert_eq!(nested_steps(1.5), Some([2.0, 10.0, 20.0]));
        assert_eq!(nested_steps(7.0), Some([10.0, 50.0, 100.0]));
        assert_eq!(nested_steps(0.0), None);
        assert_eq!(nested_steps(f64::NAN), None);
    }

    #[test]
    fn ticks_cover_the_range_on_round_values() {
        // 0 … 10 s on a 2 s step: 0, 2, …, 10 (both ends included)
        let t = ticks(0.0, 10.0, 1.6);
        let v: Vec<f64> = t.iter().map(|t| t.value).collect();
        assert_eq!(v, vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        assert_eq!(t[5].step, 10.0, "10 divides by the steps 2 and 10, not by 20");
        assert_eq!(t[0].step, 20.0, "0 divides by every step");
        let t = ticks_at_most(-0.0123, 0.0371, 6);
        assert!(t.len() >= 3 && t.len() <= 7, "{t:?}");
        assert!(t.iter().all(|x| x.value >= -0.0123 - 1e-12 && x.value <= 0.0371 + 1e-12));
        assert!(ticks(0.0, f64::INFINITY, 1.0).is_empty());
        assert!(ticks(0.0, 1e9, 1e-3).is_empty(), "more than 1e4 ticks are refused");
    }

    #[test]
    fn labels_show_the_step_s_decimals() {
        assert_eq!(label(0.25, 0.05), "0.25");
        assert_eq!(label(1500.0, 500.0), "1500");
        assert_eq!(label(-0.5, 0.5), "−0.5");
        assert_eq!(label(-1e-17, 0.2), "0.0");
        assert_eq!(label(3e-5, 1e-5), "3e−5");
        assert_eq!(label(2.5e6, 5e5), "2.5e6");
    }
}
