//! measbot app entry point. Until the interactive egui front end lands, this binary prints the
//! model's parameters with their derivations and points to `measbot-cli`.

fn main() {
    let params = measbot_sim::params::Parameters::default();
    println!("measbot: measurement robot simulator (the interactive app is not built yet).");
    println!("Run the lab scenarios with: cargo run --release -p measbot-cli -- --help");
    println!();
    for p in params.list() {
        println!(
            "{:<30} {:>14} {:<10} {}",
            p.key,
            measbot_sim::params::fmt_num(p.value),
            p.unit,
            p.meaning
        );
    }
}
