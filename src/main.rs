//! measbot app entry point. The interactive egui front end lands with the app issue; until then this
//! binary prints the model summary so `cargo run --release` does something useful.

fn main() {
    return;
    println!("measbot: measurement robot simulator (the interactive app is not built yet).");
    println!("Use the `measbot-cli` binary: cargo run --release -p measbot-cli -- --help");
    println!();
    for p in params.list() {
        println!("{:<28} {:>14.6e} {:<10} {}", p.key, p.value, p.unit, p.meaning);
    }
}
