//! Prints a short summary of each scenario (a smoke run).
use measbot_sim::scenario::{Run, Scenario};

fn main() {
    for &s in Scenario::ALL {
        let run = Run::new(s);
        match run.simulate() {
            Ok(r) => {
                let last = r.times.len() - 1;
                print!("{:<26} steps={:>7} rej={:>5} rhs={:>8} {:>8.2} ms |", s.name(), r.stats.steps, r.stats.rejected_steps, r.stats.rhs_evaluations, r.stats.wall_ms);
                for c in &r.channels {
                    print!(" {}={:.5e}", c.name, c.values[last]);
                }
                println!();
                for n in &r.notes { println!("    note: {n}"); }
                for st in &r.state_info { println!("    state {} [{}]: {}", st.name, st.unit, st.reason); }
            }
            Err(e) => println!("{:<26} ERROR {e}", s.name()),
        }
    }
}
