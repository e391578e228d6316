//! Every model constant, derived in one place from the data sheets of the lab texts
//! (Preparations 4, 6, 7 and 8), with its symbol, unit, source and derivation.
//!
//! Keys are part of the CLI and URL contract (`motor.torque_constant`, …). Values are SI.
//! Setting a value overrides exactly that constant: nothing else is recomputed, so the
//! derivation texts always describe the data-sheet default.

use crate::error::{InvalidConfig, SimError};
use std::f64::consts::PI;

/// Imperial conversions from the footnote of the lab text (section 1.2.4).
pub mod imperial {
    /// 1 inch in metres.
    pub const INCH_M: f64 = 0.0254;
    /// 1 ounce-force in newtons: 16 oz = 0.45359 kp and 1 kp = 9.81 N.
    pub const OUNCE_FORCE_N: f64 = 0.45359 / 16.0 * 9.81;
}

/// Revolutions per minute to rad/s: 60 RPM = 1 Hz = 2π rad/s (seed 001, tips).
pub const RAD_PER_S_PER_RPM: f64 = 2.0 * PI / 60.0;

/// Data-sheet numbers that are not model parameters but that the lab's answers quote (Task 9's
/// simplifications), with their sources.
pub mod datasheet {
    /// Figure A.3, Winding specifications: voltage constant (back-EMF) 5,8 V/kRPM (±10 %).
    pub const BACK_EMF_V_PER_KRPM: f64 = 5.8;
    /// Figure A.1, B 8000: typical backlash .003''–.010'' [in].
    pub const SCREW_BACKLASH_IN: (f64, f64) = (0.003, 0.010);
    /// Figure A.3, note 4: the winding resistances hold at 25 °C [°C].
    pub const WINDING_DATA_TEMPERATURE_C: f64 = 25.0;
    /// Figure A.3, Thermal data: maximal armature temperature 155 °C [°C].
    pub const MAX_ARMATURE_TEMPERATURE_C: f64 = 155.0;
    /// Figure A.3, note 1: ambient temperature 40 °C [°C].
    pub const AMBIENT_TEMPERATURE_C: f64 = 40.0;
    /// measbot's assumed plausible range of the motor's viscous friction b_m [N·m·s/rad]: the
    /// torque–speed diagram that would give it is not in the lab text.
    pub const MOTOR_FRICTION_RANGE_N_M_S_PER_RAD: (f64, f64) = (1e-5, 6e-5);
    /// Copper's linear temperature coefficient at 20 °C [1/K]: MSL 4.0
    /// `Modelica.Electrical.Machines.Thermal.Constants.alpha20Copper`.
    pub const ALPHA20_COPPER_PER_K: f64 = 3.920e-3;

    /// The back-EMF constant in SI: k_u = 5.8 V / (1000·2π/60 rad/s) [V·s/rad].
    pub fn back_emf_v_s_per_rad() -> f64 {
        BACK_EMF_V_PER_KRPM / (1000.0 * super::RAD_PER_S_PER_RPM)
    }

    /// A copper winding's resistance at `t_c` [°C] from its value `r_ref` at `t_ref_c`, as MSL's
    /// linearly temperature-dependent resistor: R = R_ref·(1 + α_ref·(T − T_ref)) with
    /// α_ref = α20/(1 + α20·(T_ref − 20 °C)) (`Modelica.Electrical.Machines.Thermal.convertAlpha`).
    pub fn copper_resistance_ohm(r_ref: f64, t_ref_c: f64, t_c: f64) -> f64 {
        let alpha_ref = ALPHA20_COPPER_PER_K / (1.0 + ALPHA20_COPPER_PER_K * (t_ref_c - 20.0));
        r_ref * (1.0 + alpha_ref * (t_c - t_ref_c))
    }
}

/// Solid aluminium disc (belt pulley) inertia about its axis: J = ½·m·r² with m = ρ·π·r²·h.
pub fn disc_inertia_kg_m2(density_kg_per_m3: f64, radius_m: f64, thickness_m: f64) -> f64 {
    0.5 * density_kg_per_m3 * PI * radius_m.powi(4) * thickness_m
}

/// How a slider or a sweep should step through a parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Scale {
    /// Linear steps (times, currents, voltages).
    Linear,
    /// Logarithmic steps (stiffness, friction, inertia).
    Log,
}

/// The component a parameter belongs to (the groups of the parameter panel).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum Group {
    /// DC servo motor M 586 0585 (Figure A.3).
    Motor,
    /// Toothed belt with two aluminium discs (section 1.2.3).
    Belt,
    /// Lead screw B-8000 (section 1.2.4, Figure A.1).
    Screw,
    /// Robot arm and its spring (section 1.2.5).
    Arm,
    /// Sources and the current controller.
    Input,
    /// Operating limits from the data sheets (Task 9).
    Limits,
    /// Tachometer (Figure A.3, tachometer data).
    Tachometer,
    /// PI speed controller on the tachometer (section 1.2.2).
    SpeedLoop,
    /// The two surfaces and the approach of the distance measurement (chapter 1).
    Distance,
    /// Solver tolerances.
    Solver,
}

impl Group {
    /// Every group, in the order the parameter panel shows them.
    pub const ALL: &'static [Group] = &[
        Group::Motor,
        Group::Belt,
        Group::Screw,
        Group::Arm,
        Group::Input,
        Group::Tachometer,
        Group::SpeedLoop,
        Group::Distance,
        Group::Limits,
        Group::Solver,
    ];

    /// Heading of the group, with the part's data-sheet name.
    pub fn title(self) -> &'static str {
        match self {
            Group::Motor => "Motor M 586 0585",
            Group::Belt => "Belt transmission",
            Group::Screw => "Screw B-8000",
            Group::Arm => "Arm and spring",
            Group::Input => "Input and controller",
            Group::Tachometer => "Tachometer",
            Group::SpeedLoop => "Speed loop (tachometer)",
            Group::Distance => "Distance measurement",
            Group::Limits => "Limits (Task 9)",
            Group::Solver => "Solver",
        }
    }
}

macro_rules! param_keys {
    ($( $variant:ident => $key:literal ),* $(,)?) => {
        /// Identifier of one model constant.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum ParamKey { $( #[doc = $key] $variant ),* }
        impl ParamKey {
            /// Every key, in panel order.
            pub const ALL: &'static [ParamKey] = &[ $( ParamKey::$variant ),* ];
            /// The key as written on the command line and in URLs.
            pub fn as_str(self) -> &'static str { match self { $( ParamKey::$variant => $key ),* } }
        }
    };
}

param_keys! {
    MotorTorqueConstant => "motor.torque_constant",
    MotorResistance => "motor.resistance",
    MotorArmatureResistance => "motor.armature_resistance",
    MotorInductance => "motor.inductance",
    MotorInductanceSplit => "motor.inductance_split",
    MotorInertia => "motor.inertia",
    MotorFriction => "motor.friction",
    InductorK1 => "inductor.k1",
    InductorK2 => "inductor.k2",
    InductorK3 => "inductor.k3",
    BeltSmallDiscInertia => "belt.small_disc_inertia",
    BeltSmallDiscFriction => "belt.small_disc_friction",
    BeltSmallDiscRadius => "belt.small_disc_radius",
    BeltLargeDiscInertia => "belt.large_disc_inertia",
    BeltLargeDiscFriction => "belt.large_disc_friction",
    BeltLargeDiscRadius => "belt.large_disc_radius",
    BeltStiffness => "belt.stiffness",
    BeltDamping => "belt.damping",
    ScrewInertia => "screw.inertia",
    ScrewRatio => "screw.ratio",
    ArmSpringStiffness => "arm.spring_stiffness",
    ArmSpringDamping => "arm.spring_damping",
    ArmMass => "arm.mass",
    ArmFriction => "arm.friction",
    ArmGravity => "arm.gravity",
    InputCurrent => "input.current",
    InputVoltage => "input.voltage",
    InputStepTime => "input.step_time",
    ControllerKp => "controller.kp",
    ControllerKi => "controller.ki",
    ControllerVoltageLimit => "controller.voltage_limit",
    TachoGradient => "tacho.gradient",
    TachoRipple => "tacho.ripple",
    TachoRippleCycles => "tacho.ripple_cycles",
    SpeedLoopKp => "speed_loop.kp",
    SpeedLoopKi => "speed_loop.ki",
    SpeedLoopReference => "speed_loop.reference",
    DistanceLowerSurface => "distance.lower_surface",
    DistanceUpperSurface => "distance.upper_surface",
    DistanceApproachSpeed => "distance.approach_speed",
    DistanceContactStiffness => "distance.contact_stiffness",
    DistanceContactDamping => "distance.contact_damping",
    LimitSpeed => "limit.speed",
    LimitPeakTorque => "limit.peak_torque",
    LimitContinuousTorque => "limit.continuous_torque",
    LimitPulseCurrent => "limit.pulse_current",
    LimitContinuousCurrent => "limit.continuous_current",
    LimitVoltage => "limit.terminal_voltage",
    LimitBeltLoad => "limit.belt_load",
    LimitArmTravel => "limit.arm_travel",
    SolverRtol => "solver.rtol",
    SolverAtol => "solver.atol",
}

impl std::fmt::Display for ParamKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl std::str::FromStr for ParamKey {
    type Err = SimError;
    fn from_str(s: &str) -> Result<Self, SimError> {
        ParamKey::ALL
            .iter()
            .copied()
            .find(|k| k.as_str() == s)
            .ok_or_else(|| SimError::unknown_key(s))
    }
}

/// Description of one model constant: what it is, where it comes from, and which values are allowed.
#[derive(Clone, Debug, serde::Serialize)]
pub struct ParamInfo {
    /// Key as used by the CLI and the URL (`arm.spring_stiffness`).
    pub key: &'static str,
    /// Symbol in the lab's notation (`k_τ`, `R_r + R_I`, …).
    pub symbol: &'static str,
    /// Data-sheet default in SI units.
    pub value: f64,
    /// SI unit.
    pub unit: &'static str,
    /// One-line meaning.
    pub meaning: &'static str,
    /// Which data-sheet field or lab sentence it comes from.
    pub source: &'static str,
    /// The derivation with numbers.
    pub derivation: String,
    /// Component group.
    pub group: Group,
    /// Smallest allowed value (inclusive unless `min_exclusive`).
    pub min: f64,
    /// Whether `min` itself is refused (for quantities that must be strictly positive).
    pub min_exclusive: bool,
    /// Largest allowed value (inclusive).
    pub max: f64,
    /// Slider scale.
    pub scale: Scale,
    /// True where the value is an estimate rather than a data-sheet number.
    pub estimate: bool,
}

impl ParamInfo {
    /// The allowed range in words, e.g. `> 0 and ≤ 1e6`.
    pub fn range_text(&self) -> String {
        let lo = if self.min_exclusive {
            format!("> {}", fmt_num(self.min))
        } else {
            format!("≥ {}", fmt_num(self.min))
        };
        format!("{lo} and ≤ {} {}", fmt_num(self.max), self.unit).trim_end().to_string()
    }

    /// The span a slider or a sweep explores around `default` (the allowed range, [`Self::check`],
    /// is wider: typed values may go anywhere in it). Log-scaled constants: 0.1×…10× the default;
    /// zero defaults (the dampings): 0…2000 N·s/m for the arm spring (critical damping of the arm
    /// mode, 2·√(k·m) = 2·√(75000·5.5) ≈ 1284 N·s/m, lies inside), 0…200 N·s/m for the belt; the
    /// source amplitudes: the
    /// motor's ±18.7 A pulse current and ±60 V terminal voltage (Figure A.3); the speed
    /// reference ±6000 rpm; the surfaces 0…∓100 mm; otherwise 0…4× (4×…0 for a negative default).
    pub fn explore_range(&self, default: f64) -> (f64, f64) {
        let (lo, hi) = match (self.scale, default) {
            (Scale::Log, d) if d > 0.0 => (d / 10.0, d * 10.0),
            (_, 0.0) => (
                0.0,
                match self.unit {
                    "N·s/m" if self.group == Group::Belt => 200.0,
                    "N·s/m" => 2000.0,
                    _ => 1.0,
                },
            ),
            (_, d) => match self.key {
                "input.current" => (-18.7, 18.7),
                "input.voltage" => (-60.0, 60.0),
                "input.step_time" => (0.0, 10.0),
                "motor.inductance_split" => (0.01, 0.99),
                // ±6000 rpm, the maximum speed (Figure A.3)
                "speed_loop.reference" => (-6000.0 * RAD_PER_S_PER_RPM, 6000.0 * RAD_PER_S_PER_RPM),
                "distance.lower_surface" => (-0.1, 0.0),
                "distance.upper_surface" => (0.0, 0.1),
                _ if d < 0.0 => (4.0 * d, 0.0),
                _ => (0.0, 4.0 * d),
            },
        };
        let lo = if self.min_exclusive {
            lo.max(self.min * 1.000001 + f64::MIN_POSITIVE)
        } else {
            lo.max(self.min)
        };
        (lo, hi.min(self.max))
    }

    /// Checks a proposed value against the allowed range.
    pub fn check(&self, value: f64) -> Result<(), SimError> {
        let ok = value.is_finite() && if self.min_exclusive { value > self.min } else { value >= self.min } && value <= self.max;
        if ok {
            Ok(())
        } else {
            Err(InvalidConfig::OutOfRange {
                key: self.key.to_string(),
                value,
                range: self.range_text(),
            }
            .into())
        }
    }
}

/// Parses a number as people type it ([`crate::quantity::plain_number`]: `2.5e5`, `2,5e5`,
/// `300 000`, `−3`; `1.000,5` and `75,000` are refused as ambiguous). A parameter's value may
/// carry its unit or the unit with an SI prefix (`motor.inductance` = `3.39 mH`, read by
/// [`crate::quantity::read`]); another unit is refused naming the unit expected. Anything else is
/// not a number; the error names `key` and the text. `inf`, `NaN` and overflow read as such, and
/// the range checks refuse them with the allowed range.
pub fn parse_number(key: &str, text: &str) -> Result<f64, SimError> {
    if let Some(v) = crate::quantity::plain_number(text) {
        return Ok(v);
    }
    let not_a_number = || -> SimError {
        InvalidConfig::NotANumber {
            key: key.to_string(),
            value: text.to_string(),
        }
        .into()
    };
    let Ok(k) = key.parse::<ParamKey>() else {
        return Err(not_a_number());
    };
    let unit = info_for(k).unit;
    match crate::quantity::read(key, text, unit) {
        Ok(v) => Ok(v),
        Err(e) => match e.refusal {
            crate::quantity::Refusal::WrongUnit(u) => Err(InvalidConfig::BadChoice {
                key: key.to_string(),
                value: u,
                allowed: format!("the units {unit} or {unit} with an SI prefix (m, k, …)"),
            }
            .into()),
            // a number with its unit that overflows: the range refuses it, as a plain one
            crate::quantity::Refusal::NotFinite => Ok(f64::INFINITY),
            crate::quantity::Refusal::NotANumber => Err(not_a_number()),
        },
    }
}

/// Formats a number compactly for messages and fields (`75000`, `3.9`, `4.24115e-7`): at most
/// six decimals in plain notation, seven significant digits in exponent notation.
pub fn fmt_num(v: f64) -> String {
    if v == 0.0 || (v.abs() >= 1e-3 && v.abs() < 1e7) {
        let s = format!("{v:.6}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        let s = format!("{v:.6e}");
        match s.split_once('e') {
            Some((m, e)) => format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.')),
            None => s,
        }
    }
}

/// The data-sheet derivations. Each function returns (value, derivation text).
mod derive {
    use super::*;

    pub fn back_emf_v_s_per_rad() -> f64 {
        datasheet::back_emf_v_s_per_rad()
    }
    pub fn small_disc_inertia() -> (f64, String) {
        let j = disc_inertia_kg_m2(2.7e3, 0.010, 0.010);
        (j, format!("solid Al disc: J = ½·ρ·π·r⁴·h = ½·2700·π·0.010⁴·0.010 = {j:.5e} kg·m²"))
    }
    pub fn large_disc_inertia() -> (f64, String) {
        let j = disc_inertia_kg_m2(2.7e3, 0.040, 0.015);
        (j, format!("solid Al disc: J = ½·ρ·π·r⁴·h = ½·2700·π·0.040⁴·0.015 = {j:.5e} kg·m²"))
    }
    pub fn belt_stiffness() -> (f64, String) {
        let elongation_m = 0.004 * 0.750;
        let k = 200.0 / elongation_m;
        (
            k,
            format!(
                "0.4 % of 750 mm = {:.1} mm at 200 N: k_b = 200 N / {elongation_m} m = {k:.1} N/m",
                elongation_m * 1e3
            ),
        )
    }
    pub fn screw_inertia() -> (f64, String) {
        let oz_in = imperial::OUNCE_FORCE_N * imperial::INCH_M; // N·m
        let per_inch = 5.2e-5 * oz_in; // kg·m² per inch of screw
        let j = per_inch / imperial::INCH_M * 1.0; // 1 m of screw
        (
            j,
            format!(
                "5.2e-5 oz·in·s² per inch of length; 1 oz·in = 0.45359/16·9.81 N·0.0254 m = {oz_in:.6e} N·m → {per_inch:.5e} kg·m² per inch; × (1 m / 0.0254 m) = {j:.5e} kg·m²"
            ),
        )
    }
    pub fn screw_ratio() -> (f64, String) {
        let r = 2.0 * PI / imperial::INCH_M;
        (
            r,
            format!("pitch 1 rev/inch: 2π rad per 0.0254 m = {r:.4} rad/m (IdealGearR2T ratio)"),
        )
    }
    pub fn tacho_gradient() -> (f64, String) {
        let g = 14.0 / (1000.0 * RAD_PER_S_PER_RPM);
        (g, format!("14 V/krpm = 14 V / (1000·2π/60 rad/s) = {g:.5} V·s/rad"))
    }

    /// Natural frequency ω_n [rad/s] of the speed loop's pole placement: a quarter of the arm
    /// mode's √(k_a/m) = √(75000/5.5) = 116.8 rad/s, so the loop does not drive the arm mode.
    pub const SPEED_LOOP_NATURAL_FREQUENCY: f64 = 30.0;
    /// Damping ratio ζ of the speed loop's pole placement.
    pub const SPEED_LOOP_DAMPING_RATIO: f64 = 0.7;

    /// The rigid robot seen from the motor shaft (belt and arm spring rigid): inertia J [kg·m²]
    /// and viscous friction b [N·m·s/rad], J = J_m + J_1 + (r_1/r_2)²·(J_2 + J_s) + m·ρ²,
    /// b = b_m + b_1 + (r_1/r_2)²·b_2 + b_a·ρ² with ρ = r_1/(r_2·n_s) the arm's travel per motor
    /// radian, from the data-sheet defaults.
    pub fn rigid_robot_at_motor() -> (f64, f64) {
        let (j1, _) = small_disc_inertia();
        let (j2, _) = large_disc_inertia();
        let (js, _) = screw_inertia();
        let (ns, _) = screw_ratio();
        let g2 = (0.010_f64 / 0.040).powi(2);
        let rho = 0.010 / (0.040 * ns);
        (
            3.88e-5 + j1 + g2 * (j2 + js) + 5.5 * rho * rho,
            3.0e-5 + 2e-5 + g2 * 5e-5 + 25.0 * rho * rho,
        )
    }

    /// PI speed gains (K_p [A/V], K_i [A/(V·s)]) by pole placement on the rigid robot with the
    /// ideal current source: J·ω̇ = k_τ·i − b·ω, i = K_p·e + K_i·∫e, e = k_t·(ω_ref − ω), so
    /// J·s² + (b + k_τ·k_t·K_p)·s + k_τ·k_t·K_i = 0; matched to s² + 2ζω_n·s + ω_n²:
    /// K_p = (2ζω_n·J − b)/(k_τ·k_t), K_i = ω_n²·J/(k_τ·k_t).
    pub fn speed_loop_gains() -> (f64, f64, String) {
        let (j, b) = rigid_robot_at_motor();
        let (kt, _) = tacho_gradient();
        let ktau = 0.056;
        let (wn, z) = (SPEED_LOOP_NATURAL_FREQUENCY, SPEED_LOOP_DAMPING_RATIO);
        let kp = (2.0 * z * wn * j - b) / (ktau * kt);
        let ki = wn * wn * j / (ktau * kt);
        (
            kp,
            ki,
            format!(
                "pole placement on the rigid robot (belt and arm rigid, ideal current source): J = {j:.4e} kg·m², b = {b:.4e} N·m·s/rad at the motor, k_τ·k_t = {:.4e} N·m·s/(A·rad)·V; characteristic polynomial J·s² + (b + k_τ·k_t·K_p)·s + k_τ·k_t·K_i with ω_n = {wn} rad/s (a quarter of the arm mode's 116.8 rad/s) and ζ = {z}: K_p = (2ζω_n·J − b)/(k_τ·k_t) = {kp:.4} A/V, K_i = ω_n²·J/(k_τ·k_t) = {ki:.4} A/(V·s)",
                ktau * kt
            ),
        )
    }
}

#[allow(clippy::too_many_arguments)] // one row of the parameter table
fn info(
    key: ParamKey,
    symbol: &'static str,
    value: f64,
    unit: &'static str,
    meaning: &'static str,
    source: &'static str,
    derivation: String,
    group: Group,
    range: (f64, bool, f64),
    scale: Scale,
) -> ParamInfo {
    ParamInfo {
        key: key.as_str(),
        symbol,
        value,
        unit,
        meaning,
        source,
        derivation,
        group,
        min: range.0,
        min_exclusive: range.1,
        max: range.2,
        scale,
        estimate: false,
    }
}

/// Strictly positive, up to `max`, and more than 10⁻¹² of `max`: a constant must stay a number
/// the closed forms can square and divide by (k_τ = 10⁻¹⁶⁰ made J·R/k_τ² infinite).
const fn pos(max: f64) -> (f64, bool, f64) {
    (max * 1e-12, true, max)
}
/// Zero or positive, up to `max`.
const fn nonneg(max: f64) -> (f64, bool, f64) {
    (0.0, false, max)
}

/// The full parameter table with data-sheet defaults, derivations and ranges, in `ParamKey::ALL`
/// order. Built once on first use (the derivation texts are formatted then), shared afterwards.
pub fn catalogue() -> &'static [ParamInfo] {
    static CATALOGUE: std::sync::OnceLock<Vec<ParamInfo>> = std::sync::OnceLock::new();
    CATALOGUE.get_or_init(build_catalogue)
}

fn build_catalogue() -> Vec<ParamInfo> {
    use Group::*;
    use ParamKey as K;
    use Scale::*;
    let k_emf = derive::back_emf_v_s_per_rad();
    let (j_small, d_small) = derive::small_disc_inertia();
    let (j_large, d_large) = derive::large_disc_inertia();
    let (k_belt, d_belt) = derive::belt_stiffness();
    let (j_screw, d_screw) = derive::screw_inertia();
    let (ratio, d_ratio) = derive::screw_ratio();
    let (tacho, d_tacho) = derive::tacho_gradient();
    let (speed_kp, speed_ki, d_speed) = derive::speed_loop_gains();
    let mut v = vec![
        info(K::MotorTorqueConstant, "k_τ", 0.056, "N·m/A",
            "torque constant M = k_τ·i, also used as the back-EMF constant U = k_τ·ω (one ideal EMF)",
            "Figure A.3, Winding specifications: Torque constant K_τ 0,056 Nm/A (±10 %)",
            format!("k_τ = 0.056 N·m/A. The back-EMF constant 5.8 V/krpm = 5.8/(1000·2π/60) = {k_emf:.5} V·s/rad differs by {:.1} % (within the ±10 % tolerance); an ideal gyrator needs one constant, so k_τ is used for both", (0.056 - k_emf) / 0.056 * 100.0),
            Motor, pos(10.0), Log),
        info(K::MotorResistance, "R_r + R_I", 1.15, "Ω",
            "terminal resistance of the winding circuit (used in the model)",
            "Figure A.3: Terminal resistance 1,15 Ω (at 25 °C); Armature resistance R_I 0,8 Ω",
            "terminal resistance = R_r + R_I = 1.15 Ω (so R_r = 0.35 Ω, R_I = 0.8 Ω)".into(),
            Motor, pos(1e3), Log),
        info(K::MotorArmatureResistance, "R_I", 0.8, "Ω",
            "armature resistance alone; not in the model, used to explain the data-sheet mechanical time constant",
            "Figure A.3: Armature resistance 0,8 Ω", "R_I = 0.8 Ω".into(), Motor, pos(1e3), Log),
        info(K::MotorInductance, "l_I", 3.39e-3, "H", "armature inductance",
            "Figure A.3: Armature inductance 3,39 mH", "3.39 mH = 3.39e-3 H".into(), Motor, pos(10.0), Log),
        info(K::MotorInductanceSplit, "L₁/(L₁+L₂)", 0.5, "1",
            "share of the inductance in the first of two series inductors (seed 001, exercise 4)",
            "seed 001, Session 1 exercise 4: two inductors in series with the same total inductance",
            "L₁ = 0.5·l_I, L₂ = 0.5·l_I".into(), Motor, (0.0, true, 0.999_999), Linear),
        {
            let mut p = info(K::MotorInertia, "J_m", 3.88e-5, "kg·m²", "rotor moment of inertia including the tachometer",
                "Figure A.3: Rotor moment of inertia (including tachometer) 3,88·10⁻⁵ kg m²",
                "3.88e-5 kg·m²".into(), Motor, pos(1.0), Log);
            p.estimate = false;
            p
        },
        {
            // b_m is an assumption: the lab text holds Figure A.3's caption and table, not the
            // torque–speed diagram whose constant-current line's slope would give it
            let (b_m, (lo, hi)) = (3.0e-5, datasheet::MOTOR_FRICTION_RANGE_N_M_S_PER_RAD);
            let w_max = 6000.0 * RAD_PER_S_PER_RPM;
            let (t0, m_cont) = (0.056 * 3.9, 0.2);
            let mut p = info(K::MotorFriction, "b_m", b_m, "N·m·s/rad",
                "viscous friction of the motor axle (torque = b_m·ω)",
                "Figure A.3's torque–speed diagram would give it (the slope of a constant-current line), but the lab text holds only the figure's caption and table, not the diagram: an ESTIMATE (an assumption, not a reading)",
                format!(
                    "assumed, not read: b_m = {b_m:.1e} N·m·s/rad supposes that the constant-current line of the continuous stall current 3.9 A (T0 = k_τ·i = {t0:.3} N·m at 0 rpm) loses b_m·ω = {:.4} N·m by the maximum speed 6000 rpm = {w_max:.1} rad/s, i.e. {:.1} % of the 0.2 N·m continuous stall torque. The plausible range {lo:.0e}…{hi:.0e} N·m·s/rad (also an assumption) spans {:.1}…{:.1} mN·m of friction torque at 6000 rpm, {:.0}…{:.0} % of it. With the real data sheet: read T0 at 0 rpm and T1 at n rpm off one constant-current line and b_m = (T0 − T1)/ω(n) (the Lab's Preparation 4 computes it)",
                    b_m * w_max,
                    b_m * w_max / m_cont * 100.0,
                    lo * w_max * 1e3,
                    hi * w_max * 1e3,
                    lo * w_max / m_cont * 100.0,
                    hi * w_max / m_cont * 100.0
                ),
                Motor, nonneg(1.0), Log);
            p.estimate = true;
            p
        },
        info(K::InductorK1, "k₁", 3.39e-3, "Wb", "saturation flux scale of the nonlinear inductor Φ = k₁·atan(k₂·i)",
            "seed 001, Session 1 exercise 5: k₁ = 3.39·10⁻³", "k₁ = 3.39e-3 Wb: the small-signal inductance k₁·k₂/k₃ equals l_I".into(), Motor, pos(10.0), Log),
        info(K::InductorK2, "k₂", 1.0, "1/A", "current scale of the nonlinear inductor",
            "seed 001, Session 1 exercise 5: k₂ = 1", "k₂ = 1 A⁻¹".into(), Motor, pos(1e3), Log),
        info(K::InductorK3, "k₃", 1.0, "1", "flux-rate factor of the nonlinear inductor: dΦ/dt = k₃·u_L, so u_L = (1/k₃)·dΦ/dt",
            "seed 001, Session 1 exercise 5: k₃ = 1",
            "k₃ = 1. The second relation of (1) is dΦ/dt = k₃·u_L (the text extraction lost the dot over Φ), so u_L = L(i)·di/dt with L(i) = k₁k₂/(k₃·(1 + (k₂i)²)): a larger k₃ means a smaller inductance; the small-signal inductance is k₁k₂/k₃".into(),
            Motor, pos(1e3), Log),
        info(K::BeltSmallDiscInertia, "J_1", j_small, "kg·m²", "inertia of the small belt disc (Ø20 mm, 10 mm thick)",
            "section 1.2.3: outer diameter 20 mm, thickness 10 mm, aluminium 2.7·10³ kg/m³", d_small, Belt, pos(1.0), Log),
        info(K::BeltSmallDiscFriction, "b_1", 2e-5, "N·m·s/rad", "viscous friction at the small disc",
            "section 1.2.3: the smaller disc has a friction coefficient of 2·10⁻⁵ Nms/rad", "2e-5 N·m·s/rad".into(), Belt, nonneg(1.0), Log),
        info(K::BeltSmallDiscRadius, "r_1", 0.010, "m", "radius of the small disc; gear ratio 1/r_1 rad/m to the belt",
            "section 1.2.3: outer diameter 20 mm", "r_1 = 20 mm / 2 = 0.010 m → IdealGearR2T ratio 1/r_1 = 100 rad/m".into(), Belt, pos(10.0), Log),
        info(K::BeltLargeDiscInertia, "J_2", j_large, "kg·m²", "inertia of the large belt disc (Ø80 mm, 15 mm thick)",
            "section 1.2.3: outer diameter 80 mm, thickness 15 mm, aluminium 2.7·10³ kg/m³", d_large, Belt, pos(1.0), Log),
        info(K::BeltLargeDiscFriction, "b_2", 5e-5, "N·m·s/rad", "viscous friction at the large disc",
            "section 1.2.3: the larger one has a friction coefficient of 5·10⁻⁵ Nms/rad", "5e-5 N·m·s/rad".into(), Belt, nonneg(1.0), Log),
        info(K::BeltLargeDiscRadius, "r_2", 0.040, "m", "radius of the large disc; gear ratio 1/r_2 rad/m to the belt",
            "section 1.2.3: outer diameter 80 mm", "r_2 = 80 mm / 2 = 0.040 m → IdealGearR2T ratio 1/r_2 = 25 rad/m (belt ratio r_2/r_1 = 4)".into(), Belt, pos(10.0), Log),
        info(K::BeltStiffness, "k_b", k_belt, "N/m", "belt stiffness (belt modelled as a translational spring)",
            "section 1.2.3: length 750 mm, elongates 0.4 % of its full length at max load 200 N", d_belt, Belt, pos(1e12), Log),
        info(K::BeltDamping, "d_b", 0.0, "N·s/m", "belt internal damping (not given in the lab: 0)",
            "not in the lab text; default 0", "0 N·s/m".into(), Belt, nonneg(1e9), Linear),
        info(K::ScrewInertia, "J_s", j_screw, "kg·m²", "inertia of 1 m of B-8000 screw",
            "Figure A.1: B 8000 screw inertia 5.2·10⁻⁵ oz·in·s²/in; screw length 1 m; footnote conversions", d_screw, Screw, pos(1.0), Log),
        info(K::ScrewRatio, "n_s", ratio, "rad/m", "screw transmission ratio φ = n_s·x (IdealGearR2T)",
            "section 1.2.4: pitch 1 revolution/inch; 1 in = 25.4 mm", d_ratio, Screw, pos(1e6), Log),
        info(K::ArmSpringStiffness, "k_a", 75e3, "N/m", "spring between screw nut and arm",
            "section 1.2.4: spring constant 75 kN/m", "75 kN/m = 75000 N/m".into(), Arm, pos(1e12), Log),
        info(K::ArmSpringDamping, "d_a", 0.0, "N·s/m", "damping in parallel with the arm spring (not given in the lab: 0)",
            "not in the lab text; default 0", "0 N·s/m".into(), Arm, nonneg(1e9), Linear),
        info(K::ArmMass, "m", 5.5, "kg", "mass of the robot arm", "section 1.2.5: the mass of the arm is 5.5 kg", "5.5 kg".into(), Arm, pos(1e4), Log),
        info(K::ArmFriction, "b_a", 25.0, "N·s/m", "viscous friction of the arm", "section 1.2.5: the friction is 25 Ns/m", "25 N·s/m".into(), Arm, nonneg(1e6), Log),
        info(K::ArmGravity, "g", 9.81, "m/s²", "gravitational acceleration acting on the vertical arm (ConstantForce −m·g)",
            "section 1.2.4 footnote: 1 kp = 9.81 N", "g = 9.81 m/s²".into(), Arm, nonneg(100.0), Linear),
        info(K::InputCurrent, "i_step", 3.9, "A", "amplitude of the current step (ideal source or controller reference)",
            "Figure A.3: Continuous stall current 3,90 A; Task 8", "3.9 A".into(), Input, (-100.0, false, 100.0), Linear),
        info(K::InputVoltage, "u_step", 1.15 * 3.9, "V", "amplitude of the voltage step (motor scenarios, Task 1)",
            "Task 1 voltage step; chosen so the locked-rotor current settles at the continuous stall current",
            "u = R·i = 1.15 Ω · 3.9 A = 4.485 V".into(), Input, (-1000.0, false, 1000.0), Linear),
        info(K::InputStepTime, "t_step", 2.0, "s", "time of the input step (robot scenarios; motor scenarios step at 0.01 s)",
            "Task 8: a step in the current at t = 2 s", "2 s".into(), Input, nonneg(1e4), Linear),
        info(K::ControllerKp, "K_p", 3.39e-3 * 2000.0, "V/A", "proportional gain of the PI current controller",
            "section 1.2.1 current controller; gains chosen here (not in the lab)",
            "K_p = l_I·ω_c with ω_c = 2000 rad/s (closed-loop current time constant 0.5 ms): 3.39e-3·2000 = 6.78 V/A".into(), Input, nonneg(1e6), Log),
        info(K::ControllerKi, "K_i", 1.15 * 2000.0, "V/(A·s)", "integral gain of the PI current controller",
            "section 1.2.1 current controller; gains chosen here (not in the lab)",
            "K_i = R·ω_c = 1.15·2000 = 2300 V/(A·s): the PI zero K_i/K_p = R/l_I cancels the electrical pole".into(), Input, nonneg(1e9), Log),
        info(K::ControllerVoltageLimit, "u_max", 60.0, "V", "saturation of the controller output voltage (±)",
            "Figure A.3: Maximum terminal voltage 60 V", "±60 V".into(), Input, pos(1e4), Linear),
        info(K::TachoGradient, "k_t", tacho, "V·s/rad", "tachometer output voltage per motor speed",
            "Figure A.3, Tachometer data: Output voltage gradient 14 V/kRPM ±10 %", d_tacho, Tachometer, nonneg(100.0), Linear),
        info(K::TachoRipple, "r_t", 0.05, "1", "tachometer ripple, peak to peak, as a fraction (used when ripple is on)",
            "Figure A.3: Ripple (maximum peak to peak) 5,0 %", "5 % = 0.05".into(), Tachometer, nonneg(1.0), Linear),
        info(K::TachoRippleCycles, "n_t", 11.0, "1/rev", "ripple cycles per motor revolution",
            "Figure A.3: Ripple frequency 11,0 cycles/rev", "11 cycles/rev".into(), Tachometer, nonneg(1e3), Linear),
        info(K::SpeedLoopKp, "K_p,ω", speed_kp, "A/V", "proportional gain of the PI speed controller: current command per volt of tachometer error",
            "section 1.2.2: \"design a controller which controls the motor angular velocity by feedback from the tachometer\"; gains chosen here (not in the lab)",
            d_speed.clone(), SpeedLoop, nonneg(1e3), Log),
        info(K::SpeedLoopKi, "K_i,ω", speed_ki, "A/(V·s)", "integral gain of the PI speed controller",
            "section 1.2.2; gains chosen here (not in the lab)", d_speed, SpeedLoop, nonneg(1e6), Log),
        info(K::SpeedLoopReference, "ω_ref", 1000.0 * RAD_PER_S_PER_RPM, "rad/s", "motor speed reference after the step (speed-control scenario)",
            "chosen here: 1000 rpm, a sixth of the 6000 rpm maximum speed (Figure A.3); the arm then moves at ω·r_1/(r_2·n_s) = 0.106 m/s",
            format!("1000 rpm · 2π/60 = {:.3} rad/s; the tachometer then reads 14 V", 1000.0 * RAD_PER_S_PER_RPM), SpeedLoop, (-1e4, false, 1e4), Linear),
        info(K::DistanceLowerSurface, "x_1", -0.02, "m", "position of the lower surface (arm position, 0 = start, up positive); the arm approaches it first",
            "chapter 1: \"By moving the robot between two surfaces, the distance between these can be computed\"; positions chosen here",
            "−20 mm".into(), Distance, (-0.5, false, 0.0), Linear),
        info(K::DistanceUpperSurface, "x_2", 0.03, "m", "position of the upper surface; the arm approaches it second",
            "chapter 1; positions chosen here", "+30 mm: the true distance is x_2 − x_1 = 50 mm".into(), Distance, (0.0, false, 0.5), Linear),
        info(K::DistanceApproachSpeed, "v_app", 0.02, "m/s", "arm speed of the approach (speed-loop reference ω_ref = v_app·r_2·n_s/r_1)",
            "chosen here: 20 mm/s",
            "0.02 m/s → ω_ref = 0.02 · 4 · 247.37 = 19.79 rad/s = 189 rpm at the motor".into(), Distance, pos(1.0), Log),
        {
            let mut p = info(K::DistanceContactStiffness, "c", 1e7, "N/m", "stiffness of the contact (MSL ElastoGap c, pushing only)",
                "not in the lab text: ESTIMATE for a stiff surface and sensor tip",
                "1e7 N/m: the contact mode √(c/m) = √(1e7/5.5) = 1348 rad/s lies well above the arm mode (117 rad/s)".into(), Distance, pos(1e12), Log);
            p.estimate = true;
            p
        },
        {
            let mut p = info(K::DistanceContactDamping, "d", 1e4, "N·s/m", "damping of the contact (MSL ElastoGap d, limited so the contact never pulls)",
                "not in the lab text: ESTIMATE",
                "1e4 N·s/m ≈ 0.67 of the critical 2·√(c·m) = 2·√(1e7·5.5) = 14 832 N·s/m".into(), Distance, nonneg(1e9), Log);
            p.estimate = true;
            p
        },
        info(K::LimitSpeed, "ω_max", 6000.0 * RAD_PER_S_PER_RPM, "rad/s", "maximum motor speed",
            "Figure A.3: Maximum speed 6000 RPM", format!("6000 rpm · 2π/60 = {:.2} rad/s", 6000.0 * RAD_PER_S_PER_RPM), Limits, pos(1e6), Linear),
        info(K::LimitPeakTorque, "M_peak", 1.05, "N·m", "peak stall torque", "Figure A.3: Peak stall torque 1,05 Nm", "1.05 N·m".into(), Limits, pos(1e3), Linear),
        info(K::LimitContinuousTorque, "M_cont", 0.2, "N·m", "continuous stall torque", "Figure A.3: Continuous stall torque 0,2 Nm", "0.2 N·m".into(), Limits, pos(1e3), Linear),
        info(K::LimitPulseCurrent, "i_pulse", 18.7, "A", "maximum pulse current", "Figure A.3: Maximum pulse current 18,7 A", "18.7 A".into(), Limits, pos(1e4), Linear),
        info(K::LimitContinuousCurrent, "i_cont", 3.9, "A", "continuous stall current", "Figure A.3: Continuous stall current 3,90 A", "3.9 A".into(), Limits, pos(1e4), Linear),
        info(K::LimitVoltage, "u_max", 60.0, "V", "maximum terminal voltage", "Figure A.3: Maximum terminal voltage 60 V", "60 V".into(), Limits, pos(1e5), Linear),
        info(K::LimitBeltLoad, "F_b,max", 200.0, "N", "maximum belt load", "section 1.2.3: max load 200 N", "200 N".into(), Limits, pos(1e7), Linear),
        info(K::LimitArmTravel, "x_max", 0.5, "m", "allowed arm travel either side of the start position",
            "section 1.2.4: the length of the screw is 1 m", "1 m screw, arm starts mid-screw: |x| ≤ 0.5 m".into(), Limits, pos(1e3), Linear),
        info(K::SolverRtol, "rtol", 1e-12, "1", "relative tolerance of the adaptive solvers (nonlinear models)",
            "measbot default: tight enough that the nearly undamped belt mode (ζ ≈ 3e-4) keeps its phase over 10 s", "1e-12".into(), Solver, (1e-14, false, 1e-2), Log),
        info(K::SolverAtol, "atol", 1e-14, "state unit", "absolute tolerance of the adaptive solvers",
            "measbot default", "1e-14".into(), Solver, (1e-18, false, 1.0), Log),
    ];
    debug_assert_eq!(v.len(), ParamKey::ALL.len());
    for (p, k) in v.iter_mut().zip(ParamKey::ALL) {
        debug_assert_eq!(p.key, k.as_str());
    }
    v
}

/// A full set of parameter values, indexed by [`ParamKey`].
#[derive(Clone, Debug, PartialEq)]
pub struct Parameters {
    values: Vec<f64>,
}

impl Default for Parameters {
    /// Data-sheet defaults.
    fn default() -> Self {
        Self {
            values: catalogue().iter().map(|p| p.value).collect(),
        }
    }
}

impl Parameters {
    /// Value of one constant (SI).
    pub fn get(&self, key: ParamKey) -> f64 {
        self.values[key as usize]
    }

    /// Sets one constant after checking its range; on error the old value stays.
    pub fn set(&mut self, key: ParamKey, value: f64) -> Result<(), SimError> {
        catalogue()[key as usize].check(value)?;
        self.values[key as usize] = value;
        Ok(())
    }

    /// Sets one constant by key string and text value, as given on the command line.
    pub fn set_str(&mut self, key: &str, value: &str) -> Result<(), SimError> {
        let k: ParamKey = key.parse()?;
        self.set(k, parse_number(key, value)?)
    }

    /// Sets without the range check (used by finite-difference analyses for tiny perturbations).
    pub(crate) fn set_unchecked(&mut self, key: ParamKey, value: f64) {
        self.values[key as usize] = value;
    }

    /// The keys whose value differs from the data-sheet default, with their values.
    pub fn changed(&self) -> Vec<(ParamKey, f64)> {
        let d = Parameters::default();
        ParamKey::ALL
            .iter()
            .copied()
            .filter(|&k| self.get(k) != d.get(k))
            .map(|k| (k, self.get(k)))
            .collect()
    }

    /// The catalogue with the current values in place of the defaults.
    pub fn list(&self) -> Vec<ParamInfo> {
        let mut c = catalogue().to_vec();
        for (p, v) in c.iter_mut().zip(&self.values) {
            p.value = *v;
        }
        c
    }
}

/// Metadata for one key.
pub fn info_for(key: ParamKey) -> &'static ParamInfo {
    &catalogue()[key as usize]
}

/// Data-sheet quantities that are no scenario parameter of their own but follow from ones that
/// are, as the lab's models need them: the gear ratios 1/r of the belt's discs (the belt as
/// two `IdealGearR2T`s) and the arm's weight −m·g (a `ConstantForce`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Derived {
    /// 1/r₁ [rad/m]: the small disc's rotation per metre of belt.
    SmallDiscRatio,
    /// 1/r₂ [rad/m]: the large disc's rotation per metre of belt.
    LargeDiscRatio,
    /// −m·g [N]: gravity on the arm, pushing it down (a `ConstantForce` on the arm's mass).
    ArmWeight,
}

impl Derived {
    /// Every derived quantity.
    pub const ALL: &'static [Derived] = &[Derived::SmallDiscRatio, Derived::LargeDiscRatio, Derived::ArmWeight];
}

/// The decimal nearest `v` at 12 significant digits: a product of data-sheet decimals without
/// the last bit of noise (5.5·9.81 is 53.955000000000005 in doubles, the data sheet's 53.955).
fn nearest_decimal(v: f64) -> f64 {
    format!("{v:.11e}").parse().unwrap_or(v)
}

fn derived_catalogue() -> &'static [ParamInfo] {
    static DERIVED: std::sync::OnceLock<Vec<ParamInfo>> = std::sync::OnceLock::new();
    DERIVED.get_or_init(|| {
        Derived::ALL
            .iter()
            .map(|d| {
                let (key, of) = match d {
                    Derived::SmallDiscRatio => ("1/belt.small_disc_radius", info_for(ParamKey::BeltSmallDiscRadius)),
                    Derived::LargeDiscRatio => ("1/belt.large_disc_radius", info_for(ParamKey::BeltLargeDiscRadius)),
                    Derived::ArmWeight => ("-arm.mass*arm.gravity", info_for(ParamKey::ArmMass)),
                };
                match d {
                    Derived::SmallDiscRatio | Derived::LargeDiscRatio => {
                        let ratio = nearest_decimal(1.0 / of.value);
                        let (symbol, disc) = match d {
                            Derived::SmallDiscRatio => ("1/r_1", "small"),
                            _ => ("1/r_2", "large"),
                        };
                        ParamInfo {
                            key,
                            symbol,
                            value: ratio,
                            unit: "rad/m",
                            meaning: if *d == Derived::SmallDiscRatio {
                                "gear ratio of the small disc to the belt: φ₁ = x_belt/r_1 (IdealGearR2T)"
                            } else {
                                "gear ratio of the large disc to the belt: φ₂ = x_belt/r_2 (IdealGearR2T)"
                            },
                            source: of.source,
                            derivation: format!(
                                "the {disc} disc's radius {} = {} m: 1/{} = 1/{} m = {} rad/m",
                                of.symbol,
                                fmt_num(of.value),
                                of.symbol,
                                fmt_num(of.value),
                                fmt_num(ratio)
                            ),
                            group: Group::Belt,
                            min: 0.0,
                            min_exclusive: true,
                            max: 1e6,
                            scale: Scale::Log,
                            estimate: false,
                        }
                    }
                    Derived::ArmWeight => {
                        let g = info_for(ParamKey::ArmGravity);
                        let weight = nearest_decimal(of.value * g.value);
                        ParamInfo {
                            key,
                            symbol: "−m·g",
                            value: -weight,
                            unit: "N",
                            meaning: "gravity on the vertical arm, pushing it down (ConstantForce on the arm's mass, x upwards)",
                            source: "section 1.2.5: the mass of the arm is 5.5 kg; section 1.2.4 footnote: 1 kp = 9.81 N",
                            derivation: format!(
                                "−m·g = −{} kg · {} m/s² = {} N",
                                fmt_num(of.value),
                                fmt_num(g.value),
                                fmt_num(-weight)
                            ),
                            group: Group::Arm,
                            min: -1e6,
                            min_exclusive: false,
                            max: 1e6,
                            scale: Scale::Linear,
                            estimate: false,
                        }
                    }
                }
            })
            .collect()
    })
}

/// The data-sheet derivation of quantity `d` (value from the catalogue's defaults).
pub fn derived_info(d: Derived) -> &'static ParamInfo {
    &derived_catalogue()[d as usize]
}
