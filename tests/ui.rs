//! The app driven through its UI by labels (egui_kittest over AccessKit), asserting on the
//! state and the results: sliders, typed values (valid and invalid), fidelity switches,
//! refused combinations, baselines, reset, and a software-rendered frame.

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use measbot::state::AppState;
use measbot_sim::params::ParamKey;
use measbot_sim::robot::Compliance;
use measbot_sim::scenario::Scenario;

mod support;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn harness() -> Harness<'static, AppState> {
    Harness::builder()
        .with_size(egui::vec2(1440.0, 900.0))
        .with_max_steps(64)
        .build_ui_state(
            |ui, state: &mut AppState| measbot::ui::show(ui, state),
            AppState::new(Scenario::RobotCurrentStep),
        )
}

fn dominant_hz(state: &AppState) -> f64 {
    let a = state.analysis.as_ref().unwrap();
    a.modes[a.dominant_mode.unwrap()].frequency_hz
}

/// Just enough complex arithmetic for a 3×3 determinant (the app's crates bring none).
#[derive(Clone, Copy, Debug)]
struct Cx(f64, f64);

impl std::ops::Add for Cx {
    type Output = Cx;
    fn add(self, o: Cx) -> Cx {
        Cx(self.0 + o.0, self.1 + o.1)
    }
}
impl std::ops::Sub for Cx {
    type Output = Cx;
    fn sub(self, o: Cx) -> Cx {
        Cx(self.0 - o.0, self.1 - o.1)
    }
}
impl std::ops::Mul for Cx {
    type Output = Cx;
    fn mul(self, o: Cx) -> Cx {
        Cx(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
    }
}
impl std::ops::Div for Cx {
    type Output = Cx;
    fn div(self, o: Cx) -> Cx {
        let d = o.0 * o.0 + o.1 * o.1;
        Cx((self.0 * o.0 + self.1 * o.1) / d, (self.1 * o.0 - self.0 * o.1) / d)
    }
}

/// The undamped natural frequency |λ|/2π [Hz] of the robot's arm mode under the ideal current
/// source, derived from the lab's equations of motion (sections 1.2.3–1.2.5) independently of the
/// app: coordinates q = (φ₁, φ₂, x) for the motor with the small disc, the large disc with the
/// screw, and the arm; M·q̈ + C·q̇ + K·q = 0 with M = diag(J_m + J_1, J_2 + J_s, m), the belt
/// (stiffness k_b, damping d_b) on r₁φ₁ − r₂φ₂, the arm spring (k_a, d_a) on φ₂/n − x and the
/// viscous frictions on the diagonal of C. λ solves det(λ²M + λC + K) = 0; the secant iteration
/// starts at the rigid-belt, frictionless two-mass value ω² = k_a·(1/M_drive + 1/m).
fn arm_mode_hz(p: &measbot_sim::params::Parameters) -> f64 {
    use ParamKey as K;
    let (r1, r2, n) = (p.get(K::BeltSmallDiscRadius), p.get(K::BeltLargeDiscRadius), p.get(K::ScrewRatio));
    let mass = [
        p.get(K::MotorInertia) + p.get(K::BeltSmallDiscInertia),
        p.get(K::BeltLargeDiscInertia) + p.get(K::ScrewInertia),
        p.get(K::ArmMass),
    ];
    let friction = [
        p.get(K::MotorFriction) + p.get(K::BeltSmallDiscFriction),
        p.get(K::BeltLargeDiscFriction),
        p.get(K::ArmFriction),
    ];
    let belt = [r1, -r2, 0.0];
    let spring = [0.0, 1.0 / n, -1.0];
    let (kb, db) = (p.get(K::BeltStiffness), p.get(K::BeltDamping));
    let (ka, da) = (p.get(K::ArmSpringStiffness), p.get(K::ArmSpringDamping));
    let det = |l: Cx| {
        let e = |i: usize, j: usize| {
            let k = kb * belt[i] * belt[j] + ka * spring[i] * spring[j];
            let mut c = db * belt[i] * belt[j] + da * spring[i] * spring[j];
            let mut m = 0.0;
            if i == j {
                c += friction[i];
                m = mass[i];
            }
            Cx(m, 0.0) * l * l + Cx(c, 0.0) * l + Cx(k, 0.0)
        };
        e(0, 0) * (e(1, 1) * e(2, 2) - e(1, 2) * e(2, 1)) - e(0, 1) * (e(1, 0) * e(2, 2) - e(1, 2) * e(2, 0))
            + e(0, 2) * (e(1, 0) * e(2, 1) - e(1, 1) * e(2, 0))
    };
    let g = r2 / r1 * n;
    let m_drive = mass[0] * g * g + mass[1] * n * n;
    let w0 = (ka * (1.0 / m_drive + 1.0 / mass[2])).sqrt();
    let (mut a, mut b) = (Cx(0.0, w0), Cx(0.0, 1.01 * w0));
    let (mut fa, mut fb) = (det(a), det(b));
    for _ in 0..100 {
        let step = fb * (b - a) / (fb - fa);
        (a, fa) = (b, fb);
        b = b - step;
        fb = det(b);
        if step.0.hypot(step.1) < 1e-14 * w0 {
            break;
        }
    }
    b.0.hypot(b.1) / std::f64::consts::TAU
}

#[test]
fn moving_the_spring_slider_resimulates() {
    let mut h = harness();
    h.run();
    let f0 = dominant_hz(h.state());
    let defaults = h.state().run.params.clone();
    assert!(rel(f0, arm_mode_hz(&defaults)) < 1e-8, "{f0} vs {}", arm_mode_hz(&defaults));
    h.get_by_label("arm.spring_stiffness slider").set_value_accesskit(30_000.0);
    h.run();
    let st = h.state();
    assert_eq!(st.run.params.get(ParamKey::ArmSpringStiffness), 30_000.0);
    let f1 = dominant_hz(st);
    let mut softer = defaults;
    softer.set(ParamKey::ArmSpringStiffness, 30_000.0).unwrap();
    let expected = arm_mode_hz(&softer);
    assert!(
        rel(f1, expected) < 1e-8 && f1 < 0.7 * f0,
        "softer spring, lower arm mode: {f0} → {f1}, the lab's equations give {expected}"
    );
    assert!(st.fragment().contains("arm.spring_stiffness=30000"));
}

fn type_into(h: &mut Harness<'static, AppState>, label: &str, text: &str) {
    h.get_by_label(label).focus();
    h.run();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    h.run();
    h.get_by_label(label).type_text(text);
    h.run();
    h.key_press(egui::Key::Enter);
    h.run();
}

#[test]
fn typed_values_are_applied_or_refused_with_a_message() {
    let mut h = harness();
    h.run();
    type_into(&mut h, "arm.mass value", "-3");
    assert_eq!(h.state().run.params.get(ParamKey::ArmMass), 5.5, "the previous valid value stays");
    let msg = h.state().notices.last().cloned().unwrap_or_default();
    assert!(msg.contains("arm.mass") && msg.contains("allowed"), "{msg}");
    type_into(&mut h, "arm.mass value", "abc");
    assert!(h.state().notices.last().unwrap().contains("not a number"));
    type_into(&mut h, "arm.mass value", "11");
    assert_eq!(h.state().run.params.get(ParamKey::ArmMass), 11.0);
    assert!(dominant_hz(h.state()) < 19.0, "heavier arm, lower frequency");
}

#[test]
fn switching_the_belt_to_rigid_removes_its_states() {
    let mut h = harness();
    h.run();
    let n0 = h.state().result.as_ref().unwrap().state_info.len();
    h.get_by_label("Belt").click();
    h.run();
    h.get_by_label("rigid").click();
    h.run();
    let st = h.state();
    assert_eq!(st.run.fidelity.belt, Compliance::Rigid);
    let res = st.result.as_ref().unwrap();
    assert_eq!(
        res.state_info.len(),
        n0 - 3,
        "two states of the large disc and the belt deflection merge away"
    );
    assert_eq!(st.analysis.as_ref().unwrap().modes.len(), 1);
}

#[test]
fn a_refused_combination_keeps_the_settings_and_says_why() {
    let mut h = harness();
    h.run();
    h.get_by_label("Inductance").click();
    h.run();
    h.get_by_label("linear").click();
    h.run();
    let st = h.state();
    assert_eq!(st.run.fidelity.inductance.as_str(), "none");
    assert!(st.notices.last().unwrap().contains("Preparation 5"));
    assert!(st.error.is_none() && st.result.is_some());
}

#[test]
fn pinning_baselines_labels_what_differs_and_reset_restores() {
    let mut h = harness();
    h.run();
    h.get_by_label("Pin as baseline").click();
    h.run();
    h.get_by_label("arm.friction slider").set_value_accesskit(100.0);
    h.run();
    h.get_by_label("Pin as baseline").click();
    h.run();
    let st = h.state();
    assert_eq!(st.pinned.len(), 2);
    assert_eq!(st.pinned[0].label, "defaults");
    assert_eq!(st.pinned[1].label, "arm.friction=100");
    assert!(st.pinned[1].channel("spring.force").is_some());
    h.get_by_label("Reset all").click();
    h.run();
    assert_eq!(h.state().run.params.get(ParamKey::ArmFriction), 25.0);
    assert_eq!(h.state().pinned.len(), 2, "baselines survive a reset");
}

#[test]
fn scenario_switch_and_space_toggles_play() {
    let mut h = harness();
    h.run();
    h.get_by_label("Scenario").click();
    h.run();
    h.get_by_label("motor-locked-rotor").click();
    h.run();
    assert_eq!(h.state().run.scenario, Scenario::MotorLockedRotor);
    assert!(h.state().result.as_ref().unwrap().channel("arm.position").is_none());
    assert!(!h.state().playing);
    h.key_press(egui::Key::Space);
    h.step();
    assert!(h.state().playing);
}

/// A horizontal band of rows holding pixels of the live trace colour (gaps of at most 4 rows).
#[derive(Debug)]
struct TraceBand {
    top: u32,
    bottom: u32,
    /// Distinct pixel columns with the trace colour.
    columns: usize,
    /// Mean row of the trace in the leftmost and the rightmost tenth of the band's columns.
    left_row: f64,
    right_row: f64,
}

/// The bands of `LIVE_COLOUR` pixels (within 60 of it, summed over R, G, B: the anti-aliased
/// line's core) in an RGBA frame. `web/e2e.mjs` runs the same search on the page's screenshot.
fn trace_bands(width: u32, height: u32, rgba: &[u8]) -> Vec<TraceBand> {
    let live = measbot::ui::plots::LIVE_COLOUR;
    let near = |x: u32, y: u32| {
        let i = 4 * (y * width + x) as usize;
        (rgba[i] as i32 - live.r() as i32).abs()
            + (rgba[i + 1] as i32 - live.g() as i32).abs()
            + (rgba[i + 2] as i32 - live.b() as i32).abs()
            < 60
    };
    let mut bands = Vec::new();
    // per column of the current band: (sum of rows, count)
    let mut cols: std::collections::BTreeMap<u32, (f64, f64)> = Default::default();
    let (mut top, mut last) = (None::<u32>, 0u32);
    let mut close = |cols: &mut std::collections::BTreeMap<u32, (f64, f64)>, top: u32, bottom: u32| {
        let (lo, hi) = (*cols.keys().next().unwrap(), *cols.keys().last().unwrap());
        let tenth = ((hi - lo) / 10).max(1);
        let mean = |range: std::ops::RangeInclusive<u32>| {
            let (s, n) = cols.range(range).fold((0.0, 0.0), |(s, n), (_, (a, b))| (s + a, n + b));
            s / n
        };
        bands.push(TraceBand {
            top,
            bottom,
            columns: cols.len(),
            left_row: mean(lo..=lo + tenth),
            right_row: mean(hi - tenth..=hi),
        });
        cols.clear();
    };
    for y in 0..height {
        let xs: Vec<u32> = (0..width).filter(|&x| near(x, y)).collect();
        if xs.is_empty() {
            continue;
        }
        if let Some(t) = top {
            if y - last > 5 {
                close(&mut cols, t, last);
                top = Some(y);
            }
        } else {
            top = Some(y);
        }
        last = y;
        for x in xs {
            let e = cols.entry(x).or_insert((0.0, 0.0));
            e.0 += y as f64;
            e.1 += 1.0;
        }
    }
    if let Some(t) = top {
        close(&mut cols, t, last);
    }
    bands
}

/// The frame drawn by the real renderer (wgpu on Mesa's software rasterizer) shows the plots with
/// their traces: at least two bands of trace-coloured pixels (the arm position and the spring
/// force) each crossing most of the plot's width, and the arm-position trace climbs from left to
/// right, as the arm does after the step. A blank frame, plots without data, or a plot drawn
/// upside down fail.
#[test]
fn software_rendered_frame_shows_the_traces() {
    let mut h = Harness::builder().with_size(egui::vec2(1200.0, 800.0)).wgpu().build_ui_state(
        |ui, state: &mut AppState| measbot::ui::show(ui, state),
        AppState::new(Scenario::RobotCurrentStep),
    );
    h.run();
    let img = h.render().expect("render with Mesa's software rasterizer");
    let (w, hgt) = img.dimensions();
    let bands = trace_bands(w, hgt, img.as_raw());
    let wide: Vec<&TraceBand> = bands.iter().filter(|b| b.columns as u32 >= 3 * w / 10).collect();
    assert!(wide.len() >= 2, "trace bands {bands:?}");
    let arm = wide[0];
    let height = (arm.bottom - arm.top) as f64;
    assert!(
        arm.right_row < arm.left_row - 0.3 * height,
        "the arm-position trace does not climb: {arm:?}"
    );
    // and the same search finds nothing in a blank frame
    let blank = vec![30u8; (4 * w * hgt) as usize];
    assert!(trace_bands(w, hgt, &blank).is_empty());
}

/// Every text the core hands the UI (task texts, parameter cards with their derivations, analysis
/// explanations and notes, limit messages, refusals) and every string or char literal of the app's
/// own code (`src/**/*.rs`: labels such as "∠G [deg]", "−0.5 m", "1×") has a glyph in the app's
/// only font, the DejaVu subset (`assets/fonts/subset.sh`), in both families it is installed for:
/// nothing is drawn as a box on the web page or the desktop.
#[test]
fn every_text_the_app_shows_has_a_glyph_in_its_font() {
    let ctx = egui::Context::default();
    measbot::ui::install_fonts(&ctx);
    // one frame loads the fonts; its texture changes are not painted anywhere
    ctx.run_ui(egui::RawInput::default(), |_| {}).textures_delta.clear();
    let mut texts: Vec<String> = Vec::new();
    for info in measbot_sim::params::catalogue() {
        texts.extend([info.key, info.symbol, info.unit, info.meaning, info.source].map(String::from));
        texts.push(info.derivation.clone());
        texts.push(info.range_text());
        if let Err(e) = info.check(f64::INFINITY) {
            texts.push(e.to_string());
        }
    }
    for &scenario in Scenario::ALL {
        texts.push(scenario.description().to_string());
        let mut state = AppState::new(scenario);
        state.compute_solver_comparison();
        let snapshot: serde_json::Value = serde_json::from_str(&state.snapshot_json()).unwrap();
        collect_strings(&snapshot, &mut texts);
        for (key, value) in scenario.fidelity().options() {
            texts.push(format!("{key} {value}"));
        }
    }
    texts.extend(AppState::from_fragment("#scenario=nope&arm.spring_stiffness=-1&x=1").notices);
    // the lab guide: every step's texts, checks with their verdicts and derivations, the why
    let guide = measbot_sim::lab::Guide::new().expect("the lab guide builds");
    for step in &guide.steps {
        texts.extend([step.number, step.title, step.question, step.in_measbot, step.part].map(String::from));
        texts.push(step.setup.label());
        texts.extend(step.why.iter().map(|w| w.text.clone()));
        for c in &step.checks {
            texts.extend([c.quantity.to_string(), c.derivation.clone(), c.tolerance.text(c.unit)]);
            for typed in ["", "1", "1 kg", "x"] {
                texts.push(c.verdict_text(&c.check(typed)));
            }
        }
    }
    let levels = measbot_sim::lab::why::task10_levels().expect("Task 10 levels");
    texts.extend(measbot_sim::lab::why::task10(&levels, &guide.facts).into_iter().map(|w| w.text));
    assert!(texts.len() > 200, "collected {} texts", texts.len());
    let mut literals = Vec::new();
    let mut files = Vec::new();
    rust_files(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src"), &mut files);
    for file in &files {
        let src = std::fs::read_to_string(file).unwrap();
        literals.extend(rust_literals(&src).into_iter().map(|l| (file.display().to_string(), l)));
    }
    for needle in ["∠G [deg]", "×", "−"] {
        assert!(
            literals.iter().any(|(_, l)| l.contains(needle)),
            "the literal scan misses {needle:?}: {} literals from {} files",
            literals.len(),
            files.len()
        );
    }
    ctx.fonts_mut(|fonts| {
        let fonts_ids = [egui::FontId::proportional(14.0), egui::FontId::monospace(14.0)];
        let mut missing = |text: &str| -> String {
            text.chars()
                .filter(|&c| !c.is_control() && fonts_ids.iter().any(|f| !fonts.has_glyph(f, c)))
                .collect()
        };
        for text in &texts {
            let m = missing(text);
            assert!(m.is_empty(), "no glyph for {m:?} in {text:?}");
        }
        for (file, text) in &literals {
            let m = missing(text);
            assert!(m.is_empty(), "no glyph for {m:?} in the literal {text:?} of {file}");
        }
    });
}

/// The `.rs` files under `dir`, recursively.
fn rust_files(dir: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The string and char literals of Rust source `src` with their escapes decoded, outside comments
/// and before the file's `#[cfg(test)]` module (a test's strings are not drawn by the app).
fn rust_literals(src: &str) -> Vec<String> {
    let src = src.split("#[cfg(test)]").next().unwrap_or_default();
    let c: Vec<char> = src.chars().collect();
    let ident = |k: usize| k > 0 && (c[k - 1].is_alphanumeric() || c[k - 1] == '_');
    // decodes the escape at c[k] == '\\', returning the char (None for a line continuation) and the next index
    let escape = |k: usize| -> (Option<char>, usize) {
        match c[k + 1] {
            'n' => (Some('\n'), k + 2),
            'r' => (Some('\r'), k + 2),
            't' => (Some('\t'), k + 2),
            '0' => (Some('\0'), k + 2),
            'x' => {
                let hex: String = c[k + 2..k + 4].iter().collect();
                (char::from_u32(u32::from_str_radix(&hex, 16).unwrap()), k + 4)
            }
            'u' => {
                let close = (k + 3..c.len()).find(|&j| c[j] == '}').unwrap();
                let hex: String = c[k + 3..close].iter().collect();
                (char::from_u32(u32::from_str_radix(&hex, 16).unwrap()), close + 1)
            }
            '\n' => {
                let mut j = k + 2;
                while c[j].is_whitespace() {
                    j += 1;
                }
                (None, j)
            }
            other => (Some(other), k + 2),
        }
    };
    let mut out = Vec::new();
    let mut i = 0;
    while i < c.len() {
        if c[i] == '/' && c.get(i + 1) == Some(&'/') {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
        } else if c[i] == '/' && c.get(i + 1) == Some(&'*') {
            let mut depth = 0;
            loop {
                if c[i] == '/' && c[i + 1] == '*' {
                    depth += 1;
                    i += 2;
                } else if c[i] == '*' && c[i + 1] == '/' {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
        } else if c[i] == 'r' && !ident(i) && matches!(c.get(i + 1), Some('"') | Some('#')) {
            let hashes = c[i + 1..].iter().take_while(|&&x| x == '#').count();
            if c.get(i + 1 + hashes) != Some(&'"') {
                i += 1;
                continue;
            }
            let start = i + 2 + hashes;
            let mut j = start;
            while !(c[j] == '"' && c[j + 1..].iter().take(hashes).filter(|&&x| x == '#').count() == hashes) {
                j += 1;
            }
            out.push(c[start..j].iter().collect());
            i = j + 1 + hashes;
        } else if c[i] == '"' {
            let mut s = String::new();
            let mut j = i + 1;
            while c[j] != '"' {
                if c[j] == '\\' {
                    let (ch, next) = escape(j);
                    s.extend(ch);
                    j = next;
                } else {
                    s.push(c[j]);
                    j += 1;
                }
            }
            out.push(s);
            i = j + 1;
        } else if c[i] == '\'' {
            // a char literal ('x', '\n', '\u{2212}') or a lifetime ('a, 'static)
            if c.get(i + 1) == Some(&'\\') {
                let (ch, next) = escape(i + 1);
                out.extend(ch.map(String::from));
                i = next + 1;
            } else if c.get(i + 2) == Some(&'\'') {
                out.push(c[i + 1].to_string());
                i += 3;
            } else {
                i += 1;
            }
        } else {
            i += 1;
        }
    }
    out
}

fn collect_strings(v: &serde_json::Value, out: &mut Vec<String>) {
    match v {
        serde_json::Value::String(s) => out.push(s.clone()),
        serde_json::Value::Array(items) => items.iter().for_each(|x| collect_strings(x, out)),
        serde_json::Value::Object(map) => map.iter().for_each(|(k, x)| {
            out.push(k.clone());
            collect_strings(x, out)
        }),
        _ => {}
    }
}

fn harness_of_size(w: f32, h: f32) -> Harness<'static, AppState> {
    Harness::builder()
        .with_size(egui::vec2(w, h))
        .with_step_dt(1.0 / 60.0)
        .with_max_steps(64)
        .build_ui_state(
            |ui, state: &mut AppState| measbot::ui::show(ui, state),
            AppState::new(Scenario::RobotCurrentStep),
        )
}

/// Play runs the time cursor at real time: one simulated second of frames moves it one second
/// (it used to stop after a frame: the time slider's rounding was taken for the user scrubbing).
#[test]
fn play_advances_the_cursor_by_the_time_that_passes() {
    let mut h = harness_of_size(1440.0, 900.0);
    h.run();
    h.get_by_label("Play").click();
    h.step();
    assert!(h.state().playing);
    let t0 = h.state().cursor_s;
    for _ in 0..60 {
        h.step();
    }
    let t1 = h.state().cursor_s;
    assert!(h.state().playing, "still playing after a second");
    assert!((t1 - t0 - 1.0).abs() < 0.05, "the cursor moved {} s in 1 s of frames", t1 - t0);
    assert!(h.query_by_label("Pause").is_some(), "the button reads Pause while playing");
    h.get_by_label("Pause").click();
    h.step();
    assert!(!h.state().playing);
}

/// The Task 12 chart shows the dampings that are 0 by default (by a stated change), and the
/// obvious fix, damping the arm spring, tops it.
#[test]
fn the_task_12_chart_offers_the_zero_default_dampings() {
    let mut h = harness_of_size(1440.0, 900.0);
    h.run();
    let sens = &h.state().analysis.as_ref().unwrap().sensitivity;
    assert_eq!(
        sens[0].key,
        "arm.spring_damping",
        "{:?}",
        sens.iter().take(3).map(|s| &s.key).collect::<Vec<_>>()
    );
    assert!(sens[0].d_damping_ratio_for_change > 0.0);
    assert!(sens.iter().any(|s| s.key == "belt.damping" && s.d_damping_ratio_for_change != 0.0));
    assert!(
        h.query_by_label_contains("d_a 0 → 20 N·s/m").is_some(),
        "the bar names the stated change"
    );
}

fn centre_top(h: &Harness<'static, AppState>) -> f32 {
    h.get_by_label("time cursor slider").rect().top()
}

/// Messages, warnings and longer numbers do not move the widgets under the mouse.
#[test]
fn the_layout_stays_put() {
    let mut h = harness_of_size(1440.0, 900.0);
    h.run();
    let y0 = centre_top(&h);
    let analysis_left = h.get_by_label_contains("simulation + analyses").rect().left();
    // the centre ends where the analysis panel begins (no overlap), and it lies inside the window
    let banner = h.get_by_label_contains("first limit crossed").rect();
    assert!(
        banner.right() <= analysis_left,
        "the centre overlaps the analysis panel: {banner:?} vs {analysis_left}"
    );
    assert!(h.get_by_label_contains("simulation + analyses").rect().right() <= 1440.0);
    type_into(&mut h, "arm.mass value", "abc");
    assert!(h.state().notices.last().unwrap().contains("not a number"));
    assert_eq!(centre_top(&h), y0, "a message does not push the centre down");
    // the cursor passes the first limit crossing (1.31 s): the warning is already there, nothing moves
    h.state_mut().cursor_s = 1.5;
    h.run();
    assert_eq!(centre_top(&h), y0, "crossing a limit does not push the plots down");
    h.get_by_label("arm.friction slider").set_value_accesskit(190.0);
    h.run();
    assert_eq!(
        h.get_by_label_contains("simulation + analyses").rect().left(),
        analysis_left,
        "the analysis panel keeps its width"
    );
}

/// The default run starts at rest: the first limit crossed is said next to the plots, with the way
/// out one click away.
#[test]
fn the_first_limit_crossed_is_said_where_the_student_looks() {
    let mut h = harness_of_size(1440.0, 900.0);
    h.run();
    let banner = h.get_by_label_contains("first limit crossed");
    assert!(
        banner.rect().top() < h.get_by_label("time cursor slider").rect().top(),
        "above the drawing and the plots"
    );
    assert!(h.state().first_limit_crossed().unwrap().contains("arm travel"));
    h.get_by_label("Start at equilibrium").click();
    h.run();
    assert_eq!(
        h.state().run.fidelity.start,
        measbot_sim::robot::Start::Equilibrium,
        "{:?} {:?}",
        h.state().notices,
        h.state().error
    );
    assert!(
        h.query_by_label("Start at equilibrium").is_none(),
        "nothing falls before the step any more"
    );
}

/// A narrow window shows one panel at a time, chosen by tabs; every panel stays reachable.
#[test]
fn a_narrow_window_stacks_the_panels() {
    let mut h = harness_of_size(390.0, 844.0);
    h.run();
    // the phone's Plots tab has the one slider picked under its plot (k_a); the others are
    // behind the Parameters tab
    assert!(h.query_by_label("arm.mass slider").is_none(), "parameters behind their tab");
    h.get_by_label("Parameters").click();
    h.run();
    let slider = h.get_by_label("arm.spring_stiffness slider");
    assert!(slider.rect().right() <= 390.0, "the parameter panel fits the window");
    h.get_by_label("Analysis").click();
    h.run();
    assert!(h.query_by_label_contains("simulation + analyses").is_some());
}

/// Typed numbers with a decimal comma or digit groups are accepted.
#[test]
fn typed_numbers_accept_a_decimal_comma_and_digit_groups() {
    let mut h = harness();
    h.run();
    type_into(&mut h, "arm.spring_stiffness value", "2,5e5");
    assert_eq!(h.state().run.params.get(ParamKey::ArmSpringStiffness), 2.5e5);
    type_into(&mut h, "arm.spring_stiffness value", "300 000");
    assert_eq!(h.state().run.params.get(ParamKey::ArmSpringStiffness), 3e5);
}

/// The plots say how to zoom, carry their legends above the data, and a pinned baseline is named
/// in every plot's legend (drawn in its own colour on top of the live trace).
#[test]
fn plots_have_legends_a_hint_and_named_baselines() {
    let mut h = harness_of_size(1440.0, 900.0);
    h.run();
    assert!(h.query_by_label(measbot::ui::plots::PLOT_HINT).is_some(), "the zoom hint is shown");
    let live = h.query_all_by_label("live").count();
    assert!(live >= 4, "a legend per plot, above it: {live}");
    h.get_by_label("Pin as baseline").click();
    h.run();
    let pinned = h.query_all_by_label("baseline 1: defaults").count();
    assert_eq!(pinned, live, "the baseline is in every plot's legend");
    assert_ne!(measbot::ui::plots::baseline_colour(0), measbot::ui::plots::LIVE_COLOUR);
}

/// Arrow keys move a focused slider by one step (1 % of its span), not by the 20 % a 4 px drag does.
#[test]
fn arrow_keys_step_a_slider_finely() {
    let mut h = harness_of_size(1440.0, 900.0);
    h.run();
    let before = h.state().run.params.get(ParamKey::MotorInertia);
    h.get_by_label("motor.inertia slider").focus();
    h.run();
    h.key_press(egui::Key::ArrowRight);
    h.run();
    let after = h.state().run.params.get(ParamKey::MotorInertia);
    let ratio = after / before;
    assert!(ratio > 1.0 && ratio < 1.1, "one arrow step: ×{ratio}");
}

/// The robot's job through the UI: pick the distance measurement, read its error in the analysis
/// panel, run the sweep over the approach speed (one run per frame) and find its points: the
/// error grows with the speed at the slow end (2·b_a·v/k_a: 3.3 µm at 5 mm/s), and the speed
/// loop is a fidelity switch of the bar.
#[test]
fn distance_measurement_and_its_approach_speed_sweep() {
    // opened as from a link (the scenario list's last entry lies below the popup's fold)
    let mut h = Harness::builder()
        .with_size(egui::vec2(1440.0, 900.0))
        .with_max_steps(64)
        .build_ui_state(
            |ui, state: &mut AppState| measbot::ui::show(ui, state),
            AppState::from_fragment("scenario=robot-distance-measurement"),
        );
    h.run();
    assert_eq!(h.state().run.scenario, Scenario::RobotDistanceMeasurement);
    let d = h.state().analysis.as_ref().unwrap().distance.clone().unwrap();
    let e = d.error_m.unwrap();
    assert!(e > 1e-6 && e < 3e-5, "error {e} m");
    h.get_by_label_contains("Sweep the approach speed").scroll_to_me();
    h.run();
    h.get_by_label_contains("Sweep the approach speed").click();
    for _ in 0..40 {
        h.step();
        if h.state().distance_sweep.as_ref().is_some_and(|s| !s.running()) {
            break;
        }
    }
    h.run();
    let sweep = h.state().distance_sweep.clone().expect("a sweep");
    assert!(sweep.failure.is_none(), "{:?}", sweep.failure);
    assert_eq!(sweep.points.len(), measbot::distance_sweep::SWEEP_POINTS);
    let (v0, m0) = &sweep.points[0];
    assert!((v0 - 0.005).abs() < 1e-9);
    let e0 = m0.error_m.unwrap();
    assert!((e0 - 2.0 * 25.0 * v0 / 75e3).abs() < 0.05 * e0, "slowest: {e0} m");
    assert!(sweep.points[1].1.error_m.unwrap() > e0, "the error grows with the speed");
    assert!(h.query_by_label_contains("oscillation part").is_some());
    // the sweep's plot exports like every plot: its SVG has the axes and one point per run
    h.get_by_label("export the distance sweep as SVG").scroll_to_me();
    h.run();
    h.get_by_label("export the distance sweep as SVG").click();
    h.run();
    assert!(h.state().requests.iter().any(|r| matches!(
        r,
        measbot::state::Request::ExportFigure { key, .. } if key == measbot::figures::DISTANCE_SWEEP
    )));
    let fig = h.state().figure(measbot::figures::DISTANCE_SWEEP).expect("the sweep's figure");
    let svg = fig.to_svg();
    assert!(
        svg.contains("approach speed v_app [mm/s]") && svg.contains("distance error [µm]"),
        "{svg}"
    );
    let measured = fig.series.iter().find(|s| s.name.starts_with("measured")).expect("measured series");
    assert_eq!(measured.points.len(), measbot::distance_sweep::SWEEP_POINTS);
    assert!((measured.points[0][1] - e0 * 1e6).abs() < 1e-9);
    h.get_by_label("Speed loop").click();
    h.run();
    h.get_by_label("off").click();
    h.run();
    // the distance measurement needs its speed loop: refused by name, the loop stays on
    assert_eq!(h.state().run.fidelity.speed_loop, measbot_sim::robot::SpeedLoop::Pi);
}

/// Every circle painted in the last frame: (centre, radius).
fn painted_circles<S>(h: &Harness<'static, S>) -> Vec<(egui::Pos2, f32)> {
    fn walk(shape: &egui::Shape, out: &mut Vec<(egui::Pos2, f32)>) {
        match shape {
            egui::Shape::Circle(c) => out.push((c.center, c.radius)),
            egui::Shape::Vec(v) => v.iter().for_each(|s| walk(s, out)),
            _ => {}
        }
    }
    let mut out = Vec::new();
    for s in &h.output().shapes {
        walk(&s.shape, &mut out);
    }
    out
}

/// Whether text `text` was painted in the last frame.
fn painted_text<S>(h: &Harness<'static, S>, text: &str) -> bool {
    fn walk(shape: &egui::Shape, text: &str) -> bool {
        match shape {
            egui::Shape::Text(t) => t.galley.text() == text,
            egui::Shape::Vec(v) => v.iter().any(|s| walk(s, text)),
            _ => false,
        }
    }
    h.output().shapes.iter().any(|s| walk(&s.shape, text))
}

/// The motor-only scenarios draw the motor alone, as their caption says: no belt disc (the
/// walk-through's motor-free-shaft still drew the belt and the large disc); the robot draws it.
#[test]
fn a_motor_only_scenario_draws_no_belt_or_disc() {
    let large = measbot::ui::animation::LARGE_DISC_RADIUS;
    for (scenario, disc) in [
        (Scenario::MotorFreeShaft, false),
        (Scenario::MotorLockedRotor, false),
        (Scenario::RobotCurrentStep, true),
    ] {
        let mut h = Harness::builder()
            .with_size(egui::vec2(1440.0, 900.0))
            .with_max_steps(64)
            .wgpu()
            .build_ui_state(|ui, state: &mut AppState| measbot::ui::show(ui, state), AppState::new(scenario));
        h.state_mut().mode = measbot::state::Mode::Scenarios;
        h.run();
        let discs = painted_circles(&h).into_iter().filter(|(_, r)| (r - large).abs() < 0.5).count();
        assert_eq!(discs > 0, disc, "{}: {discs} large discs drawn", scenario.name());
        assert_eq!(
            painted_text(&h, measbot::ui::animation::MOTOR_ALONE),
            !disc,
            "{}: the caption",
            scenario.name()
        );
        if scenario == Scenario::MotorFreeShaft {
            // and its analysis names the poles as what they are, beside Task 1's τe and τm
            assert_eq!(h.query_all_by_label_contains("1/|pole| = ").count(), 2, "the two real poles");
            assert_eq!(h.query_all_by_label_contains("1/s, τ = ").count(), 0);
            support::snapshot::save(&mut h, "scenario_motor_free_shaft");
        }
    }
}
