//! A library class as the student's own (seed 000 §1.3: "copy the block and save it under a new
//! name. You can then edit the copy"): its source, and a copy that means the same outside the
//! library — every class name it writes relative to its packages (`Interfaces.OnePort`,
//! `SI.Voltage`) made absolute, the imports of its enclosing packages carried into it.

use super::error::{CompileError, Problem};
use super::flatten::ClassIndex;
use crate::modelica::ast::*;
use crate::modelica::printer;

/// The Modelica text of library class `path` (`Modelica.Electrical.Analog.Basic.Inductor`) as
/// measbot's MSL subset writes it, or `None` when the library has no such class.
pub fn library_class_source(path: &str) -> Option<String> {
    let lib = super::library().ok()?;
    let def = lib.find_class(path)?.clone();
    let (within, _) = path.rsplit_once('.').unwrap_or(("", path));
    Some(printer::print(&StoredDefinition {
        within: (!within.is_empty()).then(|| Path::new(within)),
        classes: vec![def],
        ..StoredDefinition::default()
    }))
}

/// Library class `path` renamed `name`, written so that it means the same at the top level of
/// any file: the class names of its extends clauses, components and short classes absolute,
/// the imports of its enclosing packages inside it.
pub fn copy_library_class(path: &str, name: &str) -> Result<ClassDef, CompileError> {
    let lib = super::library()?;
    let unknown = || CompileError {
        line: 0,
        column: 0,
        element: name.to_string(),
        problem: Problem::UnknownClass { name: path.to_string() },
    };
    let mut def = lib.find_class(path).ok_or_else(unknown)?.clone();
    let index = ClassIndex::new(&[lib]);
    qualify(&mut def, path, &index);
    // the imports of the packages around it (`import Modelica.Units.SI;`), which its
    // expressions may rely on
    let mut imports = Vec::new();
    let mut scope = path;
    while let Some((outer, _)) = scope.rsplit_once('.') {
        if let Some(pkg) = lib.find_class(outer) {
            imports.extend(pkg.imports().cloned().map(Element::Import));
        }
        scope = outer;
    }
    if let ClassBody::Long(sections) = &mut def.body {
        match sections.first_mut() {
            Some(Section::Public(els)) => {
                for (k, imp) in imports.into_iter().enumerate() {
                    els.insert(k, imp);
                }
            }
            _ => sections.insert(0, Section::Public(imports)),
        }
    }
    def.name = name.to_string();
    def.prefixes.partial = false;
    def.description = Some(StringLit::new(&format!("my copy of {path}")));
    Ok(def)
}

/// Makes the class names written in `def` (at `path`) absolute.
fn qualify(def: &mut ClassDef, path: &str, index: &ClassIndex) {
    let absolute = |p: &mut Path| {
        let written = p.to_string();
        if matches!(written.as_str(), "Real" | "Integer" | "Boolean" | "String" | "StateSelect") {
            return;
        }
        if let Some(full) = index.resolve(&p.0, path) {
            *p = Path::new(&full);
        }
    };
    match &mut def.body {
        ClassBody::Short(short) => {
            // a short class's base is looked up from its enclosing class
            let outer = path.rsplit_once('.').map_or("", |(o, _)| o);
            if let Some(full) = index.resolve(&short.base.0, outer) {
                short.base = Path::new(&full);
            }
        }
        ClassBody::Enumeration(_) => {}
        ClassBody::Long(sections) => {
            for s in sections {
                let (Section::Public(els) | Section::Protected(els)) = s else {
                    continue;
                };
                for e in els {
                    match e {
                        Element::Extends(x) => absolute(&mut x.base),
                        Element::Component(c) => absolute(&mut c.type_path),
                        Element::Class(c) => {
                            let inner = format!("{path}.{}", c.name);
                            qualify(c, &inner, index);
                        }
                        Element::Import(_) | Element::Comment(_) => {}
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every class of the palette copied to the top level of a file: each class name it
    /// writes is found from there (the copy means what the library class means).
    #[test]
    fn every_palette_class_copied_finds_each_class_it_names() {
        let lib = super::super::library().expect("library");
        for class in crate::modelica::msl::CLASSES.iter().filter(|c| lib.find_class(c.path).is_some()) {
            let copy = copy_library_class(class.path, "MyCopy").unwrap_or_else(|e| panic!("{}: {e}", class.path));
            assert_eq!(copy.name, "MyCopy");
            let file = StoredDefinition {
                classes: vec![copy],
                ..StoredDefinition::default()
            };
            let index = ClassIndex::new(&[&file, lib]);
            let def = &file.classes[0];
            let mut names: Vec<Path> = def.extends().map(|x| x.base.clone()).collect();
            names.extend(def.components().iter().map(|c| c.clause.type_path.clone()));
            for n in names {
                let written = n.to_string();
                if matches!(written.as_str(), "Real" | "Integer" | "Boolean" | "String" | "StateSelect") {
                    continue;
                }
                let found = index.resolve(&n.0, "MyCopy");
                assert!(
                    found.as_ref().is_some_and(|p| lib.find_class(p).is_some()),
                    "{}: '{written}' → {found:?}",
                    class.path
                );
            }
        }
        // the source shown by "Open class" is the library's text of the class
        let text = library_class_source("Modelica.Electrical.Analog.Basic.Inductor").expect("a library class");
        assert!(text.starts_with("within Modelica.Electrical.Analog.Basic;"), "{text}");
        assert!(text.contains("model Inductor") && text.contains("L*der(i) = v;"), "{text}");
        assert!(library_class_source("Modelica.Electrical.Analog.Basic.Inductr").is_none());
    }
}
