//! Simulating what was built: the model's variables over time and its time constants, through
//! the one import, composer and solver layer (`measbot-cli simulate --model` runs the same).

use super::document::Document;
use crate::compose::System;
use crate::error::SimError;
use crate::modelica::{ImportError, ImportedModel, SimSettings, Simulation};
use nalgebra::DMatrix;

/// One eigenvalue λ of the linearised model's dynamic part.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pole {
    /// Re λ [1/s].
    pub re: f64,
    /// Im λ [rad/s] (≥ 0: a complex pair is listed once).
    pub im: f64,
}

impl Pole {
    /// The time constant τ = −1/λ of a real, stable pole [s].
    pub fn time_constant_s(&self) -> Option<f64> {
        (self.im == 0.0 && self.re < 0.0).then(|| -1.0 / self.re)
    }

    /// The undamped natural frequency |λ|/2π of an oscillating pair [Hz].
    pub fn frequency_hz(&self) -> Option<f64> {
        (self.im > 0.0).then(|| self.re.hypot(self.im) / std::f64::consts::TAU)
    }

    /// The damping ratio ζ = −Re λ/|λ| of an oscillating pair.
    pub fn damping_ratio(&self) -> Option<f64> {
        (self.im > 0.0).then(|| -self.re / self.re.hypot(self.im))
    }

    /// The pole in words: `τ = 2.83 ms`, `f = 18.6 Hz, ζ = 0.017`, `λ = 3.2 1/s (unstable)`.
    pub fn describe(&self) -> String {
        let n = crate::params::fmt_num;
        if let Some(tau) = self.time_constant_s() {
            if tau < 1.0 {
                format!("τ = {} ms (λ = {} 1/s)", n(tau * 1e3), n(self.re))
            } else {
                format!("τ = {} s (λ = {} 1/s)", n(tau), n(self.re))
            }
        } else if let (Some(f), Some(z)) = (self.frequency_hz(), self.damping_ratio()) {
            format!("f = {} Hz, ζ = {} (λ = {} ± {}i 1/s)", n(f), n(z), n(self.re), n(self.im))
        } else if self.re == 0.0 {
            "λ = 0 (a free integrator)".into()
        } else {
            format!("λ = {} 1/s (unstable)", n(self.re))
        }
    }
}

/// The eigenvalues of the dynamic part of ∂f/∂x at the start (after the sources' steps, so a
/// saturating element is linearised where the run begins), body positions left out (each a
/// pure integrator), sorted slowest first.
pub fn time_constants(sys: &System, x0: &[f64]) -> Result<Vec<Pole>, SimError> {
    let u = sys.input(f64::MAX);
    let (a, _) = sys.jacobians(x0, &u);
    let idx = sys.dynamic_states();
    if idx.is_empty() {
        // nalgebra's eigenvalue routine does not take a 0 × 0 matrix
        return Ok(Vec::new());
    }
    let a = DMatrix::from_fn(idx.len(), idx.len(), |i, j| a[(idx[i], idx[j])]);
    if a.iter().any(|v| !v.is_finite()) {
        return Err(SimError::solve_failed(
            crate::error::SolveStage::Linearisation,
            "the linearised system matrix is not finite",
        ));
    }
    let mut poles: Vec<Pole> = a
        .complex_eigenvalues()
        .iter()
        .filter(|l| l.im >= 0.0)
        .map(|l| Pole {
            re: l.re + 0.0,
            // a numerically real pole
            im: if l.im.abs() <= 1e-9 * l.norm() { 0.0 } else { l.im },
        })
        .collect();
    poles.sort_by(|p, q| p.re.hypot(p.im).total_cmp(&q.re.hypot(q.im)));
    Ok(poles)
}

/// A simulated workbench model: the samples and the time constants.
#[derive(Clone, Debug)]
pub struct WorkbenchRun {
    /// The samples of the requested variables.
    pub simulation: Simulation,
    /// The linearised model's poles at the start.
    pub poles: Vec<Pole>,
}

/// Simulates `model` over its experiment (stop time, interval [s]) and samples `outputs` (MSL
/// paths; empty: every state).
pub fn simulate(model: &ImportedModel, outputs: &[String], stop_s: f64, interval_s: f64) -> Result<WorkbenchRun, ImportError> {
    let simulation = model.simulate(outputs, SimSettings::new(stop_s, interval_s))?;
    let sys = model.compose()?;
    let x0 = model.initial_state(&sys)?;
    let poles = time_constants(&sys, &x0).map_err(|e| ImportError {
        line: 0,
        column: 0,
        element: String::new(),
        problem: e.to_string(),
    })?;
    Ok(WorkbenchRun { simulation, poles })
}

impl Document {
    /// Every variable of the model that can be plotted, by MSL path (`inertia.w`,
    /// `resistor.i`, `spring.f`, `inertia.flange_a.tau`, …), component by component.
    pub fn variables(model: &ImportedModel) -> Vec<String> {
        const VARS: &[&str] = &["phi", "w", "s", "v", "i", "u", "f", "tau", "s_rel", "phi_rel", "v_rel", "w_rel"];
        const PORT_VARS: &[&str] = &["phi", "s", "tau", "f", "v", "i"];
        let mut out = Vec::new();
        for c in &model.components {
            for v in VARS {
                let path = format!("{}.{v}", c.name);
                if model.output(&path).is_ok() {
                    out.push(path);
                }
            }
            for (port, _) in c.class.ports {
                for v in PORT_VARS {
                    let path = format!("{}.{port}.{v}", c.name);
                    if model.output(&path).is_ok() {
                        out.push(path);
                    }
                }
            }
        }
        for s in &model.sensors {
            out.push(format!("{}.u", s.name));
        }
        out
    }

    /// A built-in configuration as a diagram: its Modelica export (`Measbot.<Scenario>`),
    /// opened.
    pub fn from_run(run: &crate::scenario::Run) -> Result<Document, SimError> {
        let text = crate::modelica::export_run(run)?;
        Document::open(&text).map_err(|e| SimError::invalid_model(run.scenario.name(), e.to_string()))
    }
}
