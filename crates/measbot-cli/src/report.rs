//! Text, CSV and JSON renderings of parameters, runs, analyses and sweeps.

use measbot_sim::analysis::Analysis;
use measbot_sim::params::{fmt_num, ParamKey, Parameters};
use measbot_sim::scenario::{Run, SimResult};
use serde_json::{json, Value};
use std::fmt::Write;

/// `params` as a table with derivations.
pub fn params_text(p: &Parameters) -> String {
    let mut s = String::new();
    let mut group = None;
    for i in p.list() {
        if group != Some(i.group) {
            let _ = writeln!(s, "\n[{:?}]", i.group);
            group = Some(i.group);
        }
        let _ = writeln!(
            s,
            "{:<30} {:<12} {:>14} {:<10} {}{}",
            i.key,
            i.symbol,
            fmt_num(i.value),
            i.unit,
            i.meaning,
            if i.estimate { " (ESTIMATE)" } else { "" }
        );
        let _ = writeln!(s, "{:<43} source: {}", "", i.source);
        let _ = writeln!(s, "{:<43} derivation: {}", "", i.derivation);
        let _ = writeln!(s, "{:<43} allowed: {}", "", i.range_text());
    }
    s
}

/// `simulate --format json`.
pub fn simulate_json(run: &Run, res: &SimResult) -> String {
    let mut data = serde_json::Map::new();
    data.insert("time".into(), json!(res.times));
    for c in &res.channels {
        data.insert(c.name.clone(), json!(c.values));
    }
    let v = json!({
        "scenario": run.scenario.name(),
        "columns": std::iter::once("time".to_string()).chain(res.channels.iter().map(|c| c.name.clone())).collect::<Vec<_>>(),
        "units": std::iter::once("s").chain(res.channels.iter().map(|c| c.unit)).collect::<Vec<_>>(),
        "data": Value::Object(data),
        "states": res.state_info,
        "notes": res.notes,
        "solver": res.stats,
        "block_diagram": res.block_diagram,
    });
    // a Value's Display is its JSON text: infallible
    v.to_string()
}

fn opt(v: Option<f64>, unit: &str) -> String {
    v.map(|x| format!("{} {unit}", fmt_num(x))).unwrap_or_else(|| "—".into())
}

/// `analyse --format text`.
pub fn analysis_text(run: &Run, a: &Analysis) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "scenario {}: {}", run.scenario.name(), run.description());
    let changed = run.differences();
    if !changed.is_empty() {
        let _ = writeln!(
            s,
            "changed from the scenario's defaults: {}",
            changed.iter().map(|(k, v)| format!("{k}={v}")).collect::<Vec<_>>().join(" ")
        );
    }
    let _ = writeln!(s, "\nstates ({}):", a.states.len());
    for st in &a.states {
        let _ = writeln!(s, "  {:<30}  {}", measbot_sim::signals::with_unit(&st.name, st.unit), st.reason);
    }
    for n in &a.notes {
        let _ = writeln!(s, "  note: {n}");
    }
    let _ = writeln!(s, "\nmodes ({}):", a.operating_point);
    let _ = writeln!(
        s,
        "  {:>12} {:>10} {:>12}  shape (kinetic energy share)",
        "f_n [Hz]", "ζ", "f_d [Hz]"
    );
    for (k, m) in a.modes.iter().enumerate() {
        let _ = writeln!(
            s,
            "  {:>12.4} {:>10.5} {:>12.4}  {}{}",
            m.frequency_hz,
            m.damping_ratio,
            m.damped_frequency_hz,
            m.shape_text(),
            if a.dominant_mode == Some(k) {
                "   ← dominant in the response"
            } else {
                ""
            }
        );
    }
    for p in &a.real_poles {
        let _ = writeln!(s, "  real pole λ = {:.6e} 1/s, τ = {}", p.eigenvalue, opt(p.time_constant_s, "s"));
    }
    let tc = &a.time_constants;
    let _ = writeln!(
        s,
        "\ntime constants (63.2 % of final value, inductance {}):\n  electrical τe = {:.4} ms (data sheet {:.2} ms)\n  mechanical τm = {:.4} ms (data sheet {:.1} ms)\n  {}",
        tc.inductance_model,
        tc.electrical_s * 1e3,
        tc.datasheet_electrical_s * 1e3,
        tc.mechanical_s * 1e3,
        tc.datasheet_mechanical_s * 1e3,
        tc.explanation
    );
    if let Some(m) = &a.step_metrics {
        let _ = writeln!(s, "\n{}", m.summary());
    }
    let _ = writeln!(s, "\nlimits (Task 9):");
    for l in &a.limits {
        let _ = writeln!(
            s,
            "  {:<8} {:<26} {}{}",
            l.status(),
            l.key,
            l.outcome_text(),
            l.note.as_ref().map(|n| format!("\n           ({n})")).unwrap_or_default()
        );
    }
    if !a.sensitivity.is_empty() {
        let _ = writeln!(
            s,
            "\nwhat reduces the oscillation (Task 12): the dominant mode's Δζ for a stated change of each parameter\n(+10 %, or 1 % of the slider span for a zero default), linearised (eigenvalue derivative y·∂A/∂p·v), sorted by |Δζ|:"
        );
        for x in a
            .sensitivity
            .iter()
            .filter(|x| x.d_damping_ratio_per_unit != 0.0 || x.d_frequency_hz_per_unit != 0.0)
        {
            let _ = writeln!(
                s,
                "  {:<26} {:<30} Δζ = {:+.4e}   Δf_n = {:+.4e} Hz   (∂ζ/∂p = {:+.4e} per {})",
                x.key, x.stated_change_text, x.d_damping_ratio_for_change, x.d_frequency_hz_for_change, x.d_damping_ratio_per_unit, x.unit
            );
        }
    }
    let st = &a.solver;
    let _ = writeln!(
        s,
        "\nsolver: {} — {} steps, {} rejected, {} RHS, {} Jacobians, {} LU, {} expm, {:.2} ms",
        st.method,
        st.steps,
        st.rejected_steps,
        st.rhs_evaluations,
        st.jacobian_evaluations,
        st.lu_factorizations,
        st.matrix_exponentials,
        st.wall_ms
    );
    if !a.solver_comparison.is_empty() {
        let _ = writeln!(s, "\nTask 10, solver cost (rtol 1e-6, atol 1e-8):");
        for r in &a.solver_comparison {
            let _ = writeln!(
                s,
                "  {:<40} {} states, stiffness ratio {}: {} steps, {} rejected, {} RHS, {:.2} ms",
                r.configuration,
                r.states,
                r.stiffness_text(),
                r.solver.steps,
                r.solver.rejected_steps,
                r.solver.rhs_evaluations,
                r.solver.wall_ms
            );
        }
    }
    if let Some(d) = &a.distance {
        let _ = writeln!(
            s,
            "\ndistance measurement (chapter 1): surfaces at {} m and {} m, approach at {} m/s",
            fmt_num(d.lower_surface_m),
            fmt_num(d.upper_surface_m),
            fmt_num(d.approach_speed_m_per_s)
        );
        for t in &d.triggers {
            let _ = writeln!(
                s,
                "  trigger at the {} surface: t = {:.9} s, screw φ₂ = {:.9} rad → {:.6} mm, arm {:.6} mm at {:+.3} mm/s, spring deflection {:+.3} µm",
                t.surface,
                t.time_s,
                t.screw_angle_rad,
                t.screw_position_m * 1e3,
                t.arm_position_m * 1e3,
                t.arm_velocity_m_per_s * 1e3,
                t.spring_deflection_m * 1e6
            );
        }
        let _ = writeln!(s, "  {}", d.explanation);
    }
    if let Some(le) = &a.loop_effect {
        let _ = writeln!(s, "\nspeed loop (section 1.2.2): {}", le.explanation);
    }
    if let Some(b) = &a.block_diagram {
        let _ = writeln!(
            s,
            "\nTask 2, block diagram vs component model: max |Δi| = {:.3e} A, max |Δω| = {:.3e} rad/s ({:.2e} relative). {}",
            b.max_current_difference_a, b.max_speed_difference_rad_per_s, b.max_relative_difference, b.explanation
        );
    }
    s
}

fn sweep_row(a: &Analysis) -> Vec<(&'static str, Option<f64>)> {
    let dom = a.dominant_mode.map(|d| &a.modes[d]);
    let sm = a.step_metrics.as_ref();
    vec![
        ("dominant_frequency_hz", dom.map(|m| m.frequency_hz)),
        ("dominant_damping_ratio", dom.map(|m| m.damping_ratio)),
        ("oscillation_frequency_hz", sm.and_then(|m| m.oscillation_frequency_hz)),
        ("logarithmic_decrement", sm.and_then(|m| m.logarithmic_decrement)),
        ("peak", sm.map(|m| m.peak_value)),
        ("settling_time_s", sm.and_then(|m| m.settling_time_s)),
        ("electrical_s", Some(a.time_constants.electrical_s)),
        ("mechanical_s", Some(a.time_constants.mechanical_s)),
        ("limits_exceeded", Some(a.limits.iter().filter(|l| l.exceeded).count() as f64)),
        ("measured_distance_m", a.distance.as_ref().and_then(|d| d.measured_distance_m)),
        ("distance_error_m", a.distance.as_ref().and_then(|d| d.error_m)),
        (
            "deflection_difference_m",
            a.distance.as_ref().and_then(|d| d.deflection_difference_m),
        ),
        ("quasi_static_error_m", a.distance.as_ref().map(|d| d.quasi_static_error_m)),
    ]
}

/// `sweep --format csv`.
pub fn sweep_csv(key: ParamKey, rows: &[(f64, Analysis)]) -> String {
    let mut s = String::new();
    if let Some((_, a)) = rows.first() {
        let _ = writeln!(s, "{key},{}", sweep_row(a).iter().map(|c| c.0).collect::<Vec<_>>().join(","));
    }
    for (v, a) in rows {
        let cols: Vec<String> = sweep_row(a)
            .iter()
            .map(|c| c.1.map(|x| format!("{x:e}")).unwrap_or_default())
            .collect();
        let _ = writeln!(s, "{v:e},{}", cols.join(","));
    }
    s
}

/// `sweep --format json`.
pub fn sweep_json(key: ParamKey, rows: &[(f64, Analysis)]) -> String {
    let v: Vec<Value> = rows
        .iter()
        .map(|(v, a)| {
            let mut m = serde_json::Map::new();
            m.insert(key.as_str().into(), json!(v));
            for (k, x) in sweep_row(a) {
                m.insert(k.into(), json!(x));
            }
            m.insert(
                "modes".into(),
                json!(a
                    .modes
                    .iter()
                    .map(|m| json!({"frequency_hz": m.frequency_hz, "damping_ratio": m.damping_ratio}))
                    .collect::<Vec<_>>()),
            );
            Value::Object(m)
        })
        .collect();
    // the alternate Display of a Value is pretty JSON: infallible
    format!("{:#}", json!({ "param": key.as_str(), "rows": v }))
}
