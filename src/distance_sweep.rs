//! The distance measurement's sweep over the approach speed (seed 000 chapter 1), run one
//! simulation per frame so the page stays responsive; the physics is
//! [`measbot_sim::robot::distance`].

use measbot_sim::robot::distance::{self, DistanceMeasurement};
use measbot_sim::scenario::Run;

/// Number of approach speeds a sweep runs.
pub const SWEEP_POINTS: usize = 9;

/// A sweep over the approach speed around the current one (v/4 … 4·v, log-spaced).
#[derive(Clone, Debug)]
pub struct DistanceSweep {
    /// The settings it sweeps (cleared when they change).
    pub run: Run,
    /// The speeds still to run [m/s].
    pub pending: Vec<f64>,
    /// The results so far: (v_app [m/s], its measurement).
    pub points: Vec<(f64, DistanceMeasurement)>,
    /// Why a point failed, if one did (the sweep then stops).
    pub failure: Option<String>,
}

impl DistanceSweep {
    /// A sweep of `run` around its approach speed.
    pub fn new(run: &Run) -> Self {
        let v = run.params.get(measbot_sim::params::ParamKey::DistanceApproachSpeed);
        DistanceSweep {
            run: run.clone(),
            pending: distance::sweep_speeds(v, SWEEP_POINTS),
            points: Vec::new(),
            failure: None,
        }
    }

    /// Whether points remain.
    pub fn running(&self) -> bool {
        self.failure.is_none() && !self.pending.is_empty()
    }

    /// Runs the next point; false when there was none left.
    pub fn step(&mut self) -> bool {
        if !self.running() {
            return false;
        }
        let v = self.pending.remove(0);
        match distance::at_approach_speed(&self.run, v) {
            Ok((_, m)) => self.points.push((v, m)),
            Err(e) => self.failure = Some(format!("v_app = {} m/s: {e}", measbot_sim::params::fmt_num(v))),
        }
        true
    }
}
