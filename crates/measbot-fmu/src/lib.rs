//! measbot as an FMI 2.0 FMU (Model Exchange and Co-Simulation).
//!
//! One generic binary (this crate as a `cdylib`, copied into each FMU as
//! `binaries/linux64/<modelIdentifier>.so`) and the writer of the FMU around it (this crate as
//! an `rlib`, used by `measbot-cli export --format fmu`). At `fmi2Instantiate` the binary reads
//! the model's [configuration](config) from the FMU's `resources/` — a scenario and its
//! `--set`s, or a Modelica text, class and `--set`s — and builds measbot's system through the
//! same core calls as `measbot-cli simulate` ([`model::Model`]).
//!
//! * The FMI variables and their value references, the one layout the modelDescription and
//!   the binary share: [`model::Model::variables`].
//! * `modelDescription.xml`: [`description::model_description`].
//! * The `.fmu` zip: [`package::fmu_archive`].
//! * The FMI state machine in safe Rust, [`instance::Instance`]; the C functions, the only
//!   `unsafe` code of measbot, [`ffi`].

pub mod config;
pub mod description;
pub mod ffi;
pub mod instance;
pub mod model;
pub mod package;

pub use config::Source;
pub use model::Model;
pub use package::fmu_archive;

/// The file name of the built binary (`cargo build --release -p measbot-fmu`).
pub const BINARY_FILE: &str = "libmeasbot_fmu.so";
