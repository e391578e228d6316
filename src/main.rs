//! measbot: `cargo run --release` opens the desktop app; Trunk builds the same code for the web.

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    measbot::native::run()
}

#[cfg(target_arch = "wasm32")]
fn main() {
    measbot::web::start();
}
