//! Step 2, rigid merging: nodes joined by rigid constraints (gears R2T, rigid connections) or
//! held by a `Fixed` become one rigid body, or the frame.
//!
//! A union–find over the nodes plus a virtual frame node keeps, for every node f, the factor
//! k_f with s_f = k_f·s_root (a constraint s_a = ρ·s_b merges the roots with
//! s_root(b) = k_a/(ρ·k_b)·s_root(a)). Each body is referred to its *reference flange*, the
//! node of its first inertia: every flange of body b moves as s_f = ρ_f·q_b with
//! ρ_f = k_f/k_ref, and the body's generalised inertia is M_b = Σ J_i·ρ_i² (the inertias
//! reflected through the ratio squared).

use super::netlist::Netlist;
use crate::elements::Domain;
use crate::error::SimError;

/// Where a flange moves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FlangeLocation {
    /// On the fixed frame: s = 0.
    Fixed,
    /// On rigid body `body`: s = ratio·q_body.
    OnBody {
        /// Index of the body in [`super::System::bodies`].
        body: usize,
        /// ρ_f = ds/dq_body [1, rad/m or m/rad].
        ratio: f64,
    },
}

/// One rigid body after merging.
#[derive(Clone, Debug)]
pub(crate) struct RigidBody {
    /// Name of its first inertia (the reference).
    pub name: String,
    /// Names of the merged inertias, in the order they were added.
    pub members: Vec<String>,
    /// Domain of the reference flange (the body's coordinate q).
    pub domain: Domain,
    /// M_b = Σ J_i·ρ_i².
    pub generalized_inertia: f64,
}

/// The result of rigid merging.
#[derive(Clone, Debug)]
pub(crate) struct RigidBodies {
    /// Where each node moves.
    pub locations: Vec<FlangeLocation>,
    /// The bodies, in the order of their first inertia.
    pub bodies: Vec<RigidBody>,
    /// (node, J) of every inertia on a moving body.
    pub inertias: Vec<(usize, f64)>,
    /// Decisions in words (inertias held by the frame).
    pub notes: Vec<String>,
}

/// Root of f and the factor k_f with s_f = k_f·s_root (path compression).
fn find(parent: &mut [(usize, f64)], f: usize) -> (usize, f64) {
    let (p, k) = parent[f];
    if p == f {
        return (f, 1.0);
    }
    let (r, kp) = find(parent, p);
    parent[f] = (r, k * kp);
    (r, k * kp)
}

/// Merges rigidly connected nodes into bodies.
pub(crate) fn merge(list: &Netlist) -> Result<RigidBodies, SimError> {
    let nf = list.nodes.len();
    let frame = nf; // virtual node
    let mut parent: Vec<(usize, f64)> = (0..=nf).map(|i| (i, 1.0)).collect();
    let mut notes = Vec::new();
    let mut union = |a: usize, b: usize, ratio: f64, name: &str| -> Result<(), SimError> {
        let (ra, ka) = find(&mut parent, a);
        let (rb, kb) = find(&mut parent, b);
        if ra == rb {
            if ra != frame && (ka - ratio * kb).abs() > 1e-12 * ka.abs().max(1.0) {
                return Err(SimError::invalid_model(name, "it closes a rigid loop with inconsistent ratios"));
            }
            return Ok(());
        }
        // s_a = ratio·s_b → ka·s_ra = ratio·kb·s_rb → s_rb = ka/(ratio·kb)·s_ra
        if rb == frame {
            parent[ra] = (rb, 0.0);
        } else {
            parent[rb] = (ra, ka / (ratio * kb));
        }
        Ok(())
    };
    for l in &list.links {
        if l.ratio == 0.0 || !l.ratio.is_finite() {
            return Err(SimError::invalid_model(
                &l.name,
                format!("ratio {} (must be finite and nonzero)", l.ratio),
            ));
        }
        union(l.a, l.b, l.ratio, &l.name)?;
    }
    for &f in &list.fixed {
        union(f, frame, 1.0, "fixed")?;
    }

    let mut root_of = vec![0usize; nf];
    let mut factor = vec![0.0; nf];
    for f in 0..nf {
        let (r, k) = find(&mut parent, f);
        root_of[f] = r;
        factor[f] = k;
    }
    // Bodies: groups not on the frame with an inertia; reference = the node of the first inertia.
    let mut body_of_root: Vec<Option<usize>> = vec![None; nf + 1];
    let mut reference_flange: Vec<usize> = Vec::new();
    let mut bodies: Vec<RigidBody> = Vec::new();
    for inertia in &list.inertias {
        let r = root_of[inertia.node];
        if r == frame {
            notes.push(format!(
                "{} is fixed to the frame (Modelica Fixed): it does not move and gets no states",
                inertia.name
            ));
            continue;
        }
        if inertia.inertia <= 0.0 || !inertia.inertia.is_finite() {
            return Err(SimError::invalid_model(
                &inertia.name,
                format!("inertia must be > 0 (got {})", inertia.inertia),
            ));
        }
        let b = match body_of_root[r] {
            Some(b) => b,
            None => {
                body_of_root[r] = Some(bodies.len());
                reference_flange.push(inertia.node);
                bodies.push(RigidBody {
                    name: inertia.name.clone(),
                    members: Vec::new(),
                    domain: list.nodes[inertia.node].domain,
                    generalized_inertia: 0.0,
                });
                bodies.len() - 1
            }
        };
        bodies[b].members.push(inertia.name.clone());
    }
    let mut locations = vec![FlangeLocation::Fixed; nf];
    for f in 0..nf {
        let r = root_of[f];
        if r == frame {
            continue;
        }
        match body_of_root[r] {
            Some(body) => {
                locations[f] = FlangeLocation::OnBody {
                    body,
                    ratio: factor[f] / factor[reference_flange[body]],
                };
            }
            None => {
                // No inertia anywhere in its rigid group: only allowed if nothing acts on it.
                if list.acted_on(f) {
                    return Err(SimError::invalid_model(
                        &list.nodes[f].name,
                        "the flange carries forces but no inertia is rigidly connected to it (a massless node would make the model a DAE)",
                    ));
                }
            }
        }
    }
    let mut inertias = Vec::new();
    for inertia in &list.inertias {
        if let FlangeLocation::OnBody { body, ratio } = locations[inertia.node] {
            bodies[body].generalized_inertia += inertia.inertia * ratio * ratio;
            inertias.push((inertia.node, inertia.inertia));
        }
    }
    Ok(RigidBodies {
        locations,
        bodies,
        inertias,
        notes,
    })
}
