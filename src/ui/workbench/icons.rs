//! Component icons in the spirit of MSL's, drawn in the class's icon coordinates
//! ({{-100,-100},{100,100}}) and mapped through the placement, so that a rotated or flipped
//! component is drawn rotated or flipped. Colours as in MSL: electrical blue, rotational grey,
//! translational green.

use egui::{Color32, Pos2, Stroke};
use measbot_sim::elements::{Domain, PortKind};
use measbot_sim::modelica::msl::ClassRole;
use measbot_sim::workbench::Kind;

/// MSL's electrical blue.
pub const ELECTRICAL: Color32 = Color32::from_rgb(0, 0, 255);
/// MSL's rotational grey.
pub const ROTATIONAL: Color32 = Color32::from_rgb(95, 95, 95);
/// MSL's translational green.
pub const TRANSLATIONAL: Color32 = Color32::from_rgb(0, 127, 0);
/// measbot's own classes.
pub const MEASBOT: Color32 = Color32::from_rgb(170, 60, 20);
/// Signals (Modelica.Blocks): MSL's {0, 0, 127}, lightened to be read on the dark canvas.
pub const SIGNAL: Color32 = Color32::from_rgb(90, 120, 235);

/// The colour of a port (and its lines).
pub fn port_colour(kind: PortKind) -> Color32 {
    match kind {
        PortKind::Pin => ELECTRICAL,
        PortKind::Flange(Domain::Rotational) => ROTATIONAL,
        PortKind::Flange(Domain::Translational) => TRANSLATIONAL,
        PortKind::Signal(_) => SIGNAL,
    }
}

/// A drawing primitive in icon coordinates.
enum Prim {
    /// An open polyline.
    Line(Vec<[f64; 2]>),
    /// A closed polygon, optionally filled.
    Poly(Vec<[f64; 2]>, bool),
    /// A circle (centre, radius).
    Circle([f64; 2], f64),
    /// Text at a point.
    Text([f64; 2], &'static str),
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<[f64; 2]> {
    vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
}

fn zigzag(x0: f64, x1: f64, amp: f64, n: usize) -> Vec<[f64; 2]> {
    let mut p = vec![[x0, 0.0]];
    for k in 0..n {
        let x = x0 + (x1 - x0) * (k as f64 + 0.5) / n as f64;
        p.push([x, if k % 2 == 0 { amp } else { -amp }]);
    }
    p.push([x1, 0.0]);
    p
}

fn arc(c: [f64; 2], r: f64, a0: f64, a1: f64) -> Vec<[f64; 2]> {
    (0..=12)
        .map(|k| {
            let a = (a0 + (a1 - a0) * k as f64 / 12.0).to_radians();
            [c[0] + r * a.cos(), c[1] + r * a.sin()]
        })
        .collect()
}

fn icon(role: ClassRole) -> Vec<Prim> {
    use Prim::*;
    match role {
        ClassRole::Resistor => vec![Line(zigzag(-100.0, 100.0, 30.0, 8))],
        ClassRole::Inductor | ClassRole::SaturatingInductor => {
            let mut p = vec![Line(vec![[-100.0, 0.0], [-60.0, 0.0]]), Line(vec![[60.0, 0.0], [100.0, 0.0]])];
            for k in 0..4 {
                p.push(Line(arc([-45.0 + 30.0 * k as f64, 0.0], 15.0, 180.0, 0.0)));
            }
            if role == ClassRole::SaturatingInductor {
                p.push(Line(vec![[-60.0, -30.0], [60.0, -30.0]]));
                p.push(Line(vec![[-60.0, -40.0], [60.0, -40.0]]));
            }
            p
        }
        ClassRole::Emf => vec![
            Line(vec![[0.0, 100.0], [0.0, 50.0]]),
            Line(vec![[0.0, -100.0], [0.0, -50.0]]),
            Circle([0.0, 0.0], 50.0),
            Line(vec![[50.0, 0.0], [100.0, 0.0]]),
            Text([0.0, 0.0], "EMF"),
        ],
        ClassRole::Ground => vec![
            Line(vec![[0.0, 100.0], [0.0, 50.0]]),
            Line(vec![[-60.0, 50.0], [60.0, 50.0]]),
            Line(vec![[-40.0, 30.0], [40.0, 30.0]]),
            Line(vec![[-20.0, 10.0], [20.0, 10.0]]),
        ],
        ClassRole::StepVoltage | ClassRole::ConstantVoltage | ClassRole::StepCurrent | ClassRole::ConstantCurrent => {
            let mut p = vec![
                Line(vec![[-100.0, 0.0], [-50.0, 0.0]]),
                Line(vec![[50.0, 0.0], [100.0, 0.0]]),
                Circle([0.0, 0.0], 50.0),
            ];
            if matches!(role, ClassRole::StepVoltage | ClassRole::ConstantVoltage) {
                p.push(Line(vec![[-50.0, 0.0], [50.0, 0.0]]));
                p.push(Text([-70.0, 30.0], "+"));
            } else {
                p.push(Line(vec![[0.0, -50.0], [0.0, 50.0]]));
                p.push(Poly(vec![[25.0, 0.0], [5.0, 8.0], [5.0, -8.0]], true));
            }
            if matches!(role, ClassRole::StepVoltage | ClassRole::StepCurrent) {
                p.push(Line(vec![[-30.0, -75.0], [0.0, -75.0], [0.0, -55.0], [30.0, -55.0]]));
            }
            p
        }
        ClassRole::PiController => vec![
            Line(vec![[-100.0, 0.0], [-60.0, 0.0]]),
            Line(vec![[60.0, 0.0], [100.0, 0.0]]),
            Poly(rect(-60.0, -50.0, 60.0, 50.0), false),
            Text([0.0, 0.0], "PI ±U"),
        ],
        ClassRole::Inertia => vec![
            Line(vec![[-100.0, 0.0], [-50.0, 0.0]]),
            Line(vec![[50.0, 0.0], [100.0, 0.0]]),
            Poly(rect(-50.0, -60.0, 50.0, 60.0), true),
        ],
        ClassRole::Mass => vec![
            Line(vec![[-100.0, 0.0], [-55.0, 0.0]]),
            Line(vec![[55.0, 0.0], [100.0, 0.0]]),
            Poly(rect(-55.0, -40.0, 55.0, 40.0), true),
        ],
        ClassRole::Spring(_) => vec![Line(zigzag(-100.0, 100.0, 40.0, 6))],
        ClassRole::TanSpring => vec![Line(zigzag(-100.0, 100.0, 40.0, 6)), Text([0.0, -65.0], "tan")],
        ClassRole::Damper(_) => vec![
            Line(vec![[-100.0, 0.0], [-30.0, 0.0]]),
            Line(vec![[-30.0, -30.0], [-30.0, 30.0]]),
            Line(vec![[60.0, -40.0], [-60.0, -40.0], [-60.0, 40.0], [60.0, 40.0]]),
            Line(vec![[60.0, 0.0], [100.0, 0.0]]),
            Line(vec![[60.0, -40.0], [60.0, 40.0]]),
        ],
        ClassRole::SpringDamper(_) => vec![
            Line(vec![[-100.0, 0.0], [-80.0, 0.0], [-80.0, 40.0]]),
            Line(vec![[80.0, 0.0], [100.0, 0.0]]),
            Line(vec![[80.0, 40.0], [80.0, -40.0]]),
            Line({
                let mut z = zigzag(-80.0, 80.0, 15.0, 6);
                for p in &mut z {
                    p[1] += 40.0;
                }
                z
            }),
            Line(vec![[-80.0, 40.0], [-80.0, -40.0], [-10.0, -40.0]]),
            Line(vec![[-10.0, -60.0], [-10.0, -20.0]]),
            Line(vec![[30.0, -60.0], [-30.0, -60.0], [-30.0, -20.0], [30.0, -20.0]]),
            Line(vec![[30.0, -40.0], [80.0, -40.0]]),
        ],
        ClassRole::IdealGear => vec![
            Line(vec![[-100.0, 0.0], [-40.0, 0.0]]),
            Line(vec![[40.0, 0.0], [100.0, 0.0]]),
            Poly(rect(-40.0, -60.0, -10.0, 60.0), false),
            Poly(rect(10.0, -30.0, 40.0, 30.0), false),
        ],
        ClassRole::IdealGearR2T => vec![
            Line(vec![[-100.0, 0.0], [-40.0, 0.0]]),
            Circle([-20.0, 20.0], 25.0),
            Poly(rect(-50.0, -30.0, 80.0, -10.0), false),
            Line(vec![[80.0, -20.0], [100.0, -20.0], [100.0, 0.0]]),
        ],
        ClassRole::Rod => vec![Line(vec![[-100.0, 0.0], [100.0, 0.0]]), Poly(rect(-60.0, -8.0, 60.0, 8.0), true)],
        ClassRole::Fixed(_) => vec![
            Line(vec![[0.0, 0.0], [0.0, -40.0]]),
            Line(vec![[-60.0, -40.0], [60.0, -40.0]]),
            Line(vec![[-60.0, -70.0], [-30.0, -40.0]]),
            Line(vec![[-20.0, -70.0], [10.0, -40.0]]),
            Line(vec![[20.0, -70.0], [50.0, -40.0]]),
        ],
        ClassRole::ConstantForce(_) => vec![
            Line(vec![[-80.0, 0.0], [60.0, 0.0]]),
            Poly(vec![[100.0, 0.0], [60.0, 20.0], [60.0, -20.0]], true),
            Text([0.0, -35.0], "const"),
        ],
        ClassRole::Tachometer => vec![
            Line(vec![[-100.0, 0.0], [-50.0, 0.0]]),
            Circle([0.0, 0.0], 50.0),
            Text([0.0, 0.0], "tacho"),
        ],
        ClassRole::Connector(_) => vec![Poly(rect(-100.0, -100.0, 100.0, 100.0), true)],
        ClassRole::Integrator => vec![Poly(rect(-80.0, -80.0, 80.0, 80.0), false), Text([0.0, 0.0], "k/s")],
        ClassRole::Gain => vec![
            Poly(vec![[-80.0, -80.0], [80.0, 0.0], [-80.0, 80.0]], false),
            Text([-25.0, 0.0], "k"),
        ],
        ClassRole::Add | ClassRole::Add3 => vec![Circle([0.0, 0.0], 70.0), Text([0.0, 0.0], "+")],
        ClassRole::Feedback => vec![
            Circle([0.0, 0.0], 60.0),
            Line(vec![[-100.0, 0.0], [-60.0, 0.0]]),
            Line(vec![[60.0, 0.0], [100.0, 0.0]]),
            Line(vec![[0.0, -100.0], [0.0, -60.0]]),
            Text([-30.0, 25.0], "+"),
            Text([25.0, -30.0], "−"),
        ],
        ClassRole::Product => vec![Circle([0.0, 0.0], 70.0), Text([0.0, 0.0], "×")],
        ClassRole::Constant => vec![
            Poly(rect(-80.0, -80.0, 80.0, 80.0), false),
            Line(vec![[-60.0, 0.0], [60.0, 0.0]]),
            Text([0.0, -45.0], "k"),
        ],
        ClassRole::Step => vec![
            Poly(rect(-80.0, -80.0, 80.0, 80.0), false),
            Line(vec![[-60.0, -40.0], [0.0, -40.0], [0.0, 40.0], [60.0, 40.0]]),
        ],
        ClassRole::Limiter => vec![
            Poly(rect(-80.0, -80.0, 80.0, 80.0), false),
            Line(vec![[-60.0, -40.0], [-30.0, -40.0], [30.0, 40.0], [60.0, 40.0]]),
        ],
        ClassRole::TransferFunction => vec![
            Poly(rect(-80.0, -80.0, 80.0, 80.0), false),
            Line(vec![[-50.0, 0.0], [50.0, 0.0]]),
            Text([0.0, 30.0], "b(s)"),
            Text([0.0, -30.0], "a(s)"),
        ],
        ClassRole::Scope => vec![
            Poly(rect(-80.0, -60.0, 80.0, 60.0), false),
            Line((0..=16).map(|k| [-60.0 + 7.5 * k as f64, 30.0 * (k as f64 * 0.8).sin()]).collect()),
        ],
        ClassRole::SignalVoltage | ClassRole::SignalCurrent => {
            let mut p = vec![
                Line(vec![[-100.0, 0.0], [-50.0, 0.0]]),
                Line(vec![[50.0, 0.0], [100.0, 0.0]]),
                Line(vec![[0.0, 100.0], [0.0, 50.0]]),
                Circle([0.0, 0.0], 50.0),
            ];
            if role == ClassRole::SignalVoltage {
                p.push(Line(vec![[-50.0, 0.0], [50.0, 0.0]]));
                p.push(Text([-70.0, 30.0], "+"));
            } else {
                p.push(Line(vec![[0.0, -50.0], [0.0, 50.0]]));
                p.push(Poly(vec![[25.0, 0.0], [5.0, 8.0], [5.0, -8.0]], true));
            }
            p
        }
        ClassRole::SignalForce(d) => vec![
            Line(vec![[-100.0, 0.0], [60.0, 0.0]]),
            Poly(vec![[100.0, 0.0], [60.0, 20.0], [60.0, -20.0]], true),
            Text([0.0, -35.0], if d == Domain::Rotational { "τ" } else { "f" }),
        ],
        ClassRole::MotionSensor(d, velocity) => vec![
            Line(vec![[-100.0, 0.0], [-50.0, 0.0]]),
            Line(vec![[50.0, 0.0], [100.0, 0.0]]),
            Circle([0.0, 0.0], 50.0),
            Text(
                [0.0, 0.0],
                match (d, velocity) {
                    (Domain::Rotational, true) => "ω",
                    (Domain::Rotational, false) => "φ",
                    (Domain::Translational, true) => "v",
                    (Domain::Translational, false) => "s",
                },
            ),
        ],
        ClassRole::CurrentSensor => vec![
            Line(vec![[-100.0, 0.0], [-50.0, 0.0]]),
            Line(vec![[50.0, 0.0], [100.0, 0.0]]),
            Line(vec![[0.0, -100.0], [0.0, -50.0]]),
            Circle([0.0, 0.0], 50.0),
            Text([0.0, 0.0], "A"),
        ],
    }
}

/// Draws the icon of `kind` through `to_screen` (icon coordinates → screen) in `colour`.
pub fn draw(painter: &egui::Painter, kind: &Kind, to_screen: &dyn Fn([f64; 2]) -> Pos2, colour: Color32, width: f32, font: f32) {
    let stroke = Stroke::new(width, colour);
    let prims = match kind {
        Kind::Table(c) => icon(c.role),
        Kind::Subsystem(_) => vec![Prim::Poly(rect(-100.0, -100.0, 100.0, 100.0), false)],
    };
    for p in prims {
        match p {
            Prim::Line(pts) => {
                painter.add(egui::Shape::line(pts.into_iter().map(to_screen).collect(), stroke));
            }
            Prim::Poly(pts, filled) => {
                let pts: Vec<Pos2> = pts.into_iter().map(to_screen).collect();
                let fill = if filled {
                    colour.gamma_multiply(0.25)
                } else {
                    Color32::TRANSPARENT
                };
                painter.add(egui::Shape::convex_polygon(pts, fill, stroke));
            }
            Prim::Circle(c, r) => {
                let c0 = to_screen(c);
                let edge = to_screen([c[0] + r, c[1]]);
                painter.circle_stroke(c0, c0.distance(edge), stroke);
            }
            Prim::Text(at, text) => {
                painter.text(
                    to_screen(at),
                    egui::Align2::CENTER_CENTER,
                    text,
                    egui::FontId::proportional(font),
                    colour,
                );
            }
        }
    }
}

/// The colour a component's icon is drawn in: its ports' domain, measbot's own classes in
/// their own colour.
pub fn colour(kind: &Kind, ports: &[measbot_sim::workbench::PortView]) -> Color32 {
    match kind {
        Kind::Table(c) if c.library() == measbot_sim::modelica::msl::Library::Blocks => SIGNAL,
        Kind::Table(c) if c.is_measbot() => MEASBOT,
        Kind::Table(c)
            if matches!(
                c.role,
                ClassRole::Emf | ClassRole::CurrentSensor | ClassRole::SignalVoltage | ClassRole::SignalCurrent
            ) =>
        {
            ELECTRICAL
        }
        Kind::Table(c) if matches!(c.role, ClassRole::MotionSensor(d, _) | ClassRole::SignalForce(d) if d == Domain::Translational) => {
            TRANSLATIONAL
        }
        Kind::Table(c) if matches!(c.role, ClassRole::MotionSensor(..) | ClassRole::SignalForce(_)) => ROTATIONAL,
        _ => ports.first().map_or(ROTATIONAL, |p| port_colour(p.kind)),
    }
}
