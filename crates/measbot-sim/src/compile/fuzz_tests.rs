//! A property test of the whole path text → compile → simulate on mutated valid models: never
//! a panic, never unbounded work, every refusal a message that names what is wrong (with a
//! line inside the file, where it has one), every accepted run finite in every channel.
//!
//! The mutations are token- and character-level (delete, duplicate, swap, numbers replaced by
//! 0, −1, 1e400, 1e-320 or huge integers, names by other names of the file, operators by
//! others, a `;` or a parenthesis dropped, an equation dropped or duplicated, the file cut
//! short, `der(`, `log(-…)`, `1/…` wrapped around a name), from a deterministic xorshift.
//! `MEASBOT_FUZZ_CASES=n` runs n cases instead, `MEASBOT_FUZZ_TRACE=1` prints each source
//! before it runs (to find a case that aborts the process), `MEASBOT_FUZZ_FILE=path` runs the
//! one model in that file.

use super::*;
use crate::solve::{Method, Tolerances};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::{Duration, Instant};

/// Cases of the default run.
const CASES: usize = 10_000;

/// The horizon and sample step of every run [s] (short: each case must stay cheap).
const T_END: f64 = 0.05;
const DT: f64 = 0.005;

const TOL: Tolerances = Tolerances { rtol: 1e-6, atol: 1e-9 };

/// xorshift64*: small, deterministic, good enough to pick mutations.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    /// Uniform in 0..n (n > 0).
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// An RL branch written by a student: extends OnePort, one equation.
const RL_ONEPORT: &str = "model RLCircuit
  model MyInductor
    extends Modelica.Electrical.Analog.Interfaces.OnePort;
    parameter Real L = 0.01 \"inductance\";
  equation
    L*der(i) = v;
  end MyInductor;
  Modelica.Electrical.Analog.Sources.StepVoltage source(V = 1, startTime = 0.01);
  Modelica.Electrical.Analog.Basic.Resistor r(R = 2);
  MyInductor l(L = 0.005);
  Modelica.Electrical.Analog.Basic.Ground ground;
equation
  connect(source.p, r.p);
  connect(r.n, l.p);
  connect(l.n, source.n);
  connect(source.n, ground.p);
end RLCircuit;
";

/// A DC motor from MSL components, a load inertia and viscous friction.
const DC_MOTOR: &str = "model DCMotor
  parameter Real U = 6;
  Modelica.Electrical.Analog.Sources.StepVoltage source(V = U, startTime = 0.005);
  Modelica.Electrical.Analog.Basic.Resistor resistor(R = 1.63);
  Modelica.Electrical.Analog.Basic.Inductor inductor(L = 4.6e-3, i(start = 0, fixed = true));
  Modelica.Electrical.Analog.Basic.RotationalEMF emf(k = 0.0533);
  Modelica.Electrical.Analog.Basic.Ground ground;
  Modelica.Mechanics.Rotational.Components.Inertia rotor(J = 2.5e-5);
  Modelica.Mechanics.Rotational.Components.Damper friction(d = 1e-5);
  Modelica.Mechanics.Rotational.Components.Fixed fixed;
equation
  connect(source.p, resistor.p);
  connect(resistor.n, inductor.p);
  connect(inductor.n, emf.p);
  connect(emf.n, source.n);
  connect(source.n, ground.p);
  connect(emf.flange, rotor.flange_a);
  connect(rotor.flange_b, friction.flange_a);
  connect(friction.flange_b, fixed.flange);
end DCMotor;
";

/// Two inertias joined rigidly (index reduction) under a torque.
const TWO_INERTIAS: &str = "model RigidJoint
  Modelica.Mechanics.Rotational.Sources.Torque torque;
  Modelica.Blocks.Sources.Constant T(k = 0.2);
  Modelica.Mechanics.Rotational.Components.Inertia j1(J = 1e-3);
  Modelica.Mechanics.Rotational.Components.Inertia j2(J = 3e-3, w(start = 1));
equation
  connect(T.y, torque.tau);
  connect(torque.flange, j1.flange_a);
  connect(j1.flange_b, j2.flange_a);
end RigidJoint;
";

/// A ball dropped from 2 mm: impacts within the horizon.
const BOUNCING_BALL: &str = "model Ball
  parameter Real e = 0.8 \"restitution\", g = 9.81;
  Real h(start = 0.002, fixed = true);
  Real v(start = 0, fixed = true);
equation
  der(h) = v;
  der(v) = -g;
  when h <= 0 then
    reinit(v, -e*pre(v));
  end when;
end Ball;
";

/// If-expressions, an initial equation, an assert, elementary functions.
const MIXED: &str = "model Mixed
  parameter Real a = 2, b = 0.5, limit = 100;
  parameter Real c = a*b + 1;
  Real x(start = 1);
  Real y;
  Real z(min = -1e6, max = 1e6);
initial equation
  x = a/2;
equation
  der(x) = if x > b then -a*x else -b*c;
  y = if time < 0.02 then sqrt(x + 1) else log(x + 2);
  z = x*y + exp(-time)/c;
  assert(abs(x) < limit, \"x out of range\");
end Mixed;
";

/// A saturating inductor Φ = k1·atan(k2·i) in series with a resistor (Newton in every step).
const NONLINEAR_INDUCTOR: &str = "model Saturation
  model NonlinearInductor
    extends Modelica.Electrical.Analog.Interfaces.OnePort;
    parameter Real k1 = 0.004, k2 = 0.8;
    Real Phi(start = 0, fixed = true) \"flux\";
  equation
    Phi = k1*atan(k2*i);
    der(Phi) = v;
  end NonlinearInductor;
  Modelica.Electrical.Analog.Sources.ConstantVoltage source(V = 2);
  Modelica.Electrical.Analog.Basic.Resistor resistor(R = 1.15);
  NonlinearInductor coil;
  Modelica.Electrical.Analog.Basic.Ground ground;
equation
  connect(source.p, resistor.p);
  connect(resistor.n, coil.p);
  connect(coil.n, source.n);
  connect(source.n, ground.p);
end Saturation;
";

/// The Modelica string literals of a Rust source that start with `model ` or `package `
/// (the test models of tests.rs), unescaped.
fn model_literals(rust: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = rust;
    while let Some(k) = rest.find('"') {
        let after = &rest[k + 1..];
        // the literal's end: the next unescaped quote
        let mut text = String::new();
        let mut chars = after.char_indices();
        let mut end = after.len();
        while let Some((i, c)) = chars.next() {
            match c {
                '\\' => match chars.next() {
                    Some((_, 'n')) => text.push('\n'),
                    Some((_, 't')) => text.push('\t'),
                    Some((_, other)) => text.push(other),
                    None => {}
                },
                '"' => {
                    end = i;
                    break;
                }
                c => text.push(c),
            }
        }
        if (text.starts_with("model ") || text.starts_with("package ")) && text.contains("end ") {
            out.push(text);
        }
        rest = after.get(end + 1..).unwrap_or("");
    }
    out
}

fn corpus() -> Vec<String> {
    let mut c: Vec<String> = [RL_ONEPORT, DC_MOTOR, TWO_INERTIAS, BOUNCING_BALL, MIXED, NONLINEAR_INDUCTOR]
        .iter()
        .map(|s| s.to_string())
        .collect();
    c.push(include_str!("testdata/student_rl.mo").to_string());
    c.push(crate::modelica::import_tests::MOTOR.replace("startTime = 0)", "startTime = 0.01)"));
    c.extend(model_literals(include_str!("tests.rs")));
    c
}

/// A token of the mutator: its text and kind.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Kind {
    Space,
    Ident,
    Number,
    Str,
    Op,
}

fn tokens(src: &str) -> Vec<(Kind, String)> {
    let cs: Vec<char> = src.chars().collect();
    let mut out = Vec::new();
    let mut k = 0;
    while k < cs.len() {
        let start = k;
        let c = cs[k];
        let kind = if c.is_whitespace() {
            while k < cs.len() && cs[k].is_whitespace() {
                k += 1;
            }
            Kind::Space
        } else if c.is_alphabetic() || c == '_' {
            while k < cs.len() && (cs[k].is_alphanumeric() || cs[k] == '_' || cs[k] == '.') {
                k += 1;
            }
            Kind::Ident
        } else if c.is_ascii_digit() {
            while k < cs.len()
                && (cs[k].is_ascii_digit()
                    || cs[k] == '.'
                    || cs[k] == 'e'
                    || cs[k] == 'E'
                    || ((cs[k] == '-' || cs[k] == '+') && matches!(cs[k - 1], 'e' | 'E')))
            {
                k += 1;
            }
            Kind::Number
        } else if c == '"' {
            k += 1;
            while k < cs.len() && cs[k] != '"' {
                k += 1;
            }
            k = (k + 1).min(cs.len());
            Kind::Str
        } else {
            let two: String = cs[k..(k + 2).min(cs.len())].iter().collect();
            k += if ["==", "<=", ">=", "<>", ":="].contains(&two.as_str()) {
                2
            } else {
                1
            };
            Kind::Op
        };
        out.push((kind, cs[start..k].iter().collect()));
    }
    out
}

const NUMBERS: &[&str] = &[
    "0",
    "-1",
    "1e400",
    "1e-320",
    "99999999999999999999999999",
    "0.0",
    "1e308",
    "-1e308",
    "1e-300",
    "2",
    "1e9",
];
const OPERATORS: &[&str] = &[
    "+", "-", "*", "/", "^", "<", ">", "==", "=", ":=", "(", ")", ";", ",", ".", "<>", "and", "not",
];
const WRAPS: &[(&str, &str)] = &[
    ("der(", ")"),
    ("der(", ""),
    ("log(-1 - ", ")"),
    ("log(", ")"),
    ("sqrt(-1 - ", ")"),
    ("1/(", " - "),
    ("1/(0*", ")"),
    ("exp(1e3*", ")"),
    ("(", ""),
    ("pre(", ")"),
    ("tan(", ")"),
    ("acos(2 + ", ")"),
    ("0^(-", ")"),
];
const SNIPPETS: &[&str] = &[
    "assert(false, \"fuzzed assert\");",
    "assert(time < 0.02, \"too late\");",
    "Real q = 1/0;",
    "parameter Real p = 1e400;",
    "parameter Real p = p;",
    "Real w; equation der(w) = w*w*1e6;",
    "when time > 0.01 then reinit(x, 1); end when;",
    "der(x) = 1/(x - x);",
    "x = log(-1 - time);",
    "initial equation",
    "equation",
    "end",
    "extends Modelica.Electrical.Analog.Interfaces.OnePort;",
    "Real y(start = 1e400);",
    "connect(a, b);",
    "0 = 0;",
    "if time > 0.01 then x = 1; end if;",
    "for i in 1:3 loop end for;",
    "Real a[2];",
];

/// One random mutation of `src` (`depth` more of them stacked on the result).
fn mutate(src: &str, rng: &mut Rng, depth: usize) -> String {
    let mut toks = tokens(src);
    let solid: Vec<usize> = (0..toks.len()).filter(|&k| toks[k].0 != Kind::Space).collect();
    let of = |toks: &[(Kind, String)], kind: Kind| -> Vec<usize> { (0..toks.len()).filter(|&k| toks[k].0 == kind).collect() };
    let join = |toks: &[(Kind, String)]| toks.iter().map(|t| t.1.as_str()).collect::<String>();
    if solid.is_empty() {
        return src.to_string();
    }
    // the kinds below, weighted towards those that keep the file parsing
    const WEIGHTS: [usize; 14] = [1, 1, 1, 4, 3, 1, 1, 3, 1, 1, 4, 2, 1, 3];
    let mut pick = rng.below(WEIGHTS.iter().sum());
    let kind = WEIGHTS
        .iter()
        .position(|&w| {
            let hit = pick < w;
            pick = pick.saturating_sub(w);
            hit
        })
        .unwrap_or(0);
    let out = match kind {
        0 => {
            let k = *rng.pick(&solid);
            toks.remove(k);
            join(&toks)
        }
        1 => {
            let k = *rng.pick(&solid);
            let t = toks[k].clone();
            toks.insert(k, (Kind::Space, " ".into()));
            toks.insert(k, t);
            join(&toks)
        }
        2 => {
            let i = rng.below(solid.len());
            let j = (i + 1 + rng.below(3)).min(solid.len() - 1);
            toks.swap(solid[i], solid[j]);
            join(&toks)
        }
        3 => {
            let nums = of(&toks, Kind::Number);
            if let Some(&k) = (!nums.is_empty()).then(|| rng.pick(&nums)) {
                toks[k].1 = rng.pick(NUMBERS).to_string();
            }
            join(&toks)
        }
        4 => {
            let ids = of(&toks, Kind::Ident);
            if !ids.is_empty() {
                let k = *rng.pick(&ids);
                let other = toks[*rng.pick(&ids)].1.clone();
                toks[k].1 = other;
            }
            join(&toks)
        }
        5 => {
            let ops = of(&toks, Kind::Op);
            if !ops.is_empty() {
                let k = *rng.pick(&ops);
                toks[k].1 = rng.pick(OPERATORS).to_string();
            }
            join(&toks)
        }
        6 => {
            let semis: Vec<usize> = (0..toks.len()).filter(|&k| toks[k].1 == ";").collect();
            if !semis.is_empty() {
                toks.remove(*rng.pick(&semis));
            }
            join(&toks)
        }
        7 => {
            // drop or duplicate a line with an equation (or a declaration)
            let mut lines: Vec<&str> = src.lines().collect();
            let eqs: Vec<usize> = (0..lines.len())
                .filter(|&k| lines[k].contains('=') || lines[k].contains("connect("))
                .collect();
            if !eqs.is_empty() {
                let k = *rng.pick(&eqs);
                if rng.below(2) == 0 {
                    lines.remove(k);
                } else {
                    lines.insert(k, lines[k]);
                }
            }
            lines.join("\n")
        }
        8 => {
            let parens: Vec<usize> = (0..toks.len()).filter(|&k| toks[k].1 == "(" || toks[k].1 == ")").collect();
            if !parens.is_empty() && rng.below(2) == 0 {
                toks.remove(*rng.pick(&parens));
            } else {
                let k = *rng.pick(&solid);
                toks.insert(k, (Kind::Op, if rng.below(2) == 0 { "(" } else { ")" }.into()));
            }
            join(&toks)
        }
        9 => {
            let cut = rng.below(src.len() + 1);
            let cut = (0..=cut).rev().find(|&c| src.is_char_boundary(c)).unwrap_or(0);
            src[..cut].to_string()
        }
        10 => {
            // wrap a name (after the first `equation`, where expressions are) in a call
            let eq_at = toks.iter().position(|t| t.1 == "equation").unwrap_or(0);
            let ids: Vec<usize> = of(&toks, Kind::Ident).into_iter().filter(|&k| k > eq_at).collect();
            if !ids.is_empty() {
                let k = *rng.pick(&ids);
                let (open, close) = rng.pick(WRAPS);
                let close = if *close == " - " {
                    format!(" - {})", toks[k].1)
                } else {
                    close.to_string()
                };
                toks[k].1 = format!("{open}{}{close}", toks[k].1);
            }
            join(&toks)
        }
        11 => {
            // a snippet on a line of its own
            let mut lines: Vec<&str> = src.lines().collect();
            let k = rng.below(lines.len() + 1);
            lines.insert(k, *rng.pick(SNIPPETS));
            lines.join("\n")
        }
        12 => {
            // character level: delete, insert or replace one character
            let mut cs: Vec<char> = src.chars().collect();
            let k = rng.below(cs.len().max(1));
            let pool: Vec<char> = "()[];,.=+-*/^<>\"'{}#:0123456789eExyz _\n\\é∂".chars().collect();
            match rng.below(3) {
                0 if !cs.is_empty() => {
                    cs.remove(k);
                }
                1 => cs.insert(k.min(cs.len()), *rng.pick(&pool)),
                _ if !cs.is_empty() => cs[k] = *rng.pick(&pool),
                _ => {}
            }
            cs.into_iter().collect()
        }
        _ => {
            // a parameter (a modifier value) set to 0: division by zero in the equations
            let nums = of(&toks, Kind::Number);
            let after_eq: Vec<usize> = nums
                .into_iter()
                .filter(|&k| toks[..k].iter().rev().find(|t| t.0 != Kind::Space).is_some_and(|t| t.1 == "="))
                .collect();
            if !after_eq.is_empty() {
                let k = *rng.pick(&after_eq);
                toks[k].1 = "0".into();
            }
            join(&toks)
        }
    };
    if depth > 0 {
        mutate(&out, rng, depth - 1)
    } else {
        out
    }
}

/// What one case came to.
enum Outcome {
    Refused,
    Simulated,
    Violation(String),
}

/// Checks that an error names what is wrong.
fn check_error(e: &CompileError, src: &str) -> Result<(), String> {
    let text = e.to_string();
    // (one more: the end of a file that ends with a newline)
    let lines = src.lines().count().max(1) + 1;
    if text.trim().is_empty() {
        return Err("an empty message".into());
    }
    if e.line > lines {
        return Err(format!("line {} beyond the file ({lines} lines): {text}", e.line));
    }
    let named = match &e.problem {
        Problem::Syntax { expected, found } => !expected.trim().is_empty() && !found.trim().is_empty(),
        Problem::UnknownClass { name } | Problem::UnknownName { name } => !name.trim().is_empty(),
        Problem::UnknownModifier { name, class } => !name.trim().is_empty() && !class.trim().is_empty(),
        Problem::UnknownOverride { path } => !path.is_empty(),
        Problem::Unsupported { construct } => !construct.trim().is_empty(),
        Problem::NotEvaluable { reason } | Problem::BadConnect { reason } => !reason.trim().is_empty(),
        Problem::ParameterCycle { cycle } => !cycle.is_empty(),
        Problem::Duplicate { name, first_line } => !name.trim().is_empty() && *first_line > 0,
        Problem::Recursive { chain } => chain.len() >= 2,
        Problem::TooDeep { what, limit } => !what.is_empty() && *limit > 0,
        Problem::UnbalancedIf { counts } => counts.len() >= 2,
        Problem::Unbalanced { detail, .. } => !detail.is_empty() && detail.iter().all(|d| !d.trim().is_empty()),
        Problem::Singular { equations, .. } => !equations.is_empty(),
        Problem::UnknownOutput { path, .. } => !path.is_empty(),
        // a NaN shown as a value names no cause
        Problem::Simulation { reason, .. } => !reason.trim().is_empty() && !reason.contains("= NaN"),
    };
    if !named {
        return Err(format!("a message that names nothing: {text} ({:?})", e.problem));
    }
    Ok(())
}

fn run_case(src: &str) -> Outcome {
    let model = match compile_source(src, None, &[]) {
        Ok(m) => m,
        Err(e) => {
            if std::env::var_os("MEASBOT_FUZZ_TRACE").is_some() {
                eprintln!("=> {e}");
            }
            return match check_error(&e, src) {
                Ok(()) => Outcome::Refused,
                Err(v) => Outcome::Violation(format!("compile: {v}")),
            };
        }
    };
    let outputs = model.variable_names();
    match model.simulate(&outputs, T_END, DT, Method::Auto, TOL) {
        Ok(run) => {
            for c in &run.channels {
                if let Some(k) = c.values.iter().position(|v| !v.is_finite()) {
                    return Outcome::Violation(format!("channel {} is {} at t = {}", c.name, c.values[k], run.times[k]));
                }
            }
            Outcome::Simulated
        }
        Err(e) => match check_error(&e, src) {
            Ok(()) if std::env::var_os("MEASBOT_FUZZ_TRACE").is_some() => {
                eprintln!("=> {e}");
                Outcome::Refused
            }
            Ok(()) => Outcome::Refused,
            Err(v) => Outcome::Violation(format!("simulate: {v}")),
        },
    }
}

#[test]
fn mutated_models_are_compiled_or_refused_by_name_and_never_panic_hang_or_give_nan() {
    let cases: usize = std::env::var("MEASBOT_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(CASES);
    let trace = std::env::var_os("MEASBOT_FUZZ_TRACE").is_some();
    if let Some(path) = std::env::var_os("MEASBOT_FUZZ_FILE") {
        // one source, to look at a case
        let src = std::fs::read_to_string(path).unwrap_or_default();
        let t0 = Instant::now();
        let outcome = run_case(&src);
        eprintln!(
            "{:.3} s: {}",
            t0.elapsed().as_secs_f64(),
            match outcome {
                Outcome::Refused => "refused".to_string(),
                Outcome::Simulated => "simulated".to_string(),
                Outcome::Violation(v) => v,
            }
        );
        return;
    }
    let seeds = corpus();
    // the corpus itself: the hand-written models compile and simulate
    for s in &seeds[..8] {
        assert!(matches!(run_case(s), Outcome::Simulated), "a seed does not simulate:\n{s}");
    }
    let started = Instant::now();
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let (mut refused, mut simulated) = (0usize, 0usize);
    let mut failures: Vec<String> = Vec::new();
    let mut slowest = (Duration::ZERO, String::new());
    for case in 0..cases {
        let seed = &seeds[case % seeds.len()];
        let depth = if rng.below(3) == 0 { 1 + rng.below(2) } else { 0 };
        let src = mutate(seed, &mut rng, depth);
        if trace {
            eprintln!("--- case {case}\n{src}");
        }
        let t0 = Instant::now();
        let outcome = catch_unwind(AssertUnwindSafe(|| run_case(&src)));
        let took = t0.elapsed();
        if trace {
            eprintln!("({:.3} s)", took.as_secs_f64());
        }
        if took > slowest.0 {
            slowest = (took, src.clone());
        }
        match outcome {
            Ok(Outcome::Refused) => refused += 1,
            Ok(Outcome::Simulated) => simulated += 1,
            Ok(Outcome::Violation(v)) => failures.push(format!("case {case}: {v}\n{src}")),
            Err(p) => {
                let msg = p
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_default();
                failures.push(format!("case {case}: panic: {msg}\n{src}"));
            }
        }
    }
    eprintln!(
        "{cases} mutated models in {:.1} s: {simulated} simulated, {refused} refused, {} violations; slowest case {:.2} s",
        started.elapsed().as_secs_f64(),
        failures.len(),
        slowest.0.as_secs_f64()
    );
    assert!(
        failures.is_empty(),
        "{} of {cases} cases break the property; the first ones:\n\n{}",
        failures.len(),
        failures.iter().take(8).cloned().collect::<Vec<_>>().join("\n\n")
    );
    // bounded work: no case takes more than a few seconds, even on a loaded machine
    assert!(slowest.0 < Duration::from_secs(20), "a case took {:?}:\n{}", slowest.0, slowest.1);
}

// The defects the property test found, each with the smallest model that showed it.

/// Compiles and simulates `src` over [`T_END`], expecting an error.
fn refusal(src: &str) -> CompileError {
    let m = match compile_source(src, None, &[]) {
        Ok(m) => m,
        Err(e) => return e,
    };
    match m.simulate(&[], T_END, DT, Method::Auto, TOL) {
        Ok(_) => panic!("simulated:\n{src}"),
        Err(e) => e,
    }
}

#[test]
fn an_element_declared_twice_is_named_not_flattened_into_an_endless_index_reduction() {
    // the second ramp took the first one's variables: a structurally singular model that
    // index reduction differentiated until memory ran out
    let src = "model Clip
  Modelica.Blocks.Sources.Ramp ramp(height = 4, duration = 1);
  Modelica.Blocks.Sources.Ramp ramp(height = 4, duration = 1);
  Modelica.Blocks.Nonlinear.Limiter limiter(uMax = 1);
equation
  connect(ramp.y, limiter.u);
end Clip;";
    let e = refusal(src);
    assert_eq!(
        e.problem,
        Problem::Duplicate {
            name: "ramp".into(),
            first_line: 2
        },
        "{e}"
    );
    assert_eq!(e.line, 3, "{e}");
}

#[test]
fn a_class_that_contains_itself_is_refused_with_the_chain_not_a_stack_overflow() {
    let e = refusal("model M\n  Real x;\n  M sub;\nequation\n  der(x) = -x;\nend M;");
    assert_eq!(
        e.problem,
        Problem::Recursive {
            chain: vec!["M".into(), "M".into()]
        },
        "{e}"
    );
    assert_eq!(e.line, 3, "{e}");
    let e = refusal("package P\n  model A\n    B b;\n  end A;\n  model B\n    A a;\n  end B;\n  model Top\n    A a;\n  end Top;\nend P;");
    assert_eq!(
        e.problem,
        Problem::Recursive {
            chain: vec!["P.A".into(), "P.B".into(), "P.A".into()]
        },
        "{e}"
    );
}

#[test]
fn index_reduction_of_a_singular_model_stops_at_its_budget_and_names_the_equations_as_written() {
    // x is fixed twice, y by nothing: every differentiation of the products grows them
    let src = "model S
  Real x;
  Real y;
equation
  x*x*sin(x)*exp(x) = 1;
  x*cos(x)*x = 2;
end S;";
    let e = refusal(src);
    let Problem::Singular { equations, unknowns } = &e.problem else {
        panic!("{e}");
    };
    assert_eq!(equations, &["x*x*sin(x)*exp(x) = 1", "x*cos(x)*x = 2"], "{e}");
    assert_eq!(unknowns, &["x"], "{e}");
    assert_eq!(e.line, 5, "{e}");
}

#[test]
fn a_solution_the_solver_cannot_follow_stops_it_within_a_budget_with_a_message() {
    // steps of 1e-16 s from a start at −1e308 m/s: 5 million of them took 9 s
    let e = refusal(&BOUNCING_BALL.replace("Real v(start = 0", "Real v(start = -1e308"));
    assert!(e.to_string().contains("steps in a row shorter than"), "{e}");
    // a 1e26 Hz source: steps the solver accepts, but far too many (27 s)
    let src = "model Filtered
  Modelica.Blocks.Sources.Sine sine(f = 99999999999999999999999999);
  Modelica.Blocks.Continuous.FirstOrder lag(k = 2, T = 0.05);
equation
  connect(sine.y, lag.u);
end Filtered;";
    let e = refusal(src);
    assert!(e.to_string().contains("the equations were evaluated"), "{e}");
    // a linear state with a huge rate takes the exact ZOH path: i = 5e25·t, no solver to outrun
    let m = compile_source(
        "model M\n  Real i(start = 0, fixed = true);\nequation\n  2*der(i) = 99999999999999999999999999;\nend M;",
        None,
        &[],
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let r = m.simulate(&[], T_END, DT, Method::Auto, TOL).unwrap_or_else(|e| panic!("{e}"));
    assert!(r.method.starts_with("exact-zoh"), "{}", r.method);
    for (t, i) in r.times.iter().zip(&r.channels[0].values) {
        assert!((i - 5e25 * t).abs() <= 1e-12 * 5e25 * t, "t = {t}: {i}");
    }
}

#[test]
fn an_equation_that_fails_during_the_run_is_named_with_its_time_not_hidden_by_the_solver() {
    // the log's argument turns negative at t = 0.01 s
    let src = "model L\n  Real x(start = 0.99, fixed = true);\n  Real y;\nequation\n  der(x) = 1;\n  y = log(1 - x);\nend L;";
    let e = refusal(src);
    let Problem::Simulation { time, reason } = &e.problem else {
        panic!("{e}");
    };
    assert!(reason.contains("y = log(1 - x)"), "{e}");
    assert!((0.009..0.011).contains(time), "{e}");
    // a division by (nearly) zero in an equation solved in one step
    let e = refusal("model M\n  Real y;\nequation\n  1e-320*y = 1;\nend M;");
    assert!(e.to_string().contains("1e-320*y = 1 gives y = inf"), "{e}");
}

#[test]
fn a_failing_assert_gives_its_message_time_and_line() {
    let src = "model A\n  Real x(start = 0, fixed = true);\nequation\n  der(x) = 1;\n  assert(x < 0.02, \"x too large\");\nend A;";
    let e = refusal(src);
    assert_eq!(e.line, 5, "{e}");
    assert_eq!(e.element, "A", "{e}");
    let Problem::Simulation { time, reason } = &e.problem else {
        panic!("{e}");
    };
    assert_eq!(reason, "assert fails: x too large");
    assert!((0.02..0.03).contains(time), "{e}");
}

#[test]
fn a_number_beyond_the_range_of_real_is_refused_not_an_infinite_start() {
    let e = refusal("model M\n  Real i(start = 1e400, fixed = true);\nequation\n  2*der(i) = 1;\nend M;");
    assert_eq!(e.line, 2, "{e}");
    assert!(
        matches!(&e.problem, Problem::NotEvaluable { reason } if reason.contains("'1e400' has no finite value")),
        "{e}"
    );
}

#[test]
fn a_reinit_to_no_number_names_the_clause_and_the_state() {
    let e = refusal(&BOUNCING_BALL.replace("reinit(v, -e*pre(v))", "reinit(v, -sqrt(-1 - e)*pre(v))"));
    let Problem::Simulation { time, reason } = &e.problem else {
        panic!("{e}");
    };
    assert!(reason.starts_with("when h <= 0: reinit(v, …) gives NaN"), "{e}");
    // the impact of a ball dropped from 2 mm
    assert!((time - (2.0 * 0.002 / 9.81f64).sqrt()).abs() < 1e-6, "{e}");
}

#[test]
fn one_fast_mode_alone_is_integrated_by_bdf_not_run_into_the_budget_by_an_explicit_method() {
    // L/R = 5 ps: a stiffness ratio needs two modes, and Tsit45 took two million evaluations
    let src = RL_ONEPORT.replace("r(R = 2)", "r(R = 1e9)");
    let m = compile_source(&src, None, &[]).unwrap_or_else(|e| panic!("{e}"));
    let r = m
        .simulate(&["l.i".into()], T_END, DT, Method::Auto, TOL)
        .unwrap_or_else(|e| panic!("{e}"));
    // linear in what the derivatives need (the resistor's heat output aside): exact ZOH, or
    // BDF — never the explicit method
    assert!(r.method.starts_with("bdf") || r.method.starts_with("exact-zoh"), "{}", r.method);
    let last = *r.channels[0].values.last().unwrap();
    assert!((last - 1e-9).abs() < 1e-15, "{last}");
}

#[test]
fn a_problem_in_library_text_is_reported_at_the_line_of_the_file_that_brings_it_in() {
    // the unconnected flange of a torque source: its equation is written in the MSL subset
    // (line 300 and more of it), the file has 6 lines; the torque is declared on line 2
    let src = "model Free
  Modelica.Mechanics.Rotational.Sources.Torque torque;
  Modelica.Blocks.Sources.Constant T(k = 1);
equation
  connect(T.y, torque.tau);
end Free;";
    let e = refusal(src);
    assert!(matches!(e.problem, Problem::Singular { .. }), "{e}");
    assert_eq!(e.line, 2, "{e}");
    assert!(e.element.starts_with("torque"), "{e}");
    // OnePort's equations, inherited twice by a class of the file: at the class's extends
    let src = include_str!("testdata/student_rl.mo").replace(
        "extends Modelica.Electrical.Analog.Interfaces.OnePort;",
        "extends Modelica.Electrical.Analog.Interfaces.OnePort;\n    extends Modelica.Electrical.Analog.Interfaces.OnePort;",
    );
    let e = refusal(&src);
    assert!(matches!(e.problem, Problem::Duplicate { .. }), "{e}");
    assert!(e.line <= src.lines().count(), "{e}");
}
