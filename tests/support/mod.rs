//! Shared helpers of the app's UI tests.

pub mod lab;
pub mod pointer;
pub mod snapshot;
pub mod storage;
pub mod workbench;
