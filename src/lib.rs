//! # measbot — the interactive simulator
//!
//! An egui/eframe front end over [`measbot_sim`]: scenario presets, a parameter panel with
//! live re-simulation, linked plots with baselines, an analysis panel and an animated
//! schematic. The same code runs natively (`cargo run --release`) and in the browser (Trunk).
//!
//! * [`lab`]: the lab guide's state (answers, autosave, step setups), drawn by `ui::lab`;
//! * [`state`]: everything the app does without drawing (testable headless);
//! * [`ui`]: the panels, which read the state and edit it;
//! * [`app`]: the `eframe::App` and the platform requests (clipboard, CSV, URL).
#![warn(missing_docs)]

pub mod app;
pub mod distance_sweep;
pub mod figures;
pub mod lab;
pub mod link;
#[cfg(not(target_arch = "wasm32"))]
pub mod native;
#[cfg(not(target_arch = "wasm32"))]
pub mod png_export;
pub mod state;
pub mod ui;
#[cfg(target_arch = "wasm32")]
pub mod web;
pub mod workbench;

pub use app::MeasbotApp;
pub use state::AppState;
