//! The edits of the diagram, each a change of the syntax tree that the file keeps: add,
//! remove, move, rotate, flip, rename, duplicate, connect, disconnect, set a parameter, set
//! the experiment, make a subsystem. An edit either applies whole or returns an
//! [`EditError`] naming what is wrong and leaves the document as it was.

use super::document::{orthogonal_route, Document, EditError, Kind, Placed};
use super::placement::Placement;
use crate::elements::{Domain, PortKind};
use crate::modelica::ast::*;
use crate::modelica::msl::{self, MslClass};
use crate::modelica::{self, is_identifier};
use std::collections::BTreeSet;

/// How close [diagram units] a point must be to a port to pick it.
pub const PORT_PICK_RADIUS: f64 = 4.0;

/// Diagram units an added copy is offset by from its original.
const DUPLICATE_OFFSET: [f64; 2] = [20.0, -20.0];

impl ClassDef {
    /// The elements of its first public section (created if it has none).
    fn public_elements_mut(&mut self) -> &mut Vec<Element> {
        if !matches!(self.body, ClassBody::Long(_)) {
            self.body = ClassBody::Long(Vec::new());
        }
        let ClassBody::Long(sections) = &mut self.body else {
            unreachable!("just made long")
        };
        let k = match sections.iter().position(|s| matches!(s, Section::Public(_))) {
            Some(k) => k,
            None => {
                sections.insert(0, Section::Public(Vec::new()));
                0
            }
        };
        match &mut sections[k] {
            Section::Public(els) => els,
            _ => unreachable!("a public section"),
        }
    }

    /// The equations of its last (non-initial) equation section (created if it has none).
    fn equations_mut(&mut self) -> &mut Vec<Equation> {
        if !matches!(self.body, ClassBody::Long(_)) {
            self.body = ClassBody::Long(Vec::new());
        }
        let ClassBody::Long(sections) = &mut self.body else {
            unreachable!("just made long")
        };
        let k = match sections
            .iter()
            .rposition(|s| matches!(s, Section::Equations { initial: false, .. }))
        {
            Some(k) => k,
            None => {
                sections.push(Section::Equations {
                    initial: false,
                    equations: Vec::new(),
                });
                sections.len() - 1
            }
        };
        match &mut sections[k] {
            Section::Equations { equations, .. } => equations,
            _ => unreachable!("an equation section"),
        }
    }

    /// Every declaration of a component, mutable.
    fn decls_mut(&mut self) -> impl Iterator<Item = &mut ComponentDecl> {
        let sections: &mut [Section] = match &mut self.body {
            ClassBody::Long(s) => s,
            _ => &mut [],
        };
        sections
            .iter_mut()
            .flat_map(|s| match s {
                Section::Public(els) | Section::Protected(els) => els.as_mut_slice(),
                _ => &mut [],
            })
            .filter_map(|e| match e {
                Element::Component(c) => Some(c.components.iter_mut()),
                _ => None,
            })
            .flatten()
    }

    /// The connect equations in [`ClassDef::connections`]' order, mutable.
    fn connects_mut(&mut self) -> impl Iterator<Item = &mut Equation> {
        let sections: &mut [Section] = match &mut self.body {
            ClassBody::Long(s) => s,
            _ => &mut [],
        };
        sections
            .iter_mut()
            .flat_map(|s| match s {
                Section::Equations { initial: false, equations } => equations.as_mut_slice(),
                _ => &mut [],
            })
            .filter(|e| matches!(e.kind, EquationKind::Connect(..)))
    }

    /// Removes the declarations of `names` (and clauses left empty).
    fn remove_decls(&mut self, names: &BTreeSet<String>) -> Vec<(ComponentClause, ComponentDecl)> {
        let mut removed = Vec::new();
        if let ClassBody::Long(sections) = &mut self.body {
            for s in sections.iter_mut() {
                if let Section::Public(els) | Section::Protected(els) = s {
                    for e in els.iter_mut() {
                        if let Element::Component(c) = e {
                            let (gone, kept): (Vec<_>, Vec<_>) =
                                std::mem::take(&mut c.components).into_iter().partition(|d| names.contains(&d.name));
                            c.components = kept;
                            for d in gone {
                                let mut clause = c.clone();
                                clause.components.clear();
                                removed.push((clause, d));
                            }
                        }
                    }
                    els.retain(|e| !matches!(e, Element::Component(c) if c.components.is_empty()));
                }
            }
        }
        removed
    }
}

/// The first name of a connector reference (`resistor` of `resistor.p`).
fn head(r: &ComponentRef) -> &str {
    r.0.first().map_or("", |p| p.name.as_str())
}

/// `Resistor` → `resistor`, `RotationalEMF` → `rotationalEMF` (OMEdit's naming).
fn lower_camel(class: &str) -> String {
    let mut chars = class.chars();
    match chars.next() {
        Some(f) => f.to_ascii_lowercase().to_string() + chars.as_str(),
        None => "component".into(),
    }
}

fn number_text(v: f64) -> String {
    modelica::print_expr(&Expr::number(v))
}

impl Document {
    /// The instances of the edited model in the file's other models: (model path, instance
    /// name). A subsystem's inside edited by name must keep them right.
    fn instances_of_edited(&self) -> Vec<(String, String)> {
        let mut out = Vec::new();
        for (path, def) in self.file.all_classes() {
            if def.kind != ClassKind::Model || path == self.class {
                continue;
            }
            for c in def.components() {
                if let Some(crate::modelica::Resolved::Local(p, _)) =
                    crate::modelica::resolve_type(&self.file, &path, &c.type_path().to_string())
                {
                    if p == self.class {
                        out.push((path.clone(), c.name().to_string()));
                    }
                }
            }
        }
        out
    }

    /// In every model that uses the edited one, renames (`Some(new)`) or forgets (`None`) its
    /// element `old`: the connections to `instance.old` and the modifiers `instance(old(…))`.
    fn follow_in_parents(&mut self, old: &str, new: Option<&str>) {
        for (model, inst) in self.instances_of_edited() {
            let Some(def) = self.file.find_class_mut(&model) else { continue };
            let hits = |r: &ComponentRef| r.0.len() >= 2 && r.0[0].name == inst && r.0[1].name == old;
            if let ClassBody::Long(sections) = &mut def.body {
                for sec in sections.iter_mut() {
                    if let Section::Equations { equations, .. } = sec {
                        match new {
                            Some(n) => {
                                for e in equations.iter_mut() {
                                    if let EquationKind::Connect(a, b) = &mut e.kind {
                                        for r in [a, b] {
                                            if hits(r) {
                                                r.0[1].name = n.to_string();
                                            }
                                        }
                                    }
                                }
                            }
                            None => equations.retain(|e| !matches!(&e.kind, EquationKind::Connect(a, b) if hits(a) || hits(b))),
                        }
                    }
                }
            }
            for decl in def.decls_mut().filter(|d| d.name == inst) {
                if let Some(m) = &mut decl.modification {
                    match new {
                        Some(n) => {
                            for a in m.args.iter_mut().filter(|a| a.name.0.first().is_some_and(|f| f == old)) {
                                a.name.0[0] = n.to_string();
                            }
                        }
                        None => m.args.retain(|a| a.name.0.first().is_none_or(|f| f != old)),
                    }
                }
            }
        }
    }

    /// A name for a new component of class `class`: its short name in lower camel case,
    /// numbered from 1 when taken (`resistor`, `resistor1`, …).
    fn fresh_name(&self, base: &str) -> String {
        let taken: BTreeSet<String> = self.def().components().iter().map(|c| c.name().to_string()).collect();
        let base = if is_identifier(base) {
            base.to_string()
        } else {
            modelica::identifier(base)
        };
        if !taken.contains(&base) {
            return base;
        }
        (1..).map(|k| format!("{base}{k}")).find(|n| !taken.contains(n)).unwrap_or(base)
    }

    fn insert_component(&mut self, type_path: &str, name: &str, modification: Option<Modification>, placement: Placement) {
        let mut annotation = None;
        placement.write(&mut annotation);
        let clause = ComponentClause {
            pos: Pos::default(),
            element_prefixes: ElementPrefixes::default(),
            flow: FlowPrefix::None,
            variability: Variability::Continuous,
            causality: Causality::None,
            type_path: Path::new(type_path),
            dims: vec![],
            components: vec![ComponentDecl {
                pos: Pos::default(),
                name: name.to_string(),
                dims: vec![],
                modification,
                binding: None,
                condition: None,
                description: None,
                annotation,
            }],
        };
        let els = self.def_mut().public_elements_mut();
        // after the last component clause, before nested classes that follow it
        let k = els
            .iter()
            .rposition(|e| matches!(e, Element::Component(_)))
            .map_or(els.len(), |k| k + 1);
        els.insert(k, Element::Component(clause));
    }

    /// Places a new instance of table class `class` centred at `at`; returns its name. Its
    /// required parameters (no MSL default) get measbot's data-sheet value; a `Measbot.…`
    /// class gets its definition added to the file's `Measbot` package, so that the file
    /// loads in another tool as it is.
    pub fn add(&mut self, class: &'static MslClass, at: [f64; 2]) -> String {
        let name = self.fresh_name(&lower_camel(class.short_name()));
        let args: Vec<Arg> = class
            .params
            .iter()
            .filter(|p| p.default.is_none())
            .filter_map(|p| {
                super::datasheet::suggestions(class, p.name)
                    .first()
                    .map(|s| Arg::value(p.name, Expr::number(s.value)))
            })
            .collect();
        let modification = (!args.is_empty()).then_some(Modification { args });
        self.insert_component(class.path, &name, modification, Placement::at(at));
        if class.is_measbot() {
            self.ensure_measbot_class(class);
        }
        name
    }

    /// Where a part placed by a click goes: the free spot nearest `near` (the view's centre) on a
    /// grid of [`FREE_SPOT_PITCH`], whose 20 × 20 body keeps [`FREE_SPOT_GAP`] clear of every
    /// component's body (room for the lines between and the name above), so that parts placed
    /// one after another fill the space around the centre in rows instead of one long row.
    /// At equal distance the spot to the right, then the one below, is taken first.
    pub fn free_spot(&self, near: [f64; 2]) -> [f64; 2] {
        let bodies: Vec<([f64; 2], [f64; 2])> = self
            .components()
            .iter()
            .map(|c| (c.placement.centre(), c.placement.half_size()))
            .collect();
        let half = Placement::at([0.0, 0.0]).half_size();
        let [pitch_x, pitch_y] = FREE_SPOT_PITCH;
        let [gap_x, gap_y] = FREE_SPOT_GAP;
        let free = |at: [f64; 2]| {
            bodies
                .iter()
                .all(|(c, h)| (at[0] - c[0]).abs() >= half[0] + h[0] + gap_x || (at[1] - c[1]).abs() >= half[1] + h[1] + gap_y)
        };
        let origin = [(near[0] / 10.0).round() * 10.0, (near[1] / 10.0).round() * 10.0];
        // rings of grid spots around the centre, nearest first, until one is free
        let reach = bodies.len() as i64 + 1;
        let mut spots: Vec<(i64, i64)> = (-reach..=reach).flat_map(|i| (-reach..=reach).map(move |j| (i, j))).collect();
        let distance = |(i, j): (i64, i64)| ((i as f64) * pitch_x).hypot((j as f64) * pitch_y);
        spots.sort_by(|a, b| distance(*a).total_cmp(&distance(*b)).then(b.0.cmp(&a.0)).then(a.1.cmp(&b.1)));
        spots
            .into_iter()
            .map(|(i, j)| [origin[0] + i as f64 * pitch_x, origin[1] + j as f64 * pitch_y])
            .find(|at| free(*at))
            .unwrap_or(origin)
    }

    /// Places a new instance of model `model` of the file (a subsystem made earlier).
    pub fn add_instance(&mut self, model: &str, at: [f64; 2]) -> Result<String, EditError> {
        if model == self.class || self.file.find_class(model).is_none_or(|c| c.kind != ClassKind::Model) {
            return Err(EditError::new(model, "not a model of the file that can be placed here"));
        }
        let short = model.rsplit('.').next().unwrap_or(model);
        let name = self.fresh_name(&lower_camel(short));
        self.insert_component(model, &name, None, Placement::at(at));
        Ok(name)
    }

    /// Adds the definition of measbot class `class` to the file's `Measbot` package (the
    /// package itself if the file has none).
    fn ensure_measbot_class(&mut self, class: &MslClass) {
        if self.file.find_class(class.path).is_some() {
            return;
        }
        let Ok(lib) = modelica::parse(msl::MEASBOT_PACKAGE) else { return };
        let Some(def) = lib.find_class(class.path).cloned() else { return };
        match self.file.classes.iter_mut().find(|c| c.name == "Measbot") {
            Some(pkg) => {
                let els = pkg.public_elements_mut();
                els.insert(0, Element::Class(def));
            }
            None => {
                let mut pkg = lib.classes.into_iter().next().unwrap_or_else(|| def.clone());
                pkg.body = ClassBody::Long(vec![Section::Public(vec![Element::Class(def)])]);
                // first, so that the user's model stays the file's last
                self.file.classes.insert(0, pkg);
            }
        }
    }

    /// Removes components `names` and every connection to them (in a subsystem also the
    /// parents' connections to them and modifiers of them).
    pub fn remove(&mut self, names: &[String]) {
        for n in names {
            self.follow_in_parents(n, None);
        }
        let set: BTreeSet<String> = names.iter().cloned().collect();
        let def = self.def_mut();
        def.remove_decls(&set);
        if let ClassBody::Long(sections) = &mut def.body {
            for s in sections.iter_mut() {
                if let Section::Equations { equations, .. } = s {
                    equations.retain(|e| match &e.kind {
                        EquationKind::Connect(a, b) => !set.contains(head(a)) && !set.contains(head(b)),
                        _ => true,
                    });
                }
            }
        }
    }

    /// Sets the placement of component `name` and re-routes its connections.
    pub fn set_placement(&mut self, name: &str, placement: Placement) -> Result<(), EditError> {
        let decl = self
            .def_mut()
            .decls_mut()
            .find(|d| d.name == name)
            .ok_or_else(|| EditError::new(name, "no such component"))?;
        placement.write(&mut decl.annotation);
        self.reroute(&[name.to_string()]);
        Ok(())
    }

    fn map_placement(&mut self, name: &str, f: impl Fn(Placement) -> Placement) -> Result<(), EditError> {
        let c = self.component(name).ok_or_else(|| EditError::new(name, "no such component"))?;
        self.set_placement(name, f(c.placement))
    }

    /// Moves components `names` by `delta` (diagram units).
    pub fn move_by(&mut self, names: &[String], delta: [f64; 2]) -> Result<(), EditError> {
        for n in names {
            self.map_placement(n, |mut p| {
                p.origin = [p.origin[0] + delta[0], p.origin[1] + delta[1]];
                p
            })?;
        }
        Ok(())
    }

    /// Rotates component `name` by 90° counter-clockwise.
    pub fn rotate(&mut self, name: &str) -> Result<(), EditError> {
        self.map_placement(name, Placement::rotated)
    }

    /// Mirrors component `name` left–right.
    pub fn flip(&mut self, name: &str) -> Result<(), EditError> {
        self.map_placement(name, Placement::flipped)
    }

    /// Re-routes every connection of components `names` between their ports' new positions.
    fn reroute(&mut self, names: &[String]) {
        let wires = self.wires();
        let comps = self.components();
        let at = |r: &str| -> Option<[f64; 2]> {
            let (c, p) = match comps.iter().find(|c| c.name == r) {
                Some(c) => (c, ""),
                None => {
                    let (c, p) = r.rsplit_once('.')?;
                    (comps.iter().find(|k| k.name == c)?, p)
                }
            };
            c.port(p).map(|p| p.position)
        };
        let touched = |r: &str| {
            names
                .iter()
                .any(|n| r == n || r.strip_prefix(n.as_str()).is_some_and(|rest| rest.starts_with('.')))
        };
        let routes: Vec<Option<Vec<[f64; 2]>>> = wires
            .iter()
            .map(|w| {
                if touched(&w.a) || touched(&w.b) {
                    Some(self.route_points(at(&w.a)?, at(&w.b)?))
                } else {
                    None
                }
            })
            .collect();
        for (eq, route) in self.def_mut().connects_mut().zip(routes) {
            if let Some(points) = route {
                set_line(eq, &points);
            }
        }
    }

    /// Sets the points of connection `index`'s line (its first and last points stay on the
    /// ports).
    pub fn set_wire_points(&mut self, index: usize, points: Vec<[f64; 2]>) -> Result<(), EditError> {
        if points.len() < 2 || points.iter().flatten().any(|v| !v.is_finite()) {
            return Err(EditError::new(
                format!("connection {index}"),
                "a line needs at least two finite points",
            ));
        }
        let eq = self
            .def_mut()
            .connects_mut()
            .nth(index)
            .ok_or_else(|| EditError::new(format!("connection {index}"), "no such connection"))?;
        set_line(eq, &points);
        Ok(())
    }

    /// Renames component `old` to `new` (a valid Modelica identifier not taken in the model);
    /// its connections follow, in the models that use this one too (`motor.flange`,
    /// `motor(resistor(R = 2))`).
    pub fn rename(&mut self, old: &str, new: &str) -> Result<(), EditError> {
        if old == new {
            return Ok(());
        }
        if !is_identifier(new) {
            return Err(EditError::new(
                new,
                "not a Modelica identifier: a letter or _, then letters, digits or _, and not a reserved word",
            ));
        }
        let def = self.def();
        if def.component(new).is_some() {
            return Err(EditError::new(new, "the model already has a component or parameter of that name"));
        }
        if def.component(old).is_none() {
            return Err(EditError::new(old, "no such component"));
        }
        let d = self.def_mut();
        for decl in d.decls_mut().filter(|x| x.name == old) {
            decl.name = new.to_string();
        }
        for eq in d.connects_mut() {
            if let EquationKind::Connect(a, b) = &mut eq.kind {
                for r in [a, b] {
                    if let Some(first) = r.0.first_mut().filter(|p| p.name == old) {
                        first.name = new.to_string();
                    }
                }
            }
        }
        self.follow_in_parents(old, Some(new));
        Ok(())
    }

    /// Copies components `names` (with the connections among them), offset down-right;
    /// returns the copies' names in the same order.
    pub fn duplicate(&mut self, names: &[String]) -> Vec<String> {
        let mut map: Vec<(String, String)> = Vec::new();
        for n in names {
            let Some(c) = self.def().component(n) else { continue };
            let (clause, decl) = (c.clause.clone(), c.decl.clone());
            let placement = Placement::from_annotation(decl.annotation.as_ref()).unwrap_or_default();
            let new = self.fresh_name(n.trim_end_matches(|c: char| c.is_ascii_digit()));
            let mut copy = decl;
            copy.name = new.clone();
            let mut p = placement;
            p.origin = [p.origin[0] + DUPLICATE_OFFSET[0], p.origin[1] + DUPLICATE_OFFSET[1]];
            p.write(&mut copy.annotation);
            let els = self.def_mut().public_elements_mut();
            let k = els
                .iter()
                .rposition(|e| matches!(e, Element::Component(_)))
                .map_or(els.len(), |k| k + 1);
            let mut clause = clause;
            clause.components = vec![copy];
            els.insert(k, Element::Component(clause));
            map.push((n.clone(), new));
        }
        let rename = |r: &ComponentRef| -> Option<ComponentRef> {
            let (_, new) = map.iter().find(|(o, _)| o == head(r))?;
            let mut r = r.clone();
            r.0[0].name = new.clone();
            Some(r)
        };
        let copies: Vec<(ComponentRef, ComponentRef)> = self
            .def()
            .connections()
            .iter()
            .filter_map(|k| Some((rename(k.a)?, rename(k.b)?)))
            .collect();
        for (a, b) in copies {
            self.def_mut().equations_mut().push(Equation {
                pos: Pos::default(),
                kind: EquationKind::Connect(a, b),
                description: None,
                annotation: None,
            });
        }
        let new: Vec<String> = map.into_iter().map(|(_, n)| n).collect();
        self.reroute(&new);
        new
    }

    /// Finds port `r` (`resistor.p`, or a connector's name) of the diagram.
    fn find_port(comps: &[Placed], r: &str) -> Result<(PortKind, [f64; 2]), EditError> {
        if let Some(c) = comps.iter().find(|c| c.name == r) {
            return c.port("").map(|p| (p.kind, p.position)).ok_or_else(|| {
                EditError::new(
                    r,
                    format!(
                        "a {} has ports: name one, e.g. {}",
                        c.class_name(),
                        c.ports.first().map_or(String::new(), |p| c.port_ref(&p.name))
                    ),
                )
            });
        }
        let (c, p) = r
            .rsplit_once('.')
            .ok_or_else(|| EditError::new(r, "no such component or connector"))?;
        let comp = comps
            .iter()
            .find(|k| k.name == c)
            .ok_or_else(|| EditError::new(r, format!("no component '{c}'")))?;
        let port = comp.port(p).ok_or_else(|| {
            let names: Vec<String> = comp.ports.iter().map(|x| x.name.clone()).collect();
            EditError::new(
                r,
                format!("{} has no port '{p}' (its ports: {})", comp.class_name(), names.join(", ")),
            )
        })?;
        Ok((port.kind, port.position))
    }

    /// Connects port `a` to port `b` (`resistor.n`, `inductor.p`); returns the connection's
    /// index. Refused, naming both ports: ports of different domains (an electrical pin to a
    /// flange, rotational to translational), a port to itself, two ports already connected.
    pub fn connect(&mut self, a: &str, b: &str) -> Result<usize, EditError> {
        let comps = self.components();
        let (ka, pa) = Self::find_port(&comps, a)?;
        let (kb, pb) = Self::find_port(&comps, b)?;
        let pair = format!("connect({a}, {b})");
        if a == b {
            return Err(EditError::new(pair, "a port cannot be connected to itself"));
        }
        if let (PortKind::Signal(da), PortKind::Signal(db)) = (ka, kb) {
            use crate::elements::SignalDirection::{Input, Output};
            match (da, db) {
                (Output, Output) => {
                    return Err(EditError::new(
                        pair,
                        format!("{a} and {b} are both outputs: a signal line runs from one output to inputs"),
                    ))
                }
                (Input, Input) => {
                    return Err(EditError::new(
                        pair,
                        format!("{a} and {b} are both inputs: connect each input to an output (a block's y or a sensor)"),
                    ))
                }
                _ => {}
            }
            let input = if da == Input { a } else { b };
            if self.wires().iter().any(|w| w.a == input || w.b == input) {
                return Err(EditError::new(
                    pair,
                    format!("{input} is connected already: an input takes exactly one line (delete its line first)"),
                ));
            }
        } else if ka != kb {
            return Err(EditError::new(
                pair,
                format!(
                    "{a} is a{} {} and {b} a{} {}: only ports of the same domain connect",
                    article(ka),
                    ka.describe(),
                    article(kb),
                    kb.describe()
                ),
            ));
        }
        if self.wires().iter().any(|w| (w.a == a && w.b == b) || (w.a == b && w.b == a)) {
            return Err(EditError::new(pair, "these ports are already connected"));
        }
        let mut eq = Equation {
            pos: Pos::default(),
            kind: EquationKind::Connect(ComponentRef::new(a), ComponentRef::new(b)),
            description: None,
            annotation: None,
        };
        set_line(&mut eq, &self.route_points(pa, pb));
        // OMEdit's blue for electrical lines, dark blue for signals
        let color = match ka {
            PortKind::Pin => Some(255),
            PortKind::Signal(_) => Some(127),
            PortKind::Flange(_) => None,
        };
        if let Some(blue) = color {
            if let Some(Arg {
                modification: Some(line), ..
            }) = eq.annotation.as_mut().and_then(|m| m.args.first_mut())
            {
                line.args.push(Arg::value(
                    "color",
                    Expr::Array(vec![Expr::integer(0), Expr::integer(0), Expr::integer(blue)]),
                ));
            }
        }
        self.def_mut().equations_mut().push(eq);
        Ok(self.def().connections().len() - 1)
    }

    /// Removes connection `index`.
    pub fn disconnect(&mut self, index: usize) -> Result<(), EditError> {
        let target = self
            .def()
            .connections()
            .get(index)
            .map(|k| (k.a.clone(), k.b.clone()))
            .ok_or_else(|| EditError::new(format!("connection {index}"), "no such connection"))?;
        let def = self.def_mut();
        if let ClassBody::Long(sections) = &mut def.body {
            let mut k = 0usize;
            for s in sections.iter_mut() {
                if let Section::Equations { initial: false, equations } = s {
                    equations.retain(|e| {
                        if let EquationKind::Connect(a, b) = &e.kind {
                            let this = k;
                            k += 1;
                            !(this == index && (a, b) == (&target.0, &target.1))
                        } else {
                            true
                        }
                    });
                }
            }
        }
        Ok(())
    }

    /// Sets parameter `param` of component `comp` to `value`.
    pub fn set_param(&mut self, comp: &str, param: &str, value: f64) -> Result<(), EditError> {
        if !value.is_finite() {
            return Err(EditError::new(format!("{comp}.{param}"), "the value must be a finite number"));
        }
        self.set_param_expr(comp, param, Expr::number(value))
    }

    /// Sets parameter `param` of component `comp` to the expression `text` (`2*Rhalf`,
    /// `Modelica.Constants.pi/4`); refused when it does not parse or names no parameter.
    pub fn set_param_text(&mut self, comp: &str, param: &str, text: &str) -> Result<(), EditError> {
        let key = format!("{comp}.{param}");
        let expr = modelica::parse_expression(text)
            .map_err(|e| EditError::new(&key, format!("'{text}': expected {}, found {}", e.expected, e.found)))?;
        let env = self.def().parameter_values();
        let lookup = |n: &str| env.get(n).and_then(|v| v.as_ref().ok()).copied();
        modelica::eval_elements(&expr, &lookup).map_err(|e| EditError::new(&key, format!("'{text}': {e}")))?;
        let array = self
            .component(comp)
            .and_then(|c| match c.kind {
                Kind::Table(t) => t.param(param),
                Kind::Subsystem(_) => None,
            })
            .is_some_and(|p| p.array);
        if matches!(expr, Expr::Array(_)) && !array {
            return Err(EditError::new(&key, format!("'{text}': an array, but {param} takes one number")));
        }
        self.set_param_expr(comp, param, expr)
    }

    fn set_param_expr(&mut self, comp: &str, param: &str, expr: Expr) -> Result<(), EditError> {
        let key = format!("{comp}.{param}");
        let c = self.component(comp).ok_or_else(|| EditError::new(comp, "no such component"))?;
        if !c.params.iter().any(|p| p.name == param) {
            let names: Vec<&str> = c.params.iter().map(|p| p.name.as_str()).collect();
            return Err(EditError::new(
                key,
                format!(
                    "{} has no parameter '{param}' (its parameters: {})",
                    c.class_name(),
                    names.join(", ")
                ),
            ));
        }
        let decl = self
            .def_mut()
            .decls_mut()
            .find(|d| d.name == comp)
            .ok_or_else(|| EditError::new(comp, "no such component"))?;
        let m = decl.modification.get_or_insert_with(Modification::default);
        match m.args.iter_mut().find(|a| a.name.0.len() == 1 && a.name.0[0] == param) {
            Some(a) => a.value = Some(expr),
            None => m.args.push(Arg::value(param, expr)),
        }
        Ok(())
    }

    /// Removes the modifier of parameter `param` of `comp` (its default applies again).
    pub fn reset_param(&mut self, comp: &str, param: &str) {
        if let Some(decl) = self.def_mut().decls_mut().find(|d| d.name == comp) {
            if let Some(m) = &mut decl.modification {
                m.args.retain(|a| !(a.name.0.len() == 1 && a.name.0[0] == param));
                if m.args.is_empty() {
                    decl.modification = None;
                }
            }
        }
    }

    /// The experiment (stop time, output interval) [s] of the model's `experiment`
    /// annotation; the new-model defaults where it says nothing.
    pub fn experiment(&self) -> (f64, f64) {
        let e = self.def().experiment().ok().flatten().unwrap_or_default();
        (e.stop_time.unwrap_or(0.5), e.interval.unwrap_or(5e-4))
    }

    /// Sets the experiment's stop time and interval [s] (see [`check_experiment`]).
    pub fn set_experiment(&mut self, stop_s: f64, interval_s: f64) -> Result<(), EditError> {
        check_experiment(stop_s, interval_s)?;
        let def = self.def_mut();
        let ann = def.annotation.get_or_insert_with(Modification::default);
        let k = match ann.args.iter().position(|a| a.name.to_string() == "experiment") {
            Some(k) => k,
            None => {
                ann.args.push(Arg::nested("experiment", vec![]));
                ann.args.len() - 1
            }
        };
        let m = ann.args[k].modification.get_or_insert_with(Modification::default);
        for (n, v) in [("StopTime", stop_s), ("Interval", interval_s)] {
            match m.args.iter_mut().find(|a| a.name.to_string() == n) {
                Some(a) => a.value = Some(Expr::number(v)),
                None => m.args.push(Arg::value(n, Expr::number(v))),
            }
        }
        Ok(())
    }

    /// The port nearest to `point` within [`PORT_PICK_RADIUS`]: (component, port).
    pub fn port_at(&self, point: [f64; 2]) -> Option<(String, String)> {
        self.port_near(point, PORT_PICK_RADIUS)
    }

    /// The port nearest to `point` within `radius` [diagram units]: (component, port).
    pub fn port_near(&self, point: [f64; 2], radius: f64) -> Option<(String, String)> {
        let mut best: Option<(f64, String, String)> = None;
        for c in self.components() {
            for p in &c.ports {
                let d = (p.position[0] - point[0]).hypot(p.position[1] - point[1]);
                if d <= radius && best.as_ref().is_none_or(|b| d < b.0) {
                    best = Some((d, c.name.clone(), p.name.clone()));
                }
            }
        }
        best.map(|(_, c, p)| (c, p))
    }

    /// The ports of components `names` a subsystem made of them would expose by default:
    /// those connected to a component outside, in the order of the connections. A reference
    /// inside (a `Ground`, a `Fixed`) is not a boundary: its node's other inside port stands
    /// for it (the motor's `rotationalEMF.n`, not `ground.p`), and where it has none the
    /// reference is kept on both sides (see [`Document::make_subsystem`]).
    pub fn boundary_ports(&self, names: &[String]) -> Vec<String> {
        let comps = self.components();
        let names = &self.members(names, &comps);
        let inside = |r: &str| {
            names
                .iter()
                .any(|n| r == n || r.strip_prefix(n.as_str()).is_some_and(|x| x.starts_with('.')))
        };
        let wires = self.wires();
        let mut sets = ConnectionSets::default();
        for w in &wires {
            sets.join(&w.a, &w.b);
        }
        let mut out: Vec<String> = Vec::new();
        for w in &wires {
            for (x, y) in [(&w.a, &w.b), (&w.b, &w.a)] {
                if !inside(x) || inside(y) {
                    continue;
                }
                let port = if is_reference_port(&comps, x) {
                    let stand_in = wires
                        .iter()
                        .flat_map(|v| [&v.a, &v.b])
                        .find(|p| inside(p) && !is_reference_port(&comps, p) && sets.same(p, x));
                    match stand_in {
                        Some(p) => p.clone(),
                        None => continue,
                    }
                } else {
                    x.clone()
                };
                if !out.contains(&port) {
                    out.push(port);
                }
            }
        }
        out
    }

    /// The components of `names` that move into a subsystem made of them: all but a reference
    /// (a `Ground`, a `Fixed`) connected only to outside nodes — it stays where it is the
    /// reference, rather than sit unconnected inside.
    fn members(&self, names: &[String], comps: &[Placed]) -> Vec<String> {
        let inside = |r: &str| {
            names
                .iter()
                .any(|n| r == n || r.strip_prefix(n.as_str()).is_some_and(|x| x.starts_with('.')))
        };
        let wires = self.wires();
        let mut sets = ConnectionSets::default();
        for w in &wires {
            sets.join(&w.a, &w.b);
        }
        let ends: Vec<&String> = wires.iter().flat_map(|w| [&w.a, &w.b]).collect();
        names
            .iter()
            .filter(|n| {
                let Some(c) = comps.iter().find(|c| &c.name == *n) else {
                    return true;
                };
                let refs: Vec<String> = c.ports.iter().map(|p| c.port_ref(&p.name)).collect();
                if !refs.iter().any(|r| is_reference_port(comps, r)) || !refs.iter().any(|r| ends.contains(&r)) {
                    return true;
                }
                // a reference stays outside when its node has no other port inside
                refs.iter()
                    .any(|r| ends.iter().any(|p| inside(p) && !is_reference_port(comps, p) && sets.same(p, r)))
            })
            .cloned()
            .collect()
    }

    /// Makes components `names` a subsystem: a new model `model` (an identifier, new in the
    /// file) next to the edited one holds them, the connections among them and one connector
    /// per port of `exposed` (`emf.flange`, …; connectors named after the port, or
    /// `component_port` where two would share a name); in their place an instance of it, to
    /// which the connections from outside now go. Parameters of the model that the moved
    /// modifiers use are declared in the subsystem and passed down (`motor(Rhalf = Rhalf)`).
    /// Each connector has the class of the port it stands for (`rotationalEMF.n` → a
    /// `NegativePin`, `fixed.flange` → a `Flange_b`, a block's input → a `RealInput`). A
    /// reference moved inside (a `Ground`, a `Fixed`) whose port is not exposed stays the
    /// reference of its node: an outside connection to it goes to the exposed port of the same
    /// node (connected to the reference inside), or, where the node has none, to a copy of the
    /// reference left outside. Returns the instance's name.
    pub fn make_subsystem(&mut self, names: &[String], model: &str, exposed: &[String]) -> Result<String, EditError> {
        if names.is_empty() {
            return Err(EditError::new("make subsystem", "select the components it should contain"));
        }
        if !is_identifier(model) || model.chars().next().is_some_and(|c| c.is_ascii_digit()) {
            return Err(EditError::new(model, "not a Modelica identifier for the new model"));
        }
        let package = self.class.rsplit_once('.').map(|(p, _)| p.to_string());
        let path = package.as_ref().map_or(model.to_string(), |p| format!("{p}.{model}"));
        if self.file.find_class(&path).is_some() {
            return Err(EditError::new(model, "the file already has a class of that name"));
        }
        if msl::lookup(&path).is_some() {
            return Err(EditError::new(
                model,
                "that is the name of a library class (its instances would be the library's)",
            ));
        }
        let comps = self.components();
        for n in names {
            match comps.iter().find(|c| &c.name == n) {
                None => return Err(EditError::new(n, "no such component")),
                Some(c)
                    if matches!(
                        c.kind,
                        Kind::Table(MslClass {
                            role: msl::ClassRole::Connector(_),
                            ..
                        })
                    ) =>
                {
                    return Err(EditError::new(n, "a connector of this model cannot move into a subsystem"))
                }
                Some(_) => {}
            }
        }
        let names = &self.members(names, &comps);
        if names.is_empty() {
            return Err(EditError::new(
                "make subsystem",
                "the selection holds only references of outside nodes (grounds, fixed flanges)",
            ));
        }
        let inside = |r: &str| {
            names
                .iter()
                .any(|n| r == n || r.strip_prefix(n.as_str()).is_some_and(|x| x.starts_with('.')))
        };
        for e in exposed {
            if !inside(e) {
                return Err(EditError::new(e, "not a port of the selected components"));
            }
            Self::find_port(&comps, e)?;
        }
        // connector names: the port's name, or component_port when two share it
        let port_name = |r: &str| r.rsplit('.').next().unwrap_or(r).to_string();
        let connector_names: Vec<String> = exposed
            .iter()
            .map(|e| {
                let short = port_name(e);
                if exposed.iter().filter(|x| port_name(x) == short).count() > 1 || !is_identifier(&short) {
                    modelica::identifier(e)
                } else {
                    short
                }
            })
            .collect();
        let instance = self.fresh_name(&lower_camel(model));
        let set: BTreeSet<String> = names.iter().cloned().collect();
        // the moved components' classes by their full paths: the new model is a sibling, where
        // the edited model's imports and nested classes are not seen
        let full_type: std::collections::BTreeMap<String, String> = self
            .def()
            .components()
            .iter()
            .filter(|c| set.contains(c.name()))
            .filter_map(|c| {
                let path = match crate::modelica::resolve_type(&self.file, &self.class, &c.type_path().to_string())? {
                    crate::modelica::Resolved::Table(t) => t.path.to_string(),
                    crate::modelica::Resolved::Local(p, _) => p,
                    crate::modelica::Resolved::Scalar => return None,
                };
                Some((c.name().to_string(), path))
            })
            .collect();
        // the parent's parameters the moved modifiers use
        let moved_decls = self.def_mut().remove_decls(&set);
        let params: Vec<String> = self.def().parameters().iter().map(|p| p.name().to_string()).collect();
        let mut used: BTreeSet<String> = BTreeSet::new();
        for (_, d) in &moved_decls {
            if let Some(m) = &d.modification {
                collect_refs(m, &mut |n| {
                    if params.iter().any(|p| p == n) {
                        used.insert(n.to_string());
                    }
                });
            }
        }
        let parent_values = self.def().parameter_values();
        // split the connections
        let mut internal = Vec::new();
        let mut rewired = Vec::new();
        // the connection sets of the whole model, of the inside and of the outside
        let mut all_sets = ConnectionSets::default();
        let mut inner_sets = ConnectionSets::default();
        let mut outer_sets = ConnectionSets::default();
        if let ClassBody::Long(sections) = &mut self.def_mut().body {
            for s in sections.iter_mut() {
                if let Section::Equations { initial: false, equations } = s {
                    let mut kept = Vec::new();
                    for e in std::mem::take(equations) {
                        match &e.kind {
                            EquationKind::Connect(a, b) => {
                                let (a, b) = (a.to_string(), b.to_string());
                                all_sets.join(&a, &b);
                                let (ia, ib) = (inside(&a), inside(&b));
                                if ia && ib {
                                    inner_sets.join(&a, &b);
                                    internal.push(e);
                                } else if ia || ib {
                                    rewired.push(e);
                                } else {
                                    outer_sets.join(&a, &b);
                                    kept.push(e);
                                }
                            }
                            _ => kept.push(e),
                        }
                    }
                    *equations = kept;
                }
            }
        }
        // a reference inside whose port is not exposed stays its node's reference on both sides
        for e in &rewired {
            if let EquationKind::Connect(a, b) = &e.kind {
                let (a, b) = (a.to_string(), b.to_string());
                if exposed.contains(&a) || exposed.contains(&b) {
                    outer_sets.join(&a, &b);
                }
            }
        }
        let mut kept_outside: Vec<String> = Vec::new();
        let mut references_rewired = Vec::new();
        for mut e in rewired {
            let EquationKind::Connect(a, b) = &mut e.kind else {
                references_rewired.push(e);
                continue;
            };
            let (ra, rb) = (a.to_string(), b.to_string());
            let (reference, outer, reference_is_a) = if inside(&ra) { (ra, rb, true) } else { (rb, ra, false) };
            if exposed.contains(&reference) || !is_reference_port(&comps, &reference) {
                references_rewired.push(e);
                continue;
            }
            let stand_in = exposed
                .iter()
                .find(|x| !is_reference_port(&comps, x) && all_sets.same(x, &reference))
                .cloned();
            let Some(stand_in) = stand_in else {
                // no exposed port on its node: the outside keeps a reference of its own
                let component = reference.split('.').next().unwrap_or(&reference).to_string();
                if !kept_outside.contains(&component) {
                    kept_outside.push(component);
                }
                references_rewired.push(e);
                continue;
            };
            if !inner_sets.same(&stand_in, &reference) {
                inner_sets.join(&stand_in, &reference);
                let (_, from) = Self::find_port(&comps, &stand_in)?;
                let (_, to) = Self::find_port(&comps, &reference)?;
                let mut eq = Equation {
                    pos: Pos::default(),
                    kind: EquationKind::Connect(ComponentRef::new(&stand_in), ComponentRef::new(&reference)),
                    description: None,
                    annotation: None,
                };
                set_line(&mut eq, &orthogonal_route(from, to));
                internal.push(eq);
            }
            if outer_sets.same(&outer, &stand_in) {
                continue;
            }
            outer_sets.join(&outer, &stand_in);
            if reference_is_a {
                *a = ComponentRef::new(&stand_in);
            } else {
                *b = ComponentRef::new(&stand_in);
            }
            references_rewired.push(e);
        }
        let rewired = references_rewired;
        // the subsystem's layout: its components where they were, connectors beside them
        let placed: Vec<&Placed> = comps.iter().filter(|c| set.contains(&c.name)).collect();
        let min_x = placed.iter().map(|c| c.placement.centre()[0]).fold(f64::INFINITY, f64::min);
        let max_x = placed.iter().map(|c| c.placement.centre()[0]).fold(f64::NEG_INFINITY, f64::max);
        let cy = placed.iter().map(|c| c.placement.centre()[1]).sum::<f64>() / placed.len() as f64;
        let cx = (min_x + max_x) / 2.0;
        let mut elements: Vec<Element> = Vec::new();
        for p in &used {
            let value = parent_values.get(p).and_then(|v| v.as_ref().ok()).copied().unwrap_or(0.0);
            elements.push(Element::Component(ComponentClause {
                pos: Pos::default(),
                element_prefixes: ElementPrefixes::default(),
                flow: FlowPrefix::None,
                variability: Variability::Parameter,
                causality: Causality::None,
                type_path: Path::new("Real"),
                dims: vec![],
                components: vec![ComponentDecl {
                    pos: Pos::default(),
                    name: p.clone(),
                    dims: vec![],
                    modification: None,
                    binding: Some(Expr::number(value)),
                    condition: None,
                    description: None,
                    annotation: None,
                }],
            }));
        }
        for (clause, decl) in moved_decls.iter().filter(|(_, d)| kept_outside.contains(&d.name)) {
            let type_path = full_type.get(&decl.name).cloned().unwrap_or_else(|| clause.type_path.to_string());
            let at = placed
                .iter()
                .find(|c| c.name == decl.name)
                .map_or(Placement::at([cx, cy]), |c| c.placement);
            self.insert_component(&type_path, &decl.name, decl.modification.clone(), at);
        }
        for (clause, decl) in moved_decls {
            let mut clause = clause;
            if let Some(t) = full_type.get(&decl.name) {
                clause.type_path = Path::new(t);
            }
            clause.components = vec![decl];
            elements.push(Element::Component(clause));
        }
        let mut equations = internal;
        let mut k_left = 0;
        let mut k_right = 0;
        for (e, cname) in exposed.iter().zip(&connector_names) {
            let (kind, pos) = Self::find_port(&comps, e)?;
            let left = pos[0] <= cx;
            // the class of the port it stands for; by its side where that is not declared
            let declared = e
                .rsplit_once('.')
                .and_then(|(c, p)| comps.iter().find(|k| k.name == c).map(|k| (k, p)))
                .and_then(|(k, p)| self.port_connector_class(k, p));
            let class = declared.unwrap_or_else(|| connector_class(kind, left));
            let k = if left {
                k_left += 1;
                k_left
            } else {
                k_right += 1;
                k_right
            };
            let at = [if left { min_x - 30.0 } else { max_x + 30.0 }, cy + 20.0 - 20.0 * k as f64];
            let mut annotation = None;
            Placement::at(at).write(&mut annotation);
            elements.push(Element::Component(ComponentClause {
                pos: Pos::default(),
                element_prefixes: ElementPrefixes::default(),
                flow: FlowPrefix::None,
                variability: Variability::Continuous,
                causality: Causality::None,
                type_path: Path::new(class),
                dims: vec![],
                components: vec![ComponentDecl {
                    pos: Pos::default(),
                    name: cname.clone(),
                    dims: vec![],
                    modification: None,
                    binding: None,
                    condition: None,
                    description: None,
                    annotation,
                }],
            }));
            let mut eq = Equation {
                pos: Pos::default(),
                kind: EquationKind::Connect(ComponentRef::new(cname), ComponentRef::new(e)),
                description: None,
                annotation: None,
            };
            set_line(&mut eq, &orthogonal_route(at, pos));
            equations.push(eq);
        }
        let sub = ClassDef {
            pos: Pos::default(),
            element_prefixes: ElementPrefixes::default(),
            prefixes: ClassPrefixes::default(),
            kind: ClassKind::Model,
            name: model.to_string(),
            description: Some(StringLit::new("Subsystem made in the measbot workbench")),
            body: ClassBody::Long(vec![Section::Public(elements), Section::Equations { initial: false, equations }]),
            annotation: None,
        };
        // the new model goes just before the edited one (which stays the file's last model)
        let edited_name = self.class.rsplit('.').next().unwrap_or(&self.class).to_string();
        let siblings: &mut Vec<Element> = match &package {
            Some(p) => match self.file.find_class_mut(p) {
                Some(pkg) => pkg.public_elements_mut(),
                None => return Err(EditError::new(p.as_str(), "the edited model's package is missing")),
            },
            None => {
                let k = self.file.classes.iter().position(|c| c.name == edited_name).unwrap_or(0);
                self.file.classes.insert(k, sub);
                return self.finish_subsystem(model, &instance, [cx, cy], &used, rewired, exposed, &connector_names);
            }
        };
        let k = siblings
            .iter()
            .position(|e| matches!(e, Element::Class(c) if c.name == edited_name))
            .unwrap_or(siblings.len());
        siblings.insert(k, Element::Class(sub));
        self.finish_subsystem(model, &instance, [cx, cy], &used, rewired, exposed, &connector_names)
    }

    #[allow(clippy::too_many_arguments)] // the pieces make_subsystem computed
    fn finish_subsystem(
        &mut self,
        model: &str,
        instance: &str,
        at: [f64; 2],
        used: &BTreeSet<String>,
        rewired: Vec<Equation>,
        exposed: &[String],
        connector_names: &[String],
    ) -> Result<String, EditError> {
        let modification = (!used.is_empty()).then(|| Modification {
            args: used.iter().map(|p| Arg::value(p, Expr::reference(p))).collect(),
        });
        self.insert_component(model, instance, modification, Placement::at(at));
        for mut e in rewired {
            if let EquationKind::Connect(a, b) = &mut e.kind {
                for r in [&mut *a, &mut *b] {
                    let s = r.to_string();
                    if let Some(k) = exposed.iter().position(|x| *x == s) {
                        *r = ComponentRef::new(&format!("{instance}.{}", connector_names[k]));
                    }
                }
                let (a, b) = (a.to_string(), b.to_string());
                // a connection to a port that was not exposed is dropped
                let comps = self.components();
                if Self::find_port(&comps, &a).is_err() || Self::find_port(&comps, &b).is_err() {
                    continue;
                }
            }
            self.def_mut().equations_mut().push(e);
        }
        self.reroute(&[instance.to_string()]);
        Ok(instance.to_string())
    }
}

/// The grid [diagram units, x and y] of [`Document::free_spot`]: a 20 × 20 part and its gap.
pub const FREE_SPOT_PITCH: [f64; 2] = [40.0, 40.0];
/// The room [diagram units, x and y] [`Document::free_spot`] keeps between a new part's body
/// and the others': for the lines between them and the names above them (`idealGearR2T2` is
/// about 25 units wide).
pub const FREE_SPOT_GAP: [f64; 2] = [20.0, 20.0];

/// The experiments the workbench simulates live: 0 < interval ≤ stop ≤ 10⁴ s and at most 10⁶
/// samples (an opened file asking for more is not simulated until they are changed).
pub fn check_experiment(stop_s: f64, interval_s: f64) -> Result<(), EditError> {
    if !(stop_s.is_finite() && stop_s > 0.0 && stop_s <= 1e4) {
        return Err(EditError::new(
            "experiment.StopTime",
            format!("{} s: must be > 0 and ≤ 10000 s", number_text(stop_s)),
        ));
    }
    if !(interval_s.is_finite() && interval_s > 0.0 && interval_s <= stop_s && stop_s / interval_s <= 1e6) {
        return Err(EditError::new(
            "experiment.Interval",
            format!(
                "{} s: must be > 0, ≤ the stop time and give at most 10⁶ samples",
                number_text(interval_s)
            ),
        ));
    }
    Ok(())
}

/// The connector class of a subsystem port of `kind` whose inside port declares none (a
/// connector of the model): by its side, on the left (`…_a`, `PositivePin`) or the right
/// (`…_b`, `NegativePin`).
fn connector_class(kind: PortKind, left: bool) -> &'static str {
    match (kind, left) {
        (PortKind::Pin, true) => "Modelica.Electrical.Analog.Interfaces.PositivePin",
        (PortKind::Pin, false) => "Modelica.Electrical.Analog.Interfaces.NegativePin",
        (PortKind::Flange(Domain::Rotational), true) => "Modelica.Mechanics.Rotational.Interfaces.Flange_a",
        (PortKind::Flange(Domain::Rotational), false) => "Modelica.Mechanics.Rotational.Interfaces.Flange_b",
        (PortKind::Flange(Domain::Translational), true) => "Modelica.Mechanics.Translational.Interfaces.Flange_a",
        (PortKind::Flange(Domain::Translational), false) => "Modelica.Mechanics.Translational.Interfaces.Flange_b",
        (PortKind::Signal(crate::elements::SignalDirection::Input), _) => "Modelica.Blocks.Interfaces.RealInput",
        (PortKind::Signal(crate::elements::SignalDirection::Output), _) => "Modelica.Blocks.Interfaces.RealOutput",
    }
}

/// Whether port `r` (`ground.p`) is the port of a reference among `comps`: a `Ground` or a
/// `Fixed`, whose port is the node's fixed potential or position rather than a boundary.
fn is_reference_port(comps: &[Placed], r: &str) -> bool {
    let Some((name, _)) = r.rsplit_once('.') else {
        return false;
    };
    comps.iter().any(|c| {
        c.name == name
            && matches!(
                c.kind,
                Kind::Table(MslClass {
                    role: msl::ClassRole::Ground | msl::ClassRole::Fixed(_),
                    ..
                })
            )
    })
}

/// Connection sets (the nodes of a diagram): ports joined by connections, as a union-find
/// over the ports' references.
#[derive(Default)]
struct ConnectionSets {
    /// Each port's parent in its set's tree (a root is its own parent).
    parent: std::collections::BTreeMap<String, String>,
}

impl ConnectionSets {
    /// The root of `r`'s set (`r` itself when it was never joined).
    fn root(&self, r: &str) -> String {
        let mut at = r.to_string();
        while let Some(p) = self.parent.get(&at) {
            if *p == at {
                break;
            }
            at = p.clone();
        }
        at
    }

    /// Puts `a` and `b` in one set.
    fn join(&mut self, a: &str, b: &str) {
        let (ra, rb) = (self.root(a), self.root(b));
        self.parent.entry(ra.clone()).or_insert_with(|| ra.clone());
        self.parent.entry(rb.clone()).or_insert_with(|| rb.clone());
        if ra != rb {
            self.parent.insert(ra, rb);
        }
    }

    /// Whether `a` and `b` are in one set (a port always is with itself).
    fn same(&self, a: &str, b: &str) -> bool {
        self.root(a) == self.root(b)
    }
}

fn article(k: PortKind) -> &'static str {
    if k == PortKind::Pin {
        "n"
    } else {
        ""
    }
}

/// Every name an expression of modification `m` refers to (first segment).
fn collect_refs(m: &Modification, f: &mut dyn FnMut(&str)) {
    fn expr(e: &Expr, f: &mut dyn FnMut(&str)) {
        match e {
            Expr::Ref(r) => f(head(r)),
            Expr::Call(c) => {
                c.args.iter().for_each(|x| expr(x, f));
                c.named.iter().for_each(|(_, x)| expr(x, f));
            }
            Expr::Array(v) => v.iter().for_each(|x| expr(x, f)),
            Expr::Matrix(rows) => rows.iter().flatten().for_each(|x| expr(x, f)),
            Expr::Unary(_, x) => expr(x, f),
            Expr::Binary(_, a, b) => {
                expr(a, f);
                expr(b, f);
            }
            Expr::If { branches, otherwise } => {
                for (c, v) in branches {
                    expr(c, f);
                    expr(v, f);
                }
                expr(otherwise, f);
            }
            Expr::Range { start, step, stop } => {
                expr(start, f);
                if let Some(s) = step {
                    expr(s, f);
                }
                expr(stop, f);
            }
            _ => {}
        }
    }
    for a in &m.args {
        if let Some(v) = &a.value {
            expr(v, f);
        }
        if let Some(n) = &a.modification {
            collect_refs(n, f);
        }
    }
}

/// Sets the `Line(points = …)` of connect equation `eq` (other `Line` arguments and other
/// annotations kept).
fn set_line(eq: &mut Equation, points: &[[f64; 2]]) {
    let value = Expr::Array(
        points
            .iter()
            .map(|p| Expr::Array(vec![Expr::number(round(p[0])), Expr::number(round(p[1]))]))
            .collect(),
    );
    let ann = eq.annotation.get_or_insert_with(Modification::default);
    let k = match ann.args.iter().position(|a| a.name.to_string() == "Line") {
        Some(k) => k,
        None => {
            ann.args.insert(0, Arg::nested("Line", vec![]));
            0
        }
    };
    let line = ann.args[k].modification.get_or_insert_with(Modification::default);
    match line.args.iter_mut().find(|a| a.name.to_string() == "points") {
        Some(a) => a.value = Some(value),
        None => line.args.insert(0, Arg::value("points", value)),
    }
}

/// Coordinates are written to 0.01 diagram units (they come from mouse positions).
fn round(v: f64) -> f64 {
    (v * 100.0).round() / 100.0
}

impl Document {
    /// Sets the binding of the model's parameter declaration `name` (`parameter Real Rhalf =
    /// 0.8`) to `value`; the modifiers that use it follow.
    pub fn set_model_parameter(&mut self, name: &str, value: f64) -> Result<(), EditError> {
        if !value.is_finite() {
            return Err(EditError::new(name, "the value must be a finite number"));
        }
        let def = self.def_mut();
        let is_param = def.parameters().iter().any(|p| p.name() == name);
        if !is_param {
            return Err(EditError::new(name, "the model declares no parameter of that name"));
        }
        for decl in def.decls_mut().filter(|d| d.name == name) {
            decl.binding = Some(Expr::number(value));
        }
        Ok(())
    }

    /// Declares a new model parameter `parameter Real name = value` (a valid identifier not
    /// taken in the model), usable in the components' modifiers.
    pub fn add_model_parameter(&mut self, name: &str, value: f64) -> Result<(), EditError> {
        if !is_identifier(name) {
            return Err(EditError::new(name, "not a Modelica identifier"));
        }
        if self.def().component(name).is_some() {
            return Err(EditError::new(name, "the model already has a component or parameter of that name"));
        }
        if !value.is_finite() {
            return Err(EditError::new(name, "the value must be a finite number"));
        }
        let clause = ComponentClause {
            pos: Pos::default(),
            element_prefixes: ElementPrefixes::default(),
            flow: FlowPrefix::None,
            variability: Variability::Parameter,
            causality: Causality::None,
            type_path: Path::new("Real"),
            dims: vec![],
            components: vec![ComponentDecl {
                pos: Pos::default(),
                name: name.to_string(),
                dims: vec![],
                modification: None,
                binding: Some(Expr::number(value)),
                condition: None,
                description: None,
                annotation: None,
            }],
        };
        self.def_mut().public_elements_mut().insert(0, Element::Component(clause));
        Ok(())
    }

    /// Adds an empty model `name` to the edited model's package, just before it (so that the
    /// file's last model, which `measbot-cli simulate --model` runs by default, stays), and
    /// edits it; returns its path.
    pub fn add_model(&mut self, name: &str) -> Result<String, EditError> {
        if !is_identifier(name) {
            return Err(EditError::new(name, "not a Modelica identifier for the new model"));
        }
        let package = self.class.rsplit_once('.').map(|(p, _)| p.to_string());
        let path = package.as_ref().map_or(name.to_string(), |p| format!("{p}.{name}"));
        if self.file.find_class(&path).is_some() {
            return Err(EditError::new(name, "the file already has a class of that name"));
        }
        if msl::lookup(&path).is_some() {
            return Err(EditError::new(name, "that is the name of a library class"));
        }
        let model = ClassDef {
            pos: Pos::default(),
            element_prefixes: ElementPrefixes::default(),
            prefixes: ClassPrefixes::default(),
            kind: ClassKind::Model,
            name: name.to_string(),
            description: None,
            body: ClassBody::Long(vec![
                Section::Public(vec![]),
                Section::Equations {
                    initial: false,
                    equations: vec![],
                },
            ]),
            annotation: Some(Modification {
                args: vec![Arg::nested(
                    "experiment",
                    vec![
                        Arg::value("StopTime", Expr::number(0.5)),
                        Arg::value("Interval", Expr::number(5e-4)),
                    ],
                )],
            }),
        };
        let path = self.add_class(model)?;
        self.class = path.clone();
        Ok(path)
    }

    /// Copies model `from` of the file as a new model `name` of the edited model's package
    /// (just before the edited model, as [`add_model`](Self::add_model) places it) and edits
    /// the copy; returns its path. Task 4's starter: the student's Task 1 experiment, to be
    /// changed to a current source while the original stays as it was.
    pub fn copy_model(&mut self, from: &str, name: &str) -> Result<String, EditError> {
        let Some(source) = self.file.find_class(from).filter(|c| c.kind == ClassKind::Model).cloned() else {
            return Err(EditError::new(from, "no such model in the file"));
        };
        let path = self.add_model(name)?;
        let short = path.rsplit('.').next().unwrap_or(&path).to_string();
        let def = self.def_mut();
        def.body = source.body;
        def.annotation = source.annotation;
        def.description = source.description;
        def.name = short;
        Ok(path)
    }

    /// Adds class `def` to the edited model's package (or the file's top level), just before
    /// the edited model; the edited model stays. Returns its path.
    pub fn add_class(&mut self, def: ClassDef) -> Result<String, EditError> {
        let package = self.class.rsplit_once('.').map(|(p, _)| p.to_string());
        let path = package.as_ref().map_or(def.name.clone(), |p| format!("{p}.{}", def.name));
        if !is_identifier(&def.name) {
            return Err(EditError::new(def.name.as_str(), "not a Modelica identifier for the new class"));
        }
        if self.file.find_class(&path).is_some() {
            return Err(EditError::new(def.name.as_str(), "the file already has a class of that name"));
        }
        let edited = self.class.rsplit('.').next().unwrap_or(&self.class).to_string();
        match &package {
            Some(p) => {
                let pkg = self
                    .file
                    .find_class_mut(p)
                    .ok_or_else(|| EditError::new(p.as_str(), "the edited model's package is missing"))?;
                let els = pkg.public_elements_mut();
                let k = els
                    .iter()
                    .position(|e| matches!(e, Element::Class(c) if c.name == edited))
                    .unwrap_or(els.len());
                els.insert(k, Element::Class(def));
            }
            None => {
                let k = self.file.classes.iter().position(|c| c.name == edited).unwrap_or(0);
                self.file.classes.insert(k, def);
            }
        }
        Ok(path)
    }

    /// "Duplicate as my class" (seed 000 §1.3: "copy the block and save it under a new name.
    /// You can then edit the copy"): library component `component`'s class copied into the
    /// edited model's package as `My<Class>` (`MyInductor`, numbered when taken), written to
    /// mean the same there ([`crate::compile::copy_library_class`]), and the component made an
    /// instance of the copy — its modifiers, placement and connections kept, so the model runs
    /// as before until the student edits the copy's equations. Returns the copy's path.
    pub fn duplicate_as_class(&mut self, component: &str) -> Result<String, EditError> {
        let c = self
            .component(component)
            .ok_or_else(|| EditError::new(component, "no such component"))?;
        let Kind::Table(class) = c.kind else {
            return Err(EditError::new(
                component,
                "already an instance of a class of this file: edit that class in the text view",
            ));
        };
        let package = self.class.rsplit_once('.').map(|(p, _)| p.to_string());
        let in_package = |n: &str| package.as_ref().map_or(n.to_string(), |p| format!("{p}.{n}"));
        let short = class.short_name();
        let name = (1..)
            .map(|k| if k == 1 { format!("My{short}") } else { format!("My{short}{k}") })
            .find(|n| self.file.find_class(&in_package(n)).is_none())
            .unwrap_or_else(|| format!("My{short}"));
        let copy = crate::compile::copy_library_class(class.path, &name).map_err(|e| EditError::new(component, e.to_string()))?;
        let path = self.add_class(copy)?;
        // the component's declaration takes the copy's type (split out of a clause it shares)
        let ClassBody::Long(sections) = &mut self.def_mut().body else {
            return Err(EditError::new(component, "the model has no declarations"));
        };
        for s in sections {
            let (Section::Public(els) | Section::Protected(els)) = s else {
                continue;
            };
            let Some(k) = els
                .iter()
                .position(|e| matches!(e, Element::Component(cl) if cl.components.iter().any(|d| d.name == component)))
            else {
                continue;
            };
            let Element::Component(clause) = &mut els[k] else { continue };
            if clause.components.len() == 1 {
                clause.type_path = Path::new(&name);
            } else {
                let j = clause.components.iter().position(|d| d.name == component).unwrap_or(0);
                let decl = clause.components.remove(j);
                let mut own = clause.clone();
                own.type_path = Path::new(&name);
                own.components = vec![decl];
                els.insert(k + 1, Element::Component(own));
            }
            return Ok(path);
        }
        Err(EditError::new(component, "its declaration was not found in the model"))
    }

    /// A test bench for subsystem `model` (Task 3: the motor block tested alone): a new model
    /// `<Name>Test` with an instance of it, a step voltage (its data-sheet height) across its
    /// first two pins with a ground at the second, and a load on each flange — an inertia of
    /// the rotor's data-sheet value on a rotational one, the arm's mass on a translational one;
    /// the new model is edited. Returns its path.
    pub fn add_test_bench(&mut self, model: &str) -> Result<String, EditError> {
        let (ports, _) = self.subsystem_interface(model);
        if self.file.find_class(model).is_none() {
            return Err(EditError::new(model, "no such model in the file"));
        }
        let short = model.rsplit('.').next().unwrap_or(model).to_string();
        let name = (1..)
            .map(|k| {
                if k == 1 {
                    format!("{short}Test")
                } else {
                    format!("{short}Test{k}")
                }
            })
            .find(|n| {
                let path = self.class.rsplit_once('.').map_or(n.clone(), |(p, _)| format!("{p}.{n}"));
                self.file.find_class(&path).is_none()
            })
            .unwrap_or_else(|| format!("{short}Test"));
        let bench = self.add_model(&name)?;
        let inst = self.add_instance(model, [0.0, 0.0])?;
        let pins: Vec<&(String, PortKind, [f64; 2])> = ports.iter().filter(|p| p.1 == PortKind::Pin).collect();
        let sheet = |role: msl::ClassRole, param: &str| {
            msl::by_role(role)
                .and_then(|c| super::datasheet::suggestions(c, param).first().map(|s| s.value))
                .unwrap_or(1.0)
        };
        // a subsystem with its own ground gets none from the bench (two would short the loop)
        let grounded = self.file.find_class(model).is_some_and(|def| {
            def.components().iter().any(|c| {
                matches!(
                    crate::modelica::resolve_type(&self.file, model, &c.type_path().to_string()),
                    Some(crate::modelica::Resolved::Table(MslClass {
                        role: msl::ClassRole::Ground,
                        ..
                    }))
                )
            })
        });
        if pins.len() >= 2 {
            let src = self.add(
                msl::lookup("Modelica.Electrical.Analog.Sources.StepVoltage")
                    .ok_or_else(|| EditError::new("StepVoltage", "not in the table"))?,
                [-40.0, 0.0],
            );
            self.rotate(&src)?;
            self.rotate(&src)?;
            self.rotate(&src)?;
            self.set_param(&src, "V", sheet(msl::ClassRole::StepVoltage, "V"))?;
            self.connect(&format!("{src}.p"), &format!("{inst}.{}", pins[0].0))?;
            self.connect(&format!("{src}.n"), &format!("{inst}.{}", pins[1].0))?;
            if !grounded {
                let g = self.add(
                    msl::lookup("Modelica.Electrical.Analog.Basic.Ground").ok_or_else(|| EditError::new("Ground", "not in the table"))?,
                    [-40.0, -30.0],
                );
                self.connect(&format!("{g}.p"), &format!("{src}.n"))?;
            }
        }
        for (k, (port, kind, _)) in ports.iter().filter(|p| p.1 != PortKind::Pin).enumerate() {
            let at = [40.0, -30.0 * k as f64];
            let (class, param, value) = match kind {
                PortKind::Flange(Domain::Rotational) => (
                    "Modelica.Mechanics.Rotational.Components.Inertia",
                    "J",
                    sheet(msl::ClassRole::Inertia, "J"),
                ),
                _ => (
                    "Modelica.Mechanics.Translational.Components.Mass",
                    "m",
                    sheet(msl::ClassRole::Mass, "m"),
                ),
            };
            let load = self.add(msl::lookup(class).ok_or_else(|| EditError::new(class, "not in the table"))?, at);
            self.set_param(&load, param, value)?;
            self.connect(&format!("{inst}.{port}"), &format!("{load}.flange_a"))?;
        }
        Ok(bench)
    }
}
