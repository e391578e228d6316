//! Shared helpers of the app's UI tests.

pub mod pointer;
