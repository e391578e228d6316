//! Writes `assets/task8.svg`: the Task 8 response (arm position, spring force, motor speed) of
//! the whole robot after the 3.9 A step at t = 2 s, straight from the simulator, drawn by the
//! report module's figures (the same as the app's SVG export and `measbot-cli report`).
//!
//! `cargo run --release -p measbot-sim --example plot_task8`

use measbot_sim::analysis::{analyse_result, AnalysisOptions};
use measbot_sim::params::ParamKey;
use measbot_sim::report::figure::{channel_figure, stack_svg};
use measbot_sim::scenario::{Run, Scenario};
use measbot_sim::signals::Signal;

fn main() {
    let run = Run::new(Scenario::RobotCurrentStep);
    let res = run.simulate().expect("Task 8 runs");
    let a = analyse_result(&run, &res, AnalysisOptions::default()).expect("Task 8 analyses");
    let titles = [
        (
            Signal::ArmPosition,
            "Task 8: arm position (positive up; falls under gravity before the step)",
        ),
        (Signal::SpringForce, "Task 8: spring force, the 19.5 Hz arm oscillation"),
        (Signal::MotorSpeed, "Task 8: motor speed (6000 rpm = 628 rad/s is exceeded)"),
    ];
    let figures: Vec<_> = titles
        .iter()
        .map(|(s, title)| {
            let mut f = channel_figure(
                title,
                (s.name(), s.unit()),
                (&res.times, res.signal(*s).expect("the robot has the channel")),
                &[],
                &a.limits,
                Some(run.params.get(ParamKey::InputStepTime)),
                (0.0, run.t_end),
            );
            f.size = (960.0, 300.0);
            f
        })
        .collect();
    std::fs::create_dir_all("assets").expect("assets/");
    std::fs::write("assets/task8.svg", stack_svg(&figures)).expect("write assets/task8.svg");
    println!("wrote assets/task8.svg");
}
