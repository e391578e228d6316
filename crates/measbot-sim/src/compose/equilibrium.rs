//! Step 8, static equilibrium: the holding state of a chain of bodies under constant forces
//! (the arm hanging on its spring, held by the motor).
//!
//! With every velocity zero, find the deflections δ, the electrical states and the source value
//! u₀ such that f(x₀, u₀) = 0: the equations are the accelerations v̇_b = 0 and the electrical
//! derivatives (di/dt = 0, ż = 0), the unknowns the deflections, the electrical states and u₀ —
//! chosen by [`StateRole`], so the problem is square exactly when the bodies form a chain.
//! Newton iterations with the exact Jacobian ([`Dynamics::directional_derivative`]), halving
//! the step while it would cross a nonlinear spring's singularity. The body positions then
//! follow from the deflections, with the anchor flange at 0.

use super::rigid::FlangeLocation;
use super::states::StateRole;
use super::system::{FlangeId, System};
use crate::error::{SimError, SolveStage};
use crate::solve::Dynamics;
use nalgebra::{DMatrix, DVector};

/// A static equilibrium: f(x₀, u₀) = 0 with all velocities zero.
#[derive(Clone, Debug, PartialEq)]
pub struct Equilibrium {
    /// The holding state x₀.
    pub state: Vec<f64>,
    /// The source value u₀ that holds it (holding current or voltage).
    pub holding_input: f64,
}

impl System {
    /// Static equilibrium with all velocities zero and the flange `anchor` at position 0.
    pub fn static_equilibrium(&self, anchor: FlangeId) -> Result<Equilibrium, SimError> {
        let anchor_body = match self.flange_location(anchor)? {
            FlangeLocation::OnBody { body, .. } => body,
            FlangeLocation::Fixed => {
                return Err(SimError::invalid_model(
                    self.flange_name(anchor).unwrap_or("anchor"),
                    "the equilibrium's anchor flange is fixed",
                ))
            }
        };
        let n = self.n();
        let role = |k: usize| self.states[k].role;
        let unknown: Vec<usize> = (0..n)
            .filter(|&k| !matches!(role(k), StateRole::BodyPosition | StateRole::BodyVelocity))
            .collect();
        let eqs: Vec<usize> = (0..n)
            .filter(|&k| {
                matches!(
                    role(k),
                    StateRole::BodyVelocity | StateRole::Current | StateRole::ControllerIntegral
                )
            })
            .collect();
        let m = unknown.len() + 1;
        if eqs.len() != m {
            return Err(SimError::invalid_model(
                "static equilibrium",
                "the holding problem is not square (the bodies do not form a chain of springs)",
            ));
        }
        let mut x = vec![0.0; n];
        let mut u0 = 0.0;
        let mut converged = false;
        let mut dx = vec![0.0; n];
        let mut vx = vec![0.0; n];
        for _ in 0..60 {
            let mut res = DVector::zeros(m);
            let mut jac = DMatrix::zeros(m, m);
            self.eval(&x, &[u0, 1.0], &mut dx);
            for (r, &e) in eqs.iter().enumerate() {
                res[r] = dx[e];
            }
            for col in 0..m {
                let vu = if col == m - 1 { [1.0, 0.0] } else { [0.0, 0.0] };
                if col < m - 1 {
                    vx[unknown[col]] = 1.0;
                }
                self.directional_derivative(&x, &[u0, 1.0], &vx, &vu, &mut dx);
                if col < m - 1 {
                    vx[unknown[col]] = 0.0;
                }
                for (r, &e) in eqs.iter().enumerate() {
                    jac[(r, col)] = dx[e];
                }
            }
            let step = jac.lu().solve(&(-&res)).ok_or_else(|| self.no_holding_state())?;
            let mut lambda = 1.0;
            loop {
                let mut xt = x.clone();
                for (c, &k) in unknown.iter().enumerate() {
                    xt[k] += lambda * step[c];
                }
                if self.singular_spring(&xt).is_none() {
                    x = xt;
                    u0 += lambda * step[m - 1];
                    break;
                }
                lambda *= 0.5;
                if lambda < 1e-12 {
                    return Err(SimError::solve_failed(
                        SolveStage::Equilibrium,
                        "the holding force would need the nonlinear spring beyond its singularity",
                    ));
                }
            }
            let size = x.iter().map(|v| v.abs()).fold(u0.abs(), f64::max);
            if step.norm() <= 1e-15 * (1.0 + size) {
                converged = true;
                break;
            }
        }
        self.eval(&x, &[u0, 1.0], &mut dx);
        if !converged && !eqs.iter().all(|&e| dx[e].abs() < 1e-9) {
            return Err(SimError::solve_failed(
                SolveStage::Equilibrium,
                "Newton iterations did not converge",
            ));
        }
        // body positions consistent with the deflections, anchor at 0: walk the springs
        let mut known = vec![false; self.bodies.len()];
        known[anchor_body] = true;
        x[self.bodies[anchor_body].q] = 0.0;
        for _ in 0..self.bodies.len() {
            for c in &self.couplings {
                let Some(k) = c.deflection_state else { continue };
                if let (FlangeLocation::OnBody { body: ba, ratio: ra }, FlangeLocation::OnBody { body: bb, ratio: rb }) = (c.a, c.b) {
                    // ρa·q_a − ρb·q_b = δ
                    if known[ba] && !known[bb] {
                        x[self.bodies[bb].q] = (ra * x[self.bodies[ba].q] - x[k]) / rb;
                        known[bb] = true;
                    } else if known[bb] && !known[ba] {
                        x[self.bodies[ba].q] = (x[k] + rb * x[self.bodies[bb].q]) / ra;
                        known[ba] = true;
                    }
                }
            }
        }
        Ok(Equilibrium {
            state: x,
            holding_input: u0,
        })
    }
}

impl System {
    /// Why Newton's Jacobian of the holding problem is singular, in words: under the PI
    /// controller, a holding state beyond its ±u_max output (the clamp has no slope there, so the
    /// current no longer answers the reference); otherwise no unique holding state.
    fn no_holding_state(&self) -> SimError {
        let reason = match self.circuit.as_ref().map(|c| c.source) {
            Some(crate::elements::Source::PiController { voltage_limit, .. }) => format!(
                "no holding state within the PI controller's ±{} V output: holding the arm would need a larger voltage (the saturated controller cannot move the current)",
                crate::params::fmt_num(voltage_limit)
            ),
            _ => "no unique holding state (the Jacobian of the holding problem is singular)".to_string(),
        };
        SimError::solve_failed(SolveStage::Equilibrium, reason)
    }
}
