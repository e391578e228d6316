//! The model workbench's document model (no drawing): a Modelica file edited as a diagram,
//! as in OMEdit. The file's syntax tree *is* the document — every edit changes the tree, so a
//! save writes the file back with everything it had (annotations measbot does not draw,
//! `within`, imports, model parameters) and the layout as `Placement` and `Line` annotations.
//!
//! * [`Document`]: open (text → tree, unknown classes refused with line and column), the view
//!   ([`Document::components`] with placements, ports and parameters; [`Document::wires`]),
//!   the edits ([`Document::add`], [`Document::connect`], [`Document::make_subsystem`], …),
//!   [`Document::text`].
//! * [`Editor`]: undo and redo.
//! * [`routing::route`]: connection lines around the components' bodies.
//! * [`Check`]: equations and unknowns, states and why, problems naming the component — from
//!   the one import ([`crate::modelica::import_file`]) and the one composer.
//! * [`datasheet::suggestions`]: the catalogue values a parameter can take.
//! * [`simulate`]: the model's variables over time, through the same solver layer.
//! * [`compare::compare`]: a built model against a built-in scenario's, signal by signal;
//!   [`compare::part`]: one subsystem of the student's against measbot's, on one test bench.
//! * [`starters::open_step`]: the student's own build path (Preparation 9, Tasks 1–7), and
//!   [`decomposition::check`]: which subsystem holds which data-sheet element.
//!
//! ```
//! use measbot_sim::modelica::msl;
//! use measbot_sim::workbench::Document;
//! let mut doc = Document::new("Lab", "Motor");
//! let r = doc.add(msl::lookup("Modelica.Electrical.Analog.Basic.Resistor").unwrap(), [0.0, 0.0]);
//! let m = doc.add(msl::lookup("Modelica.Mechanics.Rotational.Components.Inertia").unwrap(), [40.0, 0.0]);
//! let refused = doc.connect(&format!("{r}.n"), &format!("{m}.flange_a")).unwrap_err();
//! assert!(refused.to_string().contains("electrical pin"));
//! ```

mod check;
pub mod compare;
pub mod datasheet;
pub mod decomposition;
pub mod diagram_svg;
mod document;
mod edit;
mod history;
mod placement;
pub mod routing;
mod run;
pub mod starters;

#[cfg(test)]
mod tests;

pub use check::{Check, Finding, Severity};
pub use document::{orthogonal_route, Document, EditError, Kind, ParamView, Placed, PortView, Wire};
pub use edit::{check_experiment, FREE_SPOT_GAP, FREE_SPOT_PITCH, PORT_PICK_RADIUS};
pub use history::{Editor, UNDO_DEPTH};
pub use placement::{Placement, ICON_HALF};
pub use run::{
    limit_variables, poles_of, simulate, simulate_compiled, simulate_composed, step_time, time_constants, Pole, ShaftTest, StepReadout,
    WorkbenchRun, POLES_VS_LAB,
};
