//! Step 6, the evaluated system: ẋ = f(x, u) written once over [`Real`] (values or dual
//! numbers), its Jacobians through [`Dynamics`], and the probes' outputs.
//!
//! For body b with generalised inertia M_b, flanges s_f = ρ_f·q_b and velocities v_f = ρ_f·v_b:
//!
//! q̇_b = v_b,   M_b·v̇_b = Σ_f ρ_f·F_f   (couplings, constant forces, the EMF torque k_τ·i),
//!
//! δ̇ = v_a − v_b for each spring deflection, and for the loop
//! L(i)·di/dt = u − R·i − k_τ·ω with L(i) = Σ L_k(i); a PI controller gives
//! u = sat(K_p·e + K_i·z, ±u_max), e = i_ref − i, ż = e + (u − u_unsat)/K_p.

use super::network::Probe;
use super::probes::ResolvedProbe;
use super::rigid::FlangeLocation;
use super::signals::{Op, SignalFlow};
use super::states::{BodyInfo, Coupling, LoopCircuit, StateInfo, StateRole};
use crate::dual::{Dual, Real};
use crate::elements::{Source, StepSignal};
use crate::error::SimError;
use crate::solve::{Dynamics, N_INPUTS};
use nalgebra::DMatrix;
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicU64, Ordering};

/// Handle of a flange node of one composed [`System`] (from [`System::flange`]). Opaque: only
/// the system that made it accepts it; another system's handle is refused with an error
/// ([`System::flange_location`]), never used to index.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct FlangeId {
    system: u64,
    node: usize,
}

static NEXT_SYSTEM: AtomicU64 = AtomicU64::new(1);

/// A fresh identity for a composed system.
pub(crate) fn next_system_id() -> u64 {
    NEXT_SYSTEM.fetch_add(1, Ordering::Relaxed)
}

/// The composed state-space system ẋ = f(x, u) with inputs u = [source signal, 1, H(t − t_s)].
///
/// u₀ is the source signal (voltage [V], current [A] or current reference [A]); u₁ = 1 scales
/// the constant forces (gravity) and constant blocks; u₂ is the unit step at the Step blocks'
/// startTime t_s — so that the linear form ẋ = A·x + B·u holds exactly.
#[derive(Clone, Debug)]
pub struct System {
    /// The states in vector order, with the role of and reason for each.
    pub states: Vec<StateInfo>,
    /// The merged bodies.
    pub bodies: Vec<BodyInfo>,
    /// Composer decisions in words (merges, refusals avoided, state choices).
    pub notes: Vec<String>,
    /// Output channels.
    pub probes: Vec<Probe>,
    /// The source's step signal (u₀ before and after the step).
    pub signal: StepSignal,
    pub(super) id: u64,
    pub(super) inv_mass: Vec<f64>,
    pub(super) locations: Vec<FlangeLocation>,
    pub(super) node_names: Vec<String>,
    /// Flange port (`arm.flange_a`) → node.
    /// The flange ports' nodes by component name, then port name.
    pub(super) port_nodes: BTreeMap<String, Vec<(&'static str, usize)>>,
    pub(crate) couplings: Vec<Coupling>,
    /// (location, node, f) of each constant force.
    pub(super) forces: Vec<(FlangeLocation, usize, f64)>,
    /// (node, J) of each inertia on a moving body.
    pub(super) inertias: Vec<(usize, f64)>,
    pub(super) circuit: Option<LoopCircuit>,
    pub(super) resolved: Vec<ResolvedProbe>,
    pub(super) linear: bool,
    /// The block diagram's part (empty without signal blocks).
    pub(super) flow: SignalFlow,
}

/// The probes of a linear system as y = C·x + D·u + y₀ (see [`System::affine_outputs`]), with
/// only the non-zero entries of C and D kept (a probe reads one or two of the 13 states): the same
/// sums in the same order, as a term a·b with a = 0 adds an exact zero.
#[derive(Clone, Debug)]
pub struct AffineOutputs {
    /// Row k's terms are `terms[row_ends[k − 1]..row_ends[k]]`.
    row_ends: Vec<usize>,
    /// (index, coefficient): an index below n is a state, n + j the input j.
    terms: Vec<(usize, f64)>,
    /// Number of states n.
    n: usize,
    /// y at x = 0, u = 0 (zero for the lab's probes; kept so that the map is exact).
    offset: Vec<f64>,
}

impl AffineOutputs {
    /// The map from dense C (row-major, one row per probe, n columns), D (N_INPUTS columns) and y₀.
    fn from_dense(n: usize, c: &[f64], d: &[f64], offset: Vec<f64>) -> Self {
        let mut terms = Vec::new();
        let mut row_ends = Vec::with_capacity(offset.len());
        for k in 0..offset.len() {
            let states = c[k * n..(k + 1) * n].iter().enumerate();
            let inputs = d[k * N_INPUTS..(k + 1) * N_INPUTS].iter().enumerate().map(|(j, a)| (n + j, a));
            terms.extend(states.chain(inputs).filter(|(_, a)| **a != 0.0).map(|(i, a)| (i, *a)));
            row_ends.push(terms.len());
        }
        AffineOutputs {
            row_ends,
            terms,
            n,
            offset,
        }
    }

    /// y = C·x + D·u + y₀ into `out` (one value per probe).
    pub fn apply(&self, x: &[f64], u: &[f64], out: &mut [f64]) {
        let mut start = 0;
        for ((y, &end), &y0) in out.iter_mut().zip(&self.row_ends).zip(&self.offset) {
            let mut s = y0;
            for &(i, a) in &self.terms[start..end] {
                s += a * if i < self.n { x[i] } else { u[i - self.n] };
            }
            *y = s;
            start = end;
        }
    }
}

impl System {
    /// Number of states.
    pub fn n(&self) -> usize {
        self.states.len()
    }

    /// True when f is linear in (x, u): the exact zero-order-hold path applies.
    pub fn is_linear(&self) -> bool {
        self.linear
    }

    /// Input vector at time t (right-continuous at the step).
    pub fn input(&self, t: f64) -> [f64; N_INPUTS] {
        let unit_step = match self.flow.step_time {
            Some(ts) if t < ts => 0.0,
            _ => 1.0,
        };
        [self.signal.at(t), 1.0, unit_step]
    }

    /// Time of the inputs' first discontinuity [s]: the earlier of the source's step and the
    /// Step blocks' startTime (see [`Self::step_times`]).
    pub fn step_time(&self) -> f64 {
        self.step_times().first().copied().unwrap_or(self.signal.time)
    }

    /// Every time an input steps, ascending: the source's step (when it changes its value)
    /// and the Step blocks' common startTime.
    pub fn step_times(&self) -> Vec<f64> {
        let mut times = Vec::with_capacity(2);
        if self.signal.before != self.signal.after || self.flow.step_time.is_none() {
            times.push(self.signal.time);
        }
        if let Some(ts) = self.flow.step_time {
            times.push(ts);
        }
        times.sort_by(f64::total_cmp);
        times.dedup();
        times
    }

    /// Initial values the blocks give their states (integrators' y_start), as (state, value).
    pub fn block_initial_values(&self) -> &[(usize, f64)] {
        &self.flow.initial
    }

    /// The value of every line of the block diagram at (x, u), by signal node, in evaluation
    /// order (empty without blocks).
    pub(super) fn signal_values<T: Real>(&self, x: &[T], u: &[T]) -> Vec<T> {
        self.signal_values_seeded(x, u, None)
    }

    /// [`Self::signal_values`] with `seed` = (line, δ) added to that line's value where it is
    /// computed: the derivative of everything downstream with respect to one block's output
    /// (a state-space input column of a block diagram).
    pub(super) fn signal_values_seeded<T: Real>(&self, x: &[T], u: &[T], seed: Option<(usize, T)>) -> Vec<T> {
        let mut y = vec![T::from(0.0); self.flow.n_values];
        for step in &self.flow.steps {
            let v = match &step.op {
                Op::Gain { k, u: i } => T::from(*k) * y[*i],
                Op::Sum { terms } => {
                    let mut acc = T::from(0.0);
                    for &(k, i) in terms {
                        acc += T::from(k) * y[i];
                    }
                    acc
                }
                Op::Product { u1, u2 } => y[*u1] * y[*u2],
                Op::Sin { u: i } => y[*i].sin(),
                Op::Source { offset, height } => T::from(*offset) * u[1] + T::from(*height) * u[2],
                Op::Limiter { lo, hi, u: i } => y[*i].clamp_to(*lo, *hi),
                Op::State { state } => x[*state],
                Op::TransferOutput { first, c, a_end, d, u: i } => {
                    let mut acc = T::from(0.0);
                    for (k, &ck) in c.iter().enumerate() {
                        acc += T::from(ck) * x[first + k];
                    }
                    acc / T::from(*a_end) + T::from(*d) * y[*i]
                }
                Op::Motion { location, velocity } => {
                    if *velocity {
                        self.vel(*location, x)
                    } else {
                        self.pos(*location, x)
                    }
                }
                Op::LoopCurrent { sign } => T::from(*sign) * self.loop_current(x, u, &y),
            };
            y[step.out] = match seed {
                Some((line, d)) if line == step.out => v + d,
                _ => v,
            };
        }
        y
    }

    /// Loop current i given the signal values `y` (a state, the imposed source current u₀, or
    /// the input of a signal-driven current source).
    fn loop_current<T: Real>(&self, x: &[T], u: &[T], y: &[T]) -> T {
        match &self.circuit {
            Some(c) => match (c.current_state, c.source, c.source_input) {
                (Some(k), _, _) => x[k],
                (None, Source::SignalCurrent, Some(node)) => y[node],
                _ => u[0],
            },
            None => T::from(0.0),
        }
    }

    /// Index of a state by name.
    pub fn state_index(&self, name: &str) -> Option<usize> {
        self.states.iter().position(|s| s.name == name)
    }

    /// Indices of the states of one role, in vector order.
    pub fn states_with_role(&self, role: StateRole) -> impl Iterator<Item = usize> + '_ {
        (0..self.n()).filter(move |&k| self.states[k].role == role)
    }

    /// Index of the loop current state i (none under an ideal current source or without a loop).
    pub fn current_state(&self) -> Option<usize> {
        self.circuit.as_ref().and_then(|c| c.current_state)
    }

    #[inline]
    pub(super) fn pos<T: Real>(&self, loc: FlangeLocation, x: &[T]) -> T {
        match loc {
            FlangeLocation::Fixed => T::from(0.0),
            FlangeLocation::OnBody { body, ratio } => T::from(ratio) * x[self.bodies[body].q],
        }
    }
    #[inline]
    pub(super) fn vel<T: Real>(&self, loc: FlangeLocation, x: &[T]) -> T {
        match loc {
            FlangeLocation::Fixed => T::from(0.0),
            FlangeLocation::OnBody { body, ratio } => T::from(ratio) * x[self.bodies[body].v],
        }
    }
    /// Adds force F at a location to the accelerations: v̇_b += ρ·F/M_b.
    #[inline]
    fn apply<T: Real>(&self, loc: FlangeLocation, force: T, dx: &mut [T]) {
        if let FlangeLocation::OnBody { body, ratio } = loc {
            dx[self.bodies[body].v] += T::from(ratio * self.inv_mass[body]) * force;
        }
    }

    /// Spring deflection δ (0 for dampers and springs between fixed flanges).
    pub(super) fn deflection<T: Real>(&self, c: &Coupling, x: &[T]) -> T {
        match c.deflection_state {
            Some(k) => x[k],
            None => T::from(0.0),
        }
    }

    /// F = f(δ) + d·(v_a − v_b).
    pub(super) fn coupling_force<T: Real>(&self, c: &Coupling, x: &[T]) -> T {
        let rate = self.vel(c.a, x) - self.vel(c.b, x);
        match &c.law {
            Some(law) => law.force_with_rate(self.deflection(c, x), rate, c.damping),
            None => T::from(c.damping) * rate,
        }
    }

    /// Loop current i (state, or the imposed source current).
    pub fn current<T: Real>(&self, x: &[T], u: &[T]) -> T {
        let signal_driven = self.circuit.as_ref().is_some_and(|c| c.source == Source::SignalCurrent);
        let y = if signal_driven { self.signal_values(x, u) } else { Vec::new() };
        self.loop_current(x, u, &y)
    }

    /// Voltage applied by the source or controller to the loop, and the controller's unsaturated
    /// output (for a current source: R·i + k_τ·ω, the voltage it must deliver without inductance).
    /// Zero without a loop.
    pub(super) fn source_voltage<T: Real>(&self, x: &[T], u: &[T], y: &[T]) -> (T, T) {
        let Some(c) = &self.circuit else {
            return (T::from(0.0), T::from(0.0));
        };
        let i = self.loop_current(x, u, y);
        match c.source {
            Source::Voltage(_) => (u[0], u[0]),
            Source::SignalVoltage => {
                let v = c.source_input.map(|node| y[node]).unwrap_or(T::from(0.0));
                (v, v)
            }
            Source::Current(_) | Source::SignalCurrent => {
                let v = T::from(c.resistance) * i + T::from(c.emf_constant) * self.vel(c.emf_location, x);
                (v, v)
            }
            Source::PiController { kp, ki, voltage_limit, .. } => {
                let z = c.integral_state.map(|k| x[k]).unwrap_or(T::from(0.0));
                let unsat = T::from(kp) * (u[0] - i) + T::from(ki) * z;
                (unsat.clamp_to(-voltage_limit, voltage_limit), unsat)
            }
        }
    }

    /// The model equations ẋ = f(x, u), generic over the number type (values or dual numbers).
    pub fn eval<T: Real>(&self, x: &[T], u: &[T], dx: &mut [T]) {
        self.eval_seeded(x, u, None, dx)
    }

    /// [`Self::eval`] with a block-diagram line's value shifted by `seed` = (line, δ) (see
    /// [`Self::signal_values_seeded`]).
    pub(super) fn eval_seeded<T: Real>(&self, x: &[T], u: &[T], seed: Option<(usize, T)>, dx: &mut [T]) {
        for d in dx.iter_mut() {
            *d = T::from(0.0);
        }
        for b in &self.bodies {
            dx[b.q] = x[b.v];
        }
        for c in &self.couplings {
            let f = self.coupling_force(c, x);
            self.apply(c.a, -f, dx);
            self.apply(c.b, f, dx);
            if let Some(k) = c.deflection_state {
                dx[k] = self.vel(c.a, x) - self.vel(c.b, x);
            }
        }
        for &(loc, _, f) in &self.forces {
            self.apply(loc, T::from(f) * u[1], dx);
        }
        let y = self.signal_values_seeded(x, u, seed);
        for &(loc, _, line) in &self.flow.forces {
            self.apply(loc, y[line], dx);
        }
        for g in &self.flow.integrators {
            dx[g.state] = T::from(g.k) * y[g.u];
        }
        for t in &self.flow.transfers {
            let mut acc = T::from(t.a_end) * y[t.u];
            for (k, &ak) in t.tail.iter().enumerate() {
                acc += T::from(-ak) * x[t.first + k];
            }
            dx[t.first] = acc / T::from(t.a1);
            for k in 1..t.tail.len() {
                dx[t.first + k] = x[t.first + k - 1];
            }
        }
        if let Some(c) = &self.circuit {
            let i = self.loop_current(x, u, &y);
            self.apply(c.emf_location, T::from(c.emf_constant) * i, dx);
            if let Some(k) = c.current_state {
                let (usrc, unsat) = self.source_voltage(x, u, &y);
                if let (Some(z), Source::PiController { kp, .. }) = (c.integral_state, c.source) {
                    let e = u[0] - i;
                    dx[z] = if kp > 0.0 { e + (usrc - unsat) / T::from(kp) } else { e };
                }
                let mut l = T::from(0.0);
                for ind in &c.inductors {
                    l += ind.inductance(i);
                }
                dx[k] = (usrc - T::from(c.resistance) * i - T::from(c.emf_constant) * self.vel(c.emf_location, x)) / l;
            }
        }
    }

    /// ẋ = f(x, u) in plain numbers.
    pub fn rhs(&self, x: &[f64], u: &[f64], dx: &mut [f64]) {
        self.eval(x, u, dx)
    }

    /// Jacobian-vector product (∂f/∂x)·v at (x, u), exact (dual numbers; [`Dynamics::jac_vec`]).
    pub fn jac_vec(&self, x: &[f64], u: &[f64], v: &[f64], out: &mut [f64]) {
        Dynamics::jac_vec(self, x, u, v, out)
    }

    /// Jacobians A = ∂f/∂x and B = ∂f/∂u at (x, u) ([`Dynamics::jacobians`]). For a linear
    /// system they are the state-space matrices ẋ = A·x + B·u, exact to rounding.
    pub fn jacobians(&self, x: &[f64], u: &[f64]) -> (DMatrix<f64>, DMatrix<f64>) {
        Dynamics::jacobians(self, x, u)
    }

    /// The probes as an affine map y = C·x + D·u, when every probe is affine in (x, u): a linear
    /// system whose tachometer has no ripple (the ripple's sin(cycles·φ) is not). Columns by
    /// probing [`Self::outputs`] at the unit vectors (exact to rounding for an affine map), so
    /// that a run's outputs cost a matrix-vector product per sample instead of a model evaluation.
    pub fn affine_outputs(&self) -> Option<AffineOutputs> {
        let rippled = self
            .resolved
            .iter()
            .any(|p| matches!(p, ResolvedProbe::Tachometer { ripple, .. } if *ripple != 0.0));
        if !self.linear || rippled {
            return None;
        }
        let (n, m) = (self.n(), self.resolved.len());
        let mut y0 = vec![0.0; m];
        let zero_x = vec![0.0; n];
        self.outputs(&zero_x, &[0.0; N_INPUTS], &mut y0);
        let mut column = vec![0.0; m];
        let mut c = vec![0.0; m * n];
        let mut e = zero_x.clone();
        for j in 0..n {
            e[j] = 1.0;
            self.outputs(&e, &[0.0; N_INPUTS], &mut column);
            e[j] = 0.0;
            for k in 0..m {
                c[k * n + j] = column[k] - y0[k];
            }
        }
        let mut d = vec![0.0; m * N_INPUTS];
        for j in 0..N_INPUTS {
            let mut u = [0.0; N_INPUTS];
            u[j] = 1.0;
            self.outputs(&zero_x, &u, &mut column);
            for k in 0..m {
                d[k * N_INPUTS + j] = column[k] - y0[k];
            }
        }
        Some(AffineOutputs::from_dense(n, &c, &d, y0))
    }

    /// Values of all probes at state x and input u (in `probes` order).
    pub fn outputs(&self, x: &[f64], u: &[f64], out: &mut [f64]) {
        self.outputs_seeded(x, u, None, out)
    }

    /// [`Self::outputs`] with a block-diagram line's value shifted by `seed` = (line, δ).
    pub(super) fn outputs_seeded(&self, x: &[f64], u: &[f64], seed: Option<(usize, f64)>, out: &mut [f64]) {
        let n = self.n();
        let mut dx = vec![0.0; n];
        self.eval_seeded(x, u, seed, &mut dx);
        let y = self.signal_values_seeded(x, u, seed);
        for (k, p) in self.resolved.iter().enumerate() {
            out[k] = match p {
                ResolvedProbe::Signal(node) => y[*node],
                ResolvedProbe::Position(l) => self.pos(*l, x),
                ResolvedProbe::Velocity(l) => self.vel(*l, x),
                ResolvedProbe::CouplingForce(c) => self.coupling_force(&self.couplings[*c], x),
                ResolvedProbe::Deflection(c) => c.map_or(0.0, |c| self.deflection(&self.couplings[c], x)),
                ResolvedProbe::RigidForce { side_b, body, ratio_b } => self.rigid_force(side_b, *body, *ratio_b, x, u, &dx, &y),
                ResolvedProbe::Current => self.loop_current(x, u, &y),
                ResolvedProbe::TerminalVoltage => self.terminal_voltage(x, u, &dx, &y),
                ResolvedProbe::Tachometer {
                    location,
                    gradient,
                    ripple,
                    cycles_per_rev,
                } => {
                    let w = self.vel(*location, x);
                    let phi = self.pos(*location, x);
                    gradient * w * (1.0 + 0.5 * ripple * (cycles_per_rev * phi).sin())
                }
            };
        }
    }

    /// Terminal voltage u = R·i + L(i)·di/dt + k_τ·ω (equals the source voltage for voltage
    /// sources; for the ideal current source there is no L and u = R·i + k_τ·ω).
    fn terminal_voltage(&self, x: &[f64], u: &[f64], dx: &[f64], y: &[f64]) -> f64 {
        let Some(c) = &self.circuit else { return 0.0 };
        let i = self.loop_current(x, u, y);
        let l: f64 = c.inductors.iter().map(|ind| ind.inductance(i)).sum();
        let didt = c.current_state.map(|k| dx[k]).unwrap_or(0.0);
        c.resistance * i + l * didt + c.emf_constant * self.vel(c.emf_location, x)
    }

    /// Force through a rigid element: M_B·q̈ = Q_ext,B + ρ_b·f → f = (M_B·q̈ − Q_ext,B)/ρ_b.
    #[allow(clippy::too_many_arguments)]
    fn rigid_force(&self, side_b: &[bool], body: usize, ratio_b: f64, x: &[f64], u: &[f64], dx: &[f64], y: &[f64]) -> f64 {
        let ratio = |node: usize| match self.locations[node] {
            FlangeLocation::OnBody { ratio, .. } => ratio,
            FlangeLocation::Fixed => 0.0,
        };
        let mut m_b = 0.0;
        for &(node, j) in &self.inertias {
            if side_b[node] {
                m_b += j * ratio(node) * ratio(node);
            }
        }
        let mut q_ext = 0.0;
        for c in &self.couplings {
            let f = self.coupling_force(c, x);
            if side_b[c.node_a] {
                q_ext -= ratio(c.node_a) * f;
            }
            if side_b[c.node_b] {
                q_ext += ratio(c.node_b) * f;
            }
        }
        for &(_, node, f) in &self.forces {
            if side_b[node] {
                q_ext += ratio(node) * f * u[1];
            }
        }
        for &(_, node, line) in &self.flow.forces {
            if side_b[node] {
                q_ext += ratio(node) * y[line];
            }
        }
        if let Some(c) = &self.circuit {
            if let Some(node) = c.emf_node.filter(|&node| side_b[node]) {
                q_ext += ratio(node) * c.emf_constant * self.loop_current(x, u, y);
            }
        }
        let acc = dx[self.bodies[body].v];
        (m_b * acc - q_ext) / ratio_b
    }

    /// For a spring's deflection state k: δ = s_a − s_b from its flanges' positions in x (what
    /// the deflection is when the spring starts where its flanges are); None for other states.
    pub fn deflection_from_positions(&self, k: usize, x: &[f64]) -> Option<f64> {
        let c = self.couplings.iter().find(|c| c.deflection_state == Some(k))?;
        Some(self.pos(c.a, x) - self.pos(c.b, x))
    }

    /// Checks a state for the singularity of nonlinear springs; returns the offending spring,
    /// its deflection and the singular deflection.
    pub fn singular_spring(&self, x: &[f64]) -> Option<(String, f64, f64)> {
        for c in &self.couplings {
            if let Some(lim) = c.law.and_then(|l| l.singular_deflection()) {
                let d = self.deflection(c, x);
                if d.is_nan() || d.abs() >= lim {
                    return Some((c.name.clone(), d, lim));
                }
            }
        }
        None
    }

    /// The handle of the flange at a port (`arm.flange_a`).
    pub fn flange(&self, port: &str) -> Result<FlangeId, SimError> {
        port.rsplit_once('.')
            .and_then(|(component, name)| self.port_nodes.get(component)?.iter().find(|(p, _)| *p == name))
            .map(|&(_, node)| FlangeId { system: self.id, node })
            .ok_or_else(|| SimError::invalid_model(port, "no flange port of this name in the composed system"))
    }

    /// The node index of a handle, checked: it must come from this system.
    pub(super) fn node(&self, f: FlangeId) -> Result<usize, SimError> {
        if f.system != self.id {
            return Err(SimError::invalid_model(
                format!("flange #{}", f.node),
                "the handle belongs to another composed system",
            ));
        }
        if f.node >= self.locations.len() {
            return Err(SimError::invalid_model(
                format!("flange #{}", f.node),
                format!("out of range: the system has {} flange nodes", self.locations.len()),
            ));
        }
        Ok(f.node)
    }

    /// Where a flange moves, or an error for another system's handle.
    pub fn flange_location(&self, f: FlangeId) -> Result<FlangeLocation, SimError> {
        Ok(self.locations[self.node(f)?])
    }

    /// Name of a flange (its first port, `arm.flange_a`), for messages; `None` for another
    /// system's handle.
    pub fn flange_name(&self, f: FlangeId) -> Option<&str> {
        self.node(f).ok().map(|k| self.node_names[k].as_str())
    }

    /// Position of a flange at state x; `None` for another system's handle.
    pub fn flange_position(&self, f: FlangeId, x: &[f64]) -> Option<f64> {
        self.flange_location(f).ok().map(|loc| self.pos(loc, x))
    }

    /// The body a flange belongs to and its ratio ρ (s = ρ·q_body); `None` when the flange is
    /// fixed or the handle is another system's (see [`Self::flange_location`] to tell apart).
    pub fn flange_body(&self, f: FlangeId) -> Option<(usize, f64)> {
        match self.flange_location(f) {
            Ok(FlangeLocation::OnBody { body, ratio }) => Some((body, ratio)),
            _ => None,
        }
    }

    /// Indices of the states that feed back into the dynamics: all but the body positions,
    /// which are pure integrators of the velocities (nothing depends on them but outputs).
    pub fn dynamic_states(&self) -> Vec<usize> {
        (0..self.n()).filter(|&k| self.states[k].role != StateRole::BodyPosition).collect()
    }
}

impl Dynamics for System {
    fn n(&self) -> usize {
        self.states.len()
    }
    fn input(&self, t: f64) -> [f64; N_INPUTS] {
        System::input(self, t)
    }
    fn step_time(&self) -> f64 {
        System::step_time(self)
    }
    fn step_times(&self) -> Vec<f64> {
        System::step_times(self)
    }
    fn rhs(&self, x: &[f64], u: &[f64], dx: &mut [f64]) {
        self.eval(x, u, dx)
    }
    fn rhs_dual(&self, x: &[Dual], u: &[Dual], dx: &mut [Dual]) {
        self.eval(x, u, dx)
    }
    fn is_linear(&self) -> bool {
        self.linear
    }
    fn domain_error(&self, x: &[f64]) -> Option<String> {
        self.singular_spring(x).map(|(name, d, lim)| {
            format!(
                "{name}: deflection |s − s0| = {:.4} mm reached the nonlinear spring's singularity at {:.1} mm",
                d.abs() * 1e3,
                lim * 1e3
            )
        })
    }
}
