//! Where a component sits in the diagram: Modelica's
//! `Placement(transformation(origin = {x, y}, extent = {{x1, y1}, {x2, y2}}, rotation = r))`.
//!
//! A point p of the class's icon (which spans {{-100,-100},{100,100}}) lands in the diagram at
//! origin + R(r)·e(p), where e maps the icon square onto the extent (a reversed extent,
//! x2 < x1, flips the icon) and R(r) rotates counter-clockwise by r degrees, as Modelica's
//! graphical annotations define it.

use crate::modelica::ast::{Arg, Expr, Modification};

/// Half the side of a class's icon in its own coordinates.
pub const ICON_HALF: f64 = 100.0;

/// A component's placement in the diagram (Modelica diagram units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    /// `origin`: the point the icon is rotated about and moved to.
    pub origin: [f64; 2],
    /// `extent`: the icon's corners relative to the origin, before rotation.
    pub extent: [[f64; 2]; 2],
    /// `rotation` [degrees, counter-clockwise].
    pub rotation_deg: f64,
}

impl Default for Placement {
    fn default() -> Self {
        Placement::at([0.0, 0.0])
    }
}

impl Placement {
    /// A 20 × 20 icon centred at `origin`, unrotated (what OMEdit places).
    pub fn at(origin: [f64; 2]) -> Self {
        Placement {
            origin,
            extent: [[-10.0, -10.0], [10.0, 10.0]],
            rotation_deg: 0.0,
        }
    }

    /// The `Placement(transformation(…))` of an annotation, `None` when it has none.
    pub fn from_annotation(annotation: Option<&Modification>) -> Option<Placement> {
        let t = annotation?.find(&["Placement", "transformation"])?.modification.as_ref()?;
        let none = |_: &str| None;
        let origin = match t.value(&["origin"]) {
            Some(Expr::Array(xy)) if xy.len() == 2 => [
                crate::modelica::eval(&xy[0], &none).ok()?,
                crate::modelica::eval(&xy[1], &none).ok()?,
            ],
            Some(_) => return None,
            None => [0.0, 0.0],
        };
        let extent = match t.value(&["extent"]).and_then(Expr::to_points) {
            Some(p) if p.len() == 2 => [p[0], p[1]],
            _ => [[-10.0, -10.0], [10.0, 10.0]],
        };
        let rotation_deg = match t.value(&["rotation"]) {
            Some(e) => crate::modelica::eval(e, &none).ok()?,
            None => 0.0,
        };
        Some(Placement {
            origin,
            extent,
            rotation_deg,
        })
    }

    /// Writes this placement into `annotation`: the `origin`, `extent` and `rotation` of its
    /// `Placement(transformation(…))` are replaced or added; every other argument (`visible`,
    /// `iconTransformation`, other annotations) is kept.
    pub fn write(&self, annotation: &mut Option<Modification>) {
        let ann = annotation.get_or_insert_with(Modification::default);
        let placement = child(ann, "Placement");
        let t = child(placement, "transformation");
        set(t, "origin", pair(self.origin));
        set(t, "extent", Expr::Array(vec![pair(self.extent[0]), pair(self.extent[1])]));
        set(t, "rotation", Expr::number(self.rotation_deg));
    }

    /// Where icon point `icon` lands in the diagram.
    pub fn transform(&self, icon: [f64; 2]) -> [f64; 2] {
        let [[x1, y1], [x2, y2]] = self.extent;
        let e = [
            x1 + (icon[0] + ICON_HALF) / (2.0 * ICON_HALF) * (x2 - x1),
            y1 + (icon[1] + ICON_HALF) / (2.0 * ICON_HALF) * (y2 - y1),
        ];
        let (s, c) = self.rotation_deg.to_radians().sin_cos();
        [self.origin[0] + c * e[0] - s * e[1], self.origin[1] + s * e[0] + c * e[1]]
    }

    /// The icon's centre in the diagram.
    pub fn centre(&self) -> [f64; 2] {
        self.transform([0.0, 0.0])
    }

    /// Half the icon's width and height in the diagram (after rotation).
    pub fn half_size(&self) -> [f64; 2] {
        let w = (self.extent[1][0] - self.extent[0][0]).abs() / 2.0;
        let h = (self.extent[1][1] - self.extent[0][1]).abs() / 2.0;
        if (self.rotation_deg.rem_euclid(180.0) - 90.0).abs() < 1.0 {
            [h, w]
        } else {
            [w, h]
        }
    }

    /// Whether the icon is mirrored (an extent reversed in exactly one direction).
    pub fn is_flipped(&self) -> bool {
        (self.extent[1][0] < self.extent[0][0]) != (self.extent[1][1] < self.extent[0][1])
    }

    /// The placement rotated by a further 90° counter-clockwise (rotation kept in [0, 360)).
    pub fn rotated(mut self) -> Self {
        self.rotation_deg = (self.rotation_deg + 90.0).rem_euclid(360.0);
        self
    }

    /// The placement mirrored left–right on screen (the extent reversed along the icon's
    /// horizontal axis, or its vertical one when the icon stands rotated by 90°).
    pub fn flipped(mut self) -> Self {
        let upright = (self.rotation_deg.rem_euclid(180.0) - 90.0).abs() >= 1.0;
        let axis = usize::from(!upright);
        let [a, b] = self.extent;
        self.extent[0][axis] = b[axis];
        self.extent[1][axis] = a[axis];
        self
    }
}

fn pair(p: [f64; 2]) -> Expr {
    Expr::Array(vec![Expr::number(p[0]), Expr::number(p[1])])
}

/// The nested modification `name(…)` of `m`, added if missing.
fn child<'m>(m: &'m mut Modification, name: &str) -> &'m mut Modification {
    let k = match m.args.iter().position(|a| a.name.0.len() == 1 && a.name.0[0] == name) {
        Some(k) => k,
        None => {
            m.args.push(Arg::nested(name, vec![]));
            m.args.len() - 1
        }
    };
    m.args[k].modification.get_or_insert_with(Modification::default)
}

/// Sets `name = value` in `m` (replacing its value, or appending it).
fn set(m: &mut Modification, name: &str, value: Expr) {
    match m.args.iter_mut().find(|a| a.name.0.len() == 1 && a.name.0[0] == name) {
        Some(a) => a.value = Some(value),
        None => m.args.push(Arg::value(name, value)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: [f64; 2], b: [f64; 2]) -> bool {
        (a[0] - b[0]).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9
    }

    #[test]
    fn omedit_rotated_source_puts_p_on_top() {
        // OMEdit's StepVoltage at origin {-60, 10}, rotation = -90: p (icon −100, 0) is drawn
        // 10 above the origin, n 10 below (the file's connect lines start there)
        let p = Placement {
            origin: [-60.0, 10.0],
            extent: [[-10.0, -10.0], [10.0, 10.0]],
            rotation_deg: -90.0,
        };
        assert!(close(p.transform([-100.0, 0.0]), [-60.0, 20.0]));
        assert!(close(p.transform([100.0, 0.0]), [-60.0, 0.0]));
    }

    #[test]
    fn a_flip_mirrors_the_ports_and_two_flips_restore() {
        let p = Placement::at([5.0, 5.0]);
        let f = p.flipped();
        assert!(f.is_flipped());
        assert!(close(f.transform([-100.0, 0.0]), [15.0, 5.0]));
        assert_eq!(f.flipped(), p);
        let r = p.rotated();
        assert_eq!(r.rotation_deg, 90.0);
        assert!(close(r.transform([100.0, 0.0]), [5.0, 15.0]));
        // mirrored left–right while standing: the ports on the vertical axis stay where they
        // are, a point off the axis changes sides
        let rf = r.flipped();
        assert!(close(rf.transform([100.0, 0.0]), [5.0, 15.0]));
        assert!(close(r.transform([0.0, 100.0]), [-5.0, 5.0]));
        assert!(close(rf.transform([0.0, 100.0]), [15.0, 5.0]));
    }

    #[test]
    fn writing_keeps_the_other_arguments() {
        let file = crate::modelica::parse(
            "model M\n  Real x annotation(Placement(visible = true, transformation(origin = {1, 2}, extent = {{-10, -10}, {10, 10}}), iconTransformation(origin = {0, 0})), Dialog(group = \"g\"));\nend M;\n",
        )
        .expect("parses");
        let m = file.find_class("M").expect("M");
        let c = m.component("x").expect("x");
        let mut ann = c.annotation().cloned();
        let p = Placement::from_annotation(ann.as_ref()).expect("placement");
        assert_eq!(p.origin, [1.0, 2.0]);
        Placement::at([30.0, -40.0]).write(&mut ann);
        let text = crate::modelica::print_modification(ann.as_ref().expect("annotation"));
        assert!(text.contains("visible = true"), "{text}");
        assert!(text.contains("iconTransformation"), "{text}");
        assert!(text.contains("Dialog(group = \"g\")"), "{text}");
        assert!(text.contains("origin = {30, -40}"), "{text}");
        assert_eq!(Placement::from_annotation(ann.as_ref()).expect("again").origin, [30.0, -40.0]);
    }
}
