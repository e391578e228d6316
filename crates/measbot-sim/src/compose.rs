//! The composer: connects components through flanges (Modelica style) and produces the
//! state-space system ẋ = f(x, u).
//!
//! * Rigid connections ([`Network::connect`], [`IdealGearR2T`], [`Network::fix`]) merge flanges
//!   into one body: every flange f of a body b moves as s_f = ρ_f·q_b, and the body's
//!   generalised inertia is M_b = Σ J_i·ρ_i² (inertias reflected through the ratio squared).
//! * Each body with inertia gets two states, its reference position q_b and velocity v_b;
//!   a body touching the fixed frame gets none.
//! * Springs and dampers between bodies produce generalised forces Q_b = Σ ρ_f·F.
//! * The motor loop gets one current state when it has inductance (series inductors share one
//!   current, so they are merged), none under an ideal current source (which is refused when
//!   an inductance is present), and an integrator state for a PI controller.
//!
//! The composer records why it chose each state ([`StateInfo::reason`], [`System::notes`]).

use crate::dual::{Dual, Real};
use crate::elements::*;
use crate::error::{SimError, SolveStage};
use nalgebra::{DMatrix, DVector};

/// What a probe measures.
#[derive(Clone, Debug)]
pub enum ProbeKind {
    /// Position of a flange [m or rad].
    Position(FlangeId),
    /// Velocity of a flange [m/s or rad/s].
    Velocity(FlangeId),
    /// Force transmitted through the spring, damper or rigid connection of that name,
    /// from its first flange to its second, positive in the second flange's direction.
    Force(String),
    /// Loop current i [A].
    Current,
    /// Motor terminal voltage u = R·i + L(i)·di/dt + k_τ·ω [V].
    TerminalVoltage,
    /// Tachometer u_t = k_t·ω·(1 + r/2·sin(n·φ)) [V] on a rotational flange.
    Tachometer {
        /// Motor flange.
        flange: FlangeId,
        /// k_t [V·s/rad].
        gradient: f64,
        /// Peak-to-peak ripple as a fraction (0 = off).
        ripple: f64,
        /// Ripple cycles per revolution.
        cycles_per_rev: f64,
    },
}

/// A named output channel.
#[derive(Clone, Debug)]
pub struct Probe {
    /// Column name (`arm.position`).
    pub name: String,
    /// SI unit.
    pub unit: &'static str,
    /// What it measures.
    pub kind: ProbeKind,
}

#[derive(Clone, Debug)]
struct Link {
    name: String,
    a: FlangeId,
    b: FlangeId,
    /// s_a = ratio·s_b.
    ratio: f64,
}

/// A set of connected components, before composition.
#[derive(Clone, Debug, Default)]
pub struct Network {
    flanges: Vec<(String, Domain)>,
    inertias: Vec<Inertia>,
    dampers: Vec<Damper>,
    springs: Vec<Spring>,
    links: Vec<Link>,
    forces: Vec<ConstantForce>,
    fixed: Vec<FlangeId>,
    circuit: Option<Circuit>,
    probes: Vec<Probe>,
}

impl Network {
    /// An empty network.
    pub fn new() -> Self {
        Self::default()
    }

    /// Declares a flange.
    pub fn flange(&mut self, name: &str, domain: Domain) -> FlangeId {
        self.flanges.push((name.to_string(), domain));
        FlangeId(self.flanges.len() - 1)
    }

    /// Adds an inertia (or mass) on a flange.
    pub fn inertia(&mut self, name: &str, flange: FlangeId, inertia: f64) {
        self.inertias.push(Inertia {
            name: name.into(),
            flange,
            inertia,
        });
    }

    /// Adds a viscous damper from a flange to the fixed frame (`b = None`) or to another flange.
    pub fn damper(&mut self, name: &str, a: FlangeId, b: Option<FlangeId>, damping: f64) {
        self.dampers.push(Damper {
            name: name.into(),
            a,
            b,
            damping,
        });
    }

    /// Adds a spring(-damper) transmitting force from flange a to flange b.
    pub fn spring(&mut self, name: &str, a: FlangeId, b: FlangeId, law: SpringLaw, damping: f64) {
        self.springs.push(Spring {
            name: name.into(),
            a,
            b,
            law,
            damping,
        });
    }

    /// Rigidly connects two flanges of the same domain (s_a = s_b).
    pub fn connect(&mut self, name: &str, a: FlangeId, b: FlangeId) {
        self.links.push(Link {
            name: name.into(),
            a,
            b,
            ratio: 1.0,
        });
    }

    /// Adds an ideal gear R2T: φ_rot = ratio·s_trans.
    pub fn gear_r2t(&mut self, gear: IdealGearR2T) {
        self.links.push(Link {
            name: gear.name,
            a: gear.rotational,
            b: gear.translational,
            ratio: gear.ratio_rad_per_m,
        });
    }

    /// Fixes a flange to the frame (Modelica `Fixed`).
    pub fn fix(&mut self, flange: FlangeId) {
        self.fixed.push(flange);
    }

    /// Adds a constant force on a flange.
    pub fn constant_force(&mut self, name: &str, flange: FlangeId, force: f64) {
        self.forces.push(ConstantForce {
            name: name.into(),
            flange,
            force,
        });
    }

    /// Sets the motor circuit.
    pub fn circuit(&mut self, circuit: Circuit) {
        self.circuit = Some(circuit);
    }

    /// Adds an output channel.
    pub fn probe(&mut self, name: &str, unit: &'static str, kind: ProbeKind) {
        self.probes.push(Probe {
            name: name.into(),
            unit,
            kind,
        });
    }

    /// Composes the network into a state-space [`System`].
    pub fn compose(&self) -> Result<System, SimError> {
        compose(self)
    }
}

/// One state of the composed system and why the composer chose it.
#[derive(Clone, Debug, serde::Serialize)]
pub struct StateInfo {
    /// State name (`motor.w`).
    pub name: String,
    /// SI unit.
    pub unit: &'static str,
    /// Why this variable is a state.
    pub reason: String,
}

/// A rigid body after merging.
#[derive(Clone, Debug, serde::Serialize)]
pub struct BodyInfo {
    /// Name of the reference inertia.
    pub name: String,
    /// Names of the merged inertias.
    pub members: Vec<String>,
    /// Generalised inertia M_b = Σ J_i·ρ_i² [kg·m² or kg].
    pub generalized_inertia: f64,
    /// Unit of the reference coordinate.
    pub unit: &'static str,
    /// Index of the position state.
    pub q: usize,
    /// Index of the velocity state.
    pub v: usize,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Loc {
    Fixed,
    Body { b: usize, ratio: f64 },
}

#[derive(Clone, Debug)]
struct RCoupling {
    name: String,
    a: Loc,
    b: Loc,
    fa: FlangeId,
    fb: Option<FlangeId>,
    law: Option<SpringLaw>,
    damping: f64,
    /// State index of the deflection δ = s_a − s_b (springs only).
    defl: Option<usize>,
}

#[derive(Clone, Debug)]
struct RCircuit {
    source: Source,
    resistance: f64,
    inductors: Vec<Inductor>,
    emf_k: f64,
    emf_loc: Loc,
    emf_flange: FlangeId,
    i_state: Option<usize>,
    z_state: Option<usize>,
}

#[derive(Clone, Debug)]
enum RProbe {
    Position(Loc),
    Velocity(Loc),
    Coupling(usize),
    Link { side_b: Vec<bool>, body: usize, ratio_b: f64 },
    Current,
    TerminalVoltage,
    Tachometer { loc: Loc, gradient: f64, ripple: f64, cycles: f64 },
}

/// The composed state-space system ẋ = f(x, u) with inputs u = [source signal, 1].
///
/// u₀ is the source signal (voltage [V], current [A] or current reference [A]); u₁ = 1 scales
/// the constant forces (gravity), so that the linear form ẋ = A·x + B·u holds exactly.
#[derive(Clone, Debug)]
pub struct System {
    /// The states in vector order, with the reason for each.
    pub states: Vec<StateInfo>,
    /// The merged bodies.
    pub bodies: Vec<BodyInfo>,
    /// Composer decisions in words (merges, refusals avoided, state choices).
    pub notes: Vec<String>,
    /// Output channels.
    pub probes: Vec<Probe>,
    /// The source's step signal (u₀ before and after the step).
    pub signal: StepSignal,
    inv_mass: Vec<f64>,
    flange_loc: Vec<Loc>,
    flange_names: Vec<String>,
    couplings: Vec<RCoupling>,
    forces: Vec<(Loc, FlangeId, f64)>,
    inertia_flanges: Vec<(FlangeId, f64)>,
    circuit: Option<RCircuit>,
    rprobes: Vec<RProbe>,
    linear: bool,
}

pub use crate::solve::N_INPUTS;

/// The probes of a linear system as y = C·x + D·u + y₀ (see [`System::affine_outputs`]).
#[derive(Clone, Debug)]
pub struct AffineOutputs {
    n: usize,
    /// C, row-major, one row per probe.
    c: Vec<f64>,
    /// D, row-major.
    d: Vec<f64>,
    /// y at x = 0, u = 0 (zero for the lab's probes; kept so that the map is exact).
    offset: Vec<f64>,
}

impl AffineOutputs {
    /// y = C·x + D·u + y₀ into `out` (one value per probe).
    pub fn apply(&self, x: &[f64], u: &[f64], out: &mut [f64]) {
        for (k, y) in out.iter_mut().enumerate() {
            let row = &self.c[k * self.n..(k + 1) * self.n];
            let mut s = self.offset[k];
            for (a, b) in row.iter().zip(x) {
                s += a * b;
            }
            for (a, b) in self.d[k * N_INPUTS..(k + 1) * N_INPUTS].iter().zip(u) {
                s += a * b;
            }
            *y = s;
        }
    }
}

fn find(parent: &mut [(usize, f64)], f: usize) -> (usize, f64) {
    // returns (root, factor) with s_f = factor·s_root
    let (p, k) = parent[f];
    if p == f {
        return (f, 1.0);
    }
    let (r, kp) = find(parent, p);
    parent[f] = (r, k * kp);
    (r, k * kp)
}

fn compose(net: &Network) -> Result<System, SimError> {
    let nf = net.flanges.len();
    let ground = nf; // virtual node
    let mut parent: Vec<(usize, f64)> = (0..=nf).map(|i| (i, 1.0)).collect();
    let mut notes = Vec::new();
    let mut union = |a: usize, b: usize, ratio: f64, name: &str| -> Result<(), SimError> {
        let (ra, fa) = find(&mut parent, a);
        let (rb, fb) = find(&mut parent, b);
        if ra == rb {
            if ra != ground && (fa - ratio * fb).abs() > 1e-12 * fa.abs().max(1.0) {
                return Err(SimError::invalid_model(name, "it closes a rigid loop with inconsistent ratios"));
            }
            return Ok(());
        }
        // s_a = ratio·s_b → fa·s_ra = ratio·fb·s_rb → s_rb = fa/(ratio·fb)·s_ra
        if rb == ground {
            parent[ra] = (rb, 0.0);
        } else {
            parent[rb] = (ra, fa / (ratio * fb));
        }
        Ok(())
    };
    for l in &net.links {
        if l.ratio == 0.0 || !l.ratio.is_finite() {
            return Err(SimError::invalid_model(&l.name, format!("ratio {} (must be finite and nonzero)", l.ratio)));
        }
        union(l.a.0, l.b.0, l.ratio, &l.name)?;
    }
    for f in &net.fixed {
        union(f.0, ground, 1.0, "fixed")?;
    }

    // Bodies: roots that are not ground. Reference = first flange carrying an inertia.
    let mut root_of = vec![0usize; nf];
    let mut factor = vec![0.0; nf];
    for f in 0..nf {
        let (r, k) = find(&mut parent, f);
        root_of[f] = r;
        factor[f] = k;
    }
    let mut body_of_root: Vec<Option<usize>> = vec![None; nf + 1];
    let mut body_ref: Vec<usize> = Vec::new();
    let mut members: Vec<Vec<String>> = Vec::new();
    let mut names: Vec<String> = Vec::new();
    for inn in &net.inertias {
        let r = root_of[inn.flange.0];
        if r == ground {
            notes.push(format!(
                "{} is fixed to the frame (Modelica Fixed): it does not move and gets no states",
                inn.name
            ));
            continue;
        }
        if inn.inertia <= 0.0 || !inn.inertia.is_finite() {
            return Err(SimError::invalid_model(&inn.name, format!("inertia must be > 0 (got {})", inn.inertia)));
        }
        let b = match body_of_root[r] {
            Some(b) => b,
            None => {
                body_of_root[r] = Some(body_ref.len());
                body_ref.push(inn.flange.0);
                members.push(Vec::new());
                names.push(inn.name.clone());
                body_ref.len() - 1
            }
        };
        members[b].push(inn.name.clone());
    }
    let mut flange_loc = vec![Loc::Fixed; nf];
    for f in 0..nf {
        let r = root_of[f];
        if r == ground {
            continue;
        }
        match body_of_root[r] {
            Some(b) => {
                let reff = body_ref[b];
                flange_loc[f] = Loc::Body {
                    b,
                    ratio: factor[f] / factor[reff],
                };
            }
            None => {
                // A flange with no inertia anywhere in its rigid group: only allowed if nothing acts on it.
                let used = net.springs.iter().any(|s| s.a.0 == f || s.b.0 == f)
                    || net.dampers.iter().any(|d| d.a.0 == f || d.b.map(|x| x.0) == Some(f))
                    || net.forces.iter().any(|c| c.flange.0 == f)
                    || net.circuit.as_ref().is_some_and(|c| c.emf.flange.0 == f);
                if used {
                    return Err(SimError::invalid_model(
                        &net.flanges[f].0,
                        "the flange carries forces but no inertia is rigidly connected to it (a massless node would make the model a DAE)",
                    ));
                }
            }
        }
    }
    // Generalised inertias.
    let nb = body_ref.len();
    let mut mass = vec![0.0; nb];
    let mut inertia_flanges = Vec::new();
    for inn in &net.inertias {
        if let Loc::Body { b, ratio } = flange_loc[inn.flange.0] {
            mass[b] += inn.inertia * ratio * ratio;
            inertia_flanges.push((inn.flange, inn.inertia));
        }
    }

    // States: electrical first, then (q, v) per body.
    let mut states = Vec::new();
    let mut circuit = None;
    let mut linear = true;
    if let Some(c) = &net.circuit {
        let emf_loc = flange_loc[c.emf.flange.0];
        let resistance: f64 = c.resistors.iter().map(|r| r.resistance).sum();
        let has_l = !c.inductors.is_empty();
        let (i_state, z_state) = match c.source {
            Source::Current(_) => {
                if has_l {
                    return Err(SimError::invalid_model("motor circuit", format!(
                        "an ideal current source cannot drive the inductance {} (Preparation 5): the current step would need di/dt → ∞, i.e. an infinite voltage u = L·di/dt. Remove the inductance (the lab's choice) or drive the motor with a voltage source or the current controller",
                        c.inductors.iter().map(|l| l.name().to_string()).collect::<Vec<_>>().join(" + ")
                    )));
                }
                notes.push("ideal current source: the loop current i is imposed (an input), so the circuit has no state; no inductance (Preparation 5)".into());
                (None, None)
            }
            _ => {
                if !has_l {
                    return Err(SimError::invalid_model(
                        "motor circuit",
                        "a voltage-driven motor loop needs an inductance here (set motor.inductance > 0)",
                    ));
                }
                states.push(StateInfo {
                    name: "motor.current".into(),
                    unit: "A",
                    reason: if c.inductors.len() > 1 {
                        format!(
                            "{} inductors in series carry the same current, so only one of their currents can be a state (in the bond graph the second inductor gets derivative causality: a causality conflict). The composer merges them into one state i with L = Σ L_k",
                            c.inductors.len()
                        )
                    } else {
                        format!("current through the inductor {} (its energy variable)", c.inductors[0].name())
                    },
                });
                let z = if let Source::PiController { .. } = c.source {
                    states.push(StateInfo {
                        name: "controller.integral".into(),
                        unit: "A·s",
                        reason: "integral of the current error in the PI controller".into(),
                    });
                    Some(1)
                } else {
                    None
                };
                (Some(0), z)
            }
        };
        if c.inductors.len() > 1 {
            notes.push(format!(
                "{} merged into one current state (series inductors share one current)",
                c.inductors.iter().map(|l| l.name().to_string()).collect::<Vec<_>>().join(" + ")
            ));
        }
        if c.inductors.iter().any(|l| matches!(l, Inductor::Nonlinear { .. })) {
            linear = false;
        }
        if matches!(c.source, Source::PiController { .. }) {
            linear = false;
        }
        circuit = Some(RCircuit {
            source: c.source,
            resistance,
            inductors: c.inductors.clone(),
            emf_k: c.emf.constant,
            emf_loc,
            emf_flange: c.emf.flange,
            i_state,
            z_state,
        });
    }
    let off = states.len();
    let mut bodies = Vec::new();
    for b in 0..nb {
        let reff = body_ref[b];
        let (_, dom) = &net.flanges[reff];
        let (pu, vu, pn, vn, mu) = match dom {
            Domain::Rotational => ("rad", "rad/s", "phi", "w", "kg·m²"),
            Domain::Translational => ("m", "m/s", "s", "v", "kg"),
        };
        let desc = if members[b].len() > 1 {
            format!(
                "{} are rigidly connected and form one body; inertia reflected to {}: M = Σ J·ρ² = {:.6e} {mu}",
                members[b].join(" + "),
                names[b],
                mass[b]
            )
        } else {
            format!(
                "body {} with {} = {:.6e} {mu}",
                names[b],
                if mu == "kg" { "m" } else { "J" },
                mass[b]
            )
        };
        states.push(StateInfo {
            name: format!("{}.{pn}", names[b]),
            unit: pu,
            reason: format!("position of {desc}"),
        });
        states.push(StateInfo {
            name: format!("{}.{vn}", names[b]),
            unit: vu,
            reason: format!("velocity of {desc}"),
        });
        bodies.push(BodyInfo {
            name: names[b].clone(),
            members: members[b].clone(),
            generalized_inertia: mass[b],
            unit: mu,
            q: off + 2 * b,
            v: off + 2 * b + 1,
        });
        if members[b].len() > 1 {
            notes.push(format!("merged body {}: {}", names[b], members[b].join(" + ")));
        }
    }

    let mut couplings = Vec::new();
    for s in &net.springs {
        if let SpringLaw::Tangent { .. } = s.law {
            linear = false;
        }
        let (a, b) = (flange_loc[s.a.0], flange_loc[s.b.0]);
        let defl = if a == Loc::Fixed && b == Loc::Fixed {
            None
        } else {
            states.push(StateInfo {
                name: format!("{}.deflection", s.name),
                unit: match net.flanges[s.a.0].1 {
                    Domain::Rotational => "rad",
                    Domain::Translational => "m",
                },
                reason: format!(
                    "deflection δ = s_a − s_b of the spring {} (its energy variable, like Modelica's s_rel): integrated directly, so a deflection of fractions of a millimetre is not computed as the difference of two large positions",
                    s.name
                ),
            });
            Some(states.len() - 1)
        };
        couplings.push(RCoupling {
            name: s.name.clone(),
            a,
            b,
            fa: s.a,
            fb: Some(s.b),
            law: Some(s.law),
            damping: s.damping,
            defl,
        });
    }
    for d in &net.dampers {
        couplings.push(RCoupling {
            name: d.name.clone(),
            a: flange_loc[d.a.0],
            b: d.b.map(|f| flange_loc[f.0]).unwrap_or(Loc::Fixed),
            fa: d.a,
            fb: d.b,
            law: None,
            damping: d.damping,
            defl: None,
        });
    }
    let forces = net.forces.iter().map(|c| (flange_loc[c.flange.0], c.flange, c.force)).collect();

    // Probes.
    let mut rprobes = Vec::new();
    for p in &net.probes {
        let r = match &p.kind {
            ProbeKind::Position(f) => RProbe::Position(flange_loc[f.0]),
            ProbeKind::Velocity(f) => RProbe::Velocity(flange_loc[f.0]),
            ProbeKind::Current => RProbe::Current,
            ProbeKind::TerminalVoltage => RProbe::TerminalVoltage,
            ProbeKind::Tachometer {
                flange,
                gradient,
                ripple,
                cycles_per_rev,
            } => RProbe::Tachometer {
                loc: flange_loc[flange.0],
                gradient: *gradient,
                ripple: *ripple,
                cycles: *cycles_per_rev,
            },
            ProbeKind::Force(name) => {
                if let Some(k) = couplings.iter().position(|c| &c.name == name) {
                    RProbe::Coupling(k)
                } else if let Some(li) = net.links.iter().position(|l| &l.name == name) {
                    let l = &net.links[li];
                    // flanges reachable from b through rigid links other than this one
                    let mut side = vec![false; nf];
                    let mut stack = vec![l.b.0];
                    side[l.b.0] = true;
                    while let Some(f) = stack.pop() {
                        for (j, o) in net.links.iter().enumerate() {
                            if j == li {
                                continue;
                            }
                            for (x, y) in [(o.a.0, o.b.0), (o.b.0, o.a.0)] {
                                if x == f && !side[y] {
                                    side[y] = true;
                                    stack.push(y);
                                }
                            }
                        }
                    }
                    match flange_loc[l.b.0] {
                        Loc::Body { b, ratio } if !side[l.a.0] => RProbe::Link {
                            side_b: side,
                            body: b,
                            ratio_b: ratio,
                        },
                        _ => {
                            return Err(SimError::invalid_model(
                                format!("probe {}", p.name),
                                format!("the force through '{name}' is not determined (fixed or in a rigid loop)"),
                            ))
                        }
                    }
                } else {
                    return Err(SimError::invalid_model(format!("probe {}", p.name), format!("it names no element '{name}'")));
                }
            }
        };
        rprobes.push(r);
    }

    let signal = net.circuit.as_ref().map(|c| c.source.signal()).unwrap_or(StepSignal {
        before: 0.0,
        after: 0.0,
        time: 0.0,
    });
    Ok(System {
        states,
        bodies,
        notes,
        probes: net.probes.clone(),
        signal,
        inv_mass: mass.iter().map(|m| 1.0 / m).collect(),
        flange_loc,
        flange_names: net.flanges.iter().map(|f| f.0.clone()).collect(),
        couplings,
        forces,
        inertia_flanges,
        circuit,
        rprobes,
        linear,
    })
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
        [self.signal.at(t), 1.0]
    }

    /// Index of a state by name.
    pub fn state_index(&self, name: &str) -> Option<usize> {
        self.states.iter().position(|s| s.name == name)
    }

    #[inline]
    fn pos<T: Real>(&self, loc: Loc, x: &[T]) -> T {
        match loc {
            Loc::Fixed => T::from(0.0),
            Loc::Body { b, ratio } => T::from(ratio) * x[self.bodies[b].q],
        }
    }
    #[inline]
    fn vel<T: Real>(&self, loc: Loc, x: &[T]) -> T {
        match loc {
            Loc::Fixed => T::from(0.0),
            Loc::Body { b, ratio } => T::from(ratio) * x[self.bodies[b].v],
        }
    }
    #[inline]
    fn apply<T: Real>(&self, loc: Loc, force: T, dx: &mut [T]) {
        if let Loc::Body { b, ratio } = loc {
            dx[self.bodies[b].v] += T::from(ratio * self.inv_mass[b]) * force;
        }
    }

    fn deflection<T: Real>(&self, c: &RCoupling, x: &[T]) -> T {
        match c.defl {
            Some(k) => x[k],
            None => T::from(0.0),
        }
    }

    fn coupling_force<T: Real>(&self, c: &RCoupling, x: &[T]) -> T {
        let rate = self.vel(c.a, x) - self.vel(c.b, x);
        let mut f = T::from(c.damping) * rate;
        if let Some(law) = &c.law {
            f += law.force(self.deflection(c, x));
        }
        f
    }

    /// Loop current i (state, or the imposed source current).
    pub fn current<T: Real>(&self, x: &[T], u: &[T]) -> T {
        match &self.circuit {
            Some(c) => match c.i_state {
                Some(k) => x[k],
                None => u[0],
            },
            None => T::from(0.0),
        }
    }

    /// Voltage applied by the source or controller to the motor terminals (for a current
    /// source: R·i + k_τ·ω, the voltage it must deliver without inductance).
    fn source_voltage<T: Real>(&self, x: &[T], u: &[T]) -> (T, T) {
        let c = self.circuit.as_ref().expect("circuit");
        let i = self.current(x, u);
        match c.source {
            Source::Voltage(_) => (u[0], u[0]),
            Source::Current(_) => {
                let v = T::from(c.resistance) * i + T::from(c.emf_k) * self.vel(c.emf_loc, x);
                (v, v)
            }
            Source::PiController { kp, ki, voltage_limit, .. } => {
                let z = x[c.z_state.expect("z")];
                let unsat = T::from(kp) * (u[0] - i) + T::from(ki) * z;
                (unsat.clamp_to(-voltage_limit, voltage_limit), unsat)
            }
        }
    }

    /// The model equations ẋ = f(x, u), generic over the number type (values or dual numbers).
    pub fn eval<T: Real>(&self, x: &[T], u: &[T], dx: &mut [T]) {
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
            if let Some(k) = c.defl {
                dx[k] = self.vel(c.a, x) - self.vel(c.b, x);
            }
        }
        for &(loc, _, f) in &self.forces {
            self.apply(loc, T::from(f) * u[1], dx);
        }
        if let Some(c) = &self.circuit {
            let i = self.current(x, u);
            self.apply(c.emf_loc, T::from(c.emf_k) * i, dx);
            if let Some(k) = c.i_state {
                let (usrc, unsat) = self.source_voltage(x, u);
                if let (Some(z), Source::PiController { kp, .. }) = (c.z_state, c.source) {
                    let e = u[0] - i;
                    dx[z] = if kp > 0.0 { e + (usrc - unsat) / T::from(kp) } else { e };
                }
                let mut l = T::from(0.0);
                for ind in &c.inductors {
                    l += ind.inductance(i);
                }
                dx[k] = (usrc - T::from(c.resistance) * i - T::from(c.emf_k) * self.vel(c.emf_loc, x)) / l;
            }
        }
    }

    /// ẋ = f(x, u) in plain numbers.
    pub fn rhs(&self, x: &[f64], u: &[f64], dx: &mut [f64]) {
        self.eval(x, u, dx)
    }

    /// Jacobian-vector product (∂f/∂x)·v at (x, u), exact (dual numbers; [`crate::solve::Dynamics::jac_vec`]).
    pub fn jac_vec(&self, x: &[f64], u: &[f64], v: &[f64], out: &mut [f64]) {
        crate::solve::Dynamics::jac_vec(self, x, u, v, out)
    }

    /// Jacobians A = ∂f/∂x and B = ∂f/∂u at (x, u) ([`crate::solve::Dynamics::jacobians`]). For a
    /// linear system they are the state-space matrices ẋ = A·x + B·u, exact to rounding.
    pub fn jacobians(&self, x: &[f64], u: &[f64]) -> (DMatrix<f64>, DMatrix<f64>) {
        crate::solve::Dynamics::jacobians(self, x, u)
    }

    /// The probes as an affine map y = C·x + D·u, when every probe is affine in (x, u): a linear
    /// system whose tachometer has no ripple (the ripple's sin(cycles·φ) is not). Columns by
    /// probing [`Self::outputs`] at the unit vectors (exact to rounding for an affine map), so
    /// that a run's outputs cost a matrix-vector product per sample instead of a model evaluation.
    pub fn affine_outputs(&self) -> Option<AffineOutputs> {
        let rippled = self
            .rprobes
            .iter()
            .any(|p| matches!(p, RProbe::Tachometer { ripple, .. } if *ripple != 0.0));
        if !self.linear || rippled {
            return None;
        }
        let (n, m) = (self.n(), self.rprobes.len());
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
        Some(AffineOutputs { n, c, d, offset: y0 })
    }

    /// Values of all probes at state x and input u (in `probes` order).
    pub fn outputs(&self, x: &[f64], u: &[f64], out: &mut [f64]) {
        let n = self.n();
        let mut dx = vec![0.0; n];
        self.eval(x, u, &mut dx);
        for (k, p) in self.rprobes.iter().enumerate() {
            out[k] = match p {
                RProbe::Position(l) => self.pos(*l, x),
                RProbe::Velocity(l) => self.vel(*l, x),
                RProbe::Coupling(c) => self.coupling_force(&self.couplings[*c], x),
                RProbe::Link { side_b, body, ratio_b } => self.link_force(side_b, *body, *ratio_b, x, u, &dx),
                RProbe::Current => self.current(x, u),
                RProbe::TerminalVoltage => self.terminal_voltage(x, u, &dx),
                RProbe::Tachometer {
                    loc,
                    gradient,
                    ripple,
                    cycles,
                } => {
                    let w = self.vel(*loc, x);
                    let phi = self.pos(*loc, x);
                    gradient * w * (1.0 + 0.5 * ripple * (cycles * phi).sin())
                }
            };
        }
    }

    /// Terminal voltage u = R·i + L(i)·di/dt + k_τ·ω (equals the source voltage for voltage
    /// sources; for the ideal current source there is no L and u = R·i + k_τ·ω).
    fn terminal_voltage(&self, x: &[f64], u: &[f64], dx: &[f64]) -> f64 {
        let Some(c) = &self.circuit else { return 0.0 };
        let i = self.current(x, u);
        let l: f64 = c.inductors.iter().map(|ind| ind.inductance(i)).sum();
        let didt = c.i_state.map(|k| dx[k]).unwrap_or(0.0);
        c.resistance * i + l * didt + c.emf_k * self.vel(c.emf_loc, x)
    }

    fn link_force(&self, side_b: &[bool], body: usize, ratio_b: f64, x: &[f64], u: &[f64], dx: &[f64]) -> f64 {
        // M_B·q̈ = Q_ext,B + ρ_b·f  →  f = (M_B·q̈ − Q_ext,B)/ρ_b
        let ratio = |f: FlangeId| match self.flange_loc[f.0] {
            Loc::Body { ratio, .. } => ratio,
            Loc::Fixed => 0.0,
        };
        let mut m_b = 0.0;
        for &(f, j) in &self.inertia_flanges {
            if side_b[f.0] {
                m_b += j * ratio(f) * ratio(f);
            }
        }
        let mut q_ext = 0.0;
        for c in &self.couplings {
            let f = self.coupling_force(c, x);
            if side_b[c.fa.0] {
                q_ext -= ratio(c.fa) * f;
            }
            if let Some(fb) = c.fb {
                if side_b[fb.0] {
                    q_ext += ratio(fb) * f;
                }
            }
        }
        for &(_, fl, f) in &self.forces {
            if side_b[fl.0] {
                q_ext += ratio(fl) * f * u[1];
            }
        }
        if let Some(c) = &self.circuit {
            if side_b[c.emf_flange.0] {
                q_ext += ratio(c.emf_flange) * c.emf_k * self.current(x, u);
            }
        }
        let acc = dx[self.bodies[body].v];
        (m_b * acc - q_ext) / ratio_b
    }

    /// Stored energy: kinetic ½·M·v², spring potential, gravity potential −f·s and magnetic energy [J].
    pub fn stored_energy(&self, x: &[f64], u: &[f64]) -> f64 {
        let mut e = 0.0;
        for (b, body) in self.bodies.iter().enumerate() {
            e += 0.5 * (1.0 / self.inv_mass[b]) * x[body.v] * x[body.v];
        }
        for c in &self.couplings {
            if let Some(law) = &c.law {
                e += law.energy(self.deflection(c, x));
            }
        }
        for &(loc, _, f) in &self.forces {
            e -= f * u[1] * self.pos(loc, x);
        }
        if let Some(c) = &self.circuit {
            let i = self.current(x, u);
            e += c.inductors.iter().map(|l| l.energy(i)).sum::<f64>();
        }
        e
    }

    /// Power delivered by the source to the motor terminals [W].
    pub fn input_power(&self, x: &[f64], u: &[f64]) -> f64 {
        if self.circuit.is_none() {
            return 0.0;
        }
        let (v, _) = self.source_voltage(x, u);
        v * self.current(x, u)
    }

    /// Power dissipated in resistors and dampers [W].
    pub fn dissipated_power(&self, x: &[f64], u: &[f64]) -> f64 {
        let mut p = 0.0;
        for c in &self.couplings {
            let r = self.vel(c.a, x) - self.vel(c.b, x);
            p += c.damping * r * r;
        }
        if let Some(c) = &self.circuit {
            let i = self.current(x, u);
            p += c.resistance * i * i;
        }
        p
    }

    /// Checks a state for the singularity of nonlinear springs; returns the offending spring.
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

    /// Name of the flange with index `f` (for messages).
    pub fn flange_name(&self, f: FlangeId) -> &str {
        &self.flange_names[f.0]
    }

    /// Position of a flange at state x.
    pub fn flange_position(&self, f: FlangeId, x: &[f64]) -> f64 {
        self.pos(self.flange_loc[f.0], x)
    }

    /// Index of the body a flange belongs to (None when fixed).
    pub fn flange_body(&self, f: FlangeId) -> Option<(usize, f64)> {
        match self.flange_loc[f.0] {
            Loc::Body { b, ratio } => Some((b, ratio)),
            Loc::Fixed => None,
        }
    }

    /// Indices of the states that feed back into the dynamics: all but the body positions,
    /// which are pure integrators of the velocities (nothing depends on them but outputs).
    pub fn dynamic_states(&self) -> Vec<usize> {
        (0..self.n()).filter(|k| !self.bodies.iter().any(|b| b.q == *k)).collect()
    }

    /// Static equilibrium with all velocities zero: the state x₀ and the source value u₀
    /// (holding current or voltage) with f(x₀, u₀) = 0 and the flange `anchor` at position 0.
    /// Newton iterations with the exact Jacobian over the deflections, electrical states and u₀.
    pub fn static_equilibrium(&self, anchor: FlangeId) -> Result<(Vec<f64>, f64), SimError> {
        let n = self.n();
        let is_q = |k: usize| self.bodies.iter().any(|b| b.q == k);
        let is_v = |k: usize| self.bodies.iter().any(|b| b.v == k);
        let unknown: Vec<usize> = (0..n).filter(|&k| !is_q(k) && !is_v(k)).collect();
        let eqs: Vec<usize> = (0..n)
            .filter(|&k| is_v(k) || (!is_q(k) && self.states[k].unit != "rad" && self.states[k].unit != "m"))
            .collect();
        let m = unknown.len() + 1;
        if eqs.len() != m {
            return Err(SimError::invalid_model(
                "fidelity.start=equilibrium",
                "the holding problem is not square (the structure is not a chain)",
            ));
        }
        let mut x = vec![0.0; n];
        let mut u0 = 0.0;
        let mut converged = false;
        for _ in 0..60 {
            let mut res = DVector::zeros(m);
            let mut jac = DMatrix::zeros(m, m);
            let mut dx = vec![0.0; n];
            self.eval(&x, &[u0, 1.0], &mut dx);
            for (r, &e) in eqs.iter().enumerate() {
                res[r] = dx[e];
            }
            for col in 0..m {
                let xd: Vec<Dual> = (0..n)
                    .map(|k| Dual::new(x[k], if col < m - 1 && unknown[col] == k { 1.0 } else { 0.0 }))
                    .collect();
                let ud = [Dual::new(u0, if col == m - 1 { 1.0 } else { 0.0 }), Dual::from(1.0)];
                let mut dd = vec![Dual::from(0.0); n];
                self.eval(&xd, &ud, &mut dd);
                for (r, &e) in eqs.iter().enumerate() {
                    jac[(r, col)] = dd[e].d;
                }
            }
            let step = jac
                .lu()
                .solve(&(-&res))
                .ok_or_else(|| SimError::solve_failed(SolveStage::Equilibrium, "singular Jacobian (no unique holding state)"))?;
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
        let mut dx = vec![0.0; n];
        self.eval(&x, &[u0, 1.0], &mut dx);
        if !converged && !eqs.iter().all(|&e| dx[e].abs() < 1e-9) {
            return Err(SimError::solve_failed(SolveStage::Equilibrium, "Newton iterations did not converge"));
        }
        // body positions consistent with the deflections, anchor at 0: walk the springs
        let (ab, _) = self
            .flange_body(anchor)
            .ok_or_else(|| SimError::invalid_model(self.flange_name(anchor), "the equilibrium's anchor flange is fixed"))?;
        let mut known = vec![false; self.bodies.len()];
        known[ab] = true;
        x[self.bodies[ab].q] = 0.0;
        for _ in 0..self.bodies.len() {
            for c in &self.couplings {
                let Some(k) = c.defl else { continue };
                if let (Loc::Body { b: ba, ratio: ra }, Loc::Body { b: bb, ratio: rb }) = (c.a, c.b) {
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
        Ok((x, u0))
    }
}

impl crate::solve::Dynamics for System {
    fn n(&self) -> usize {
        self.states.len()
    }
    fn input(&self, t: f64) -> [f64; N_INPUTS] {
        System::input(self, t)
    }
    fn step_time(&self) -> f64 {
        self.signal.time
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
