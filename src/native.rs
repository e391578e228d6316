//! The desktop entry: `measbot [--scenario NAME] [--link FRAGMENT] [--screenshot FILE.png]`.
//!
//! `--screenshot` renders the window for a few frames, saves a PNG, checks it is not blank and
//! exits (status 0 when it has content, 3 when blank): the native smoke test under Xvfb.

use crate::app::{MeasbotApp, Platform};
use crate::state::AppState;
use measbot_sim::scenario::Scenario;
use std::cell::RefCell;
use std::rc::Rc;
use std::sync::{Arc, Mutex};

struct Desktop;

/// Writes `bytes` to `file_name`; the message names the full path, or why it failed.
fn write_file(file_name: &str, bytes: &[u8]) -> String {
    match std::fs::write(file_name, bytes) {
        Ok(()) => format!("saved {}", full_path(file_name)),
        Err(e) => format!("could not save {file_name}: {e}"),
    }
}

/// Where the desktop keeps what the app keeps under `key` ([`Platform::keep`]):
/// `$XDG_DATA_HOME/measbot/KEY` (or `~/.local/share/…`); the single autosave of earlier
/// versions was `workbench-autosave.mo`.
fn kept_path(key: &str) -> Option<std::path::PathBuf> {
    let base = std::env::var_os("XDG_DATA_HOME")
        .map(std::path::PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| std::path::PathBuf::from(h).join(".local/share")))?;
    let file = if key == crate::app::autosave::LEGACY_KEY {
        "workbench-autosave.mo"
    } else {
        key
    };
    Some(base.join("measbot").join(file))
}

/// Where the desktop keeps the lab answers: next to the workbench autosave.
fn lab_answers_path() -> Option<std::path::PathBuf> {
    kept_path("lab-answers.json")
}

/// Writes `text` to `path` (creating its folder); a failure is said on stderr, naming `what`.
fn keep(path: Option<std::path::PathBuf>, text: &str, what: &str) {
    let Some(p) = path else { return };
    if let Some(dir) = p.parent() {
        std::fs::create_dir_all(dir).ok();
    }
    // written beside and renamed over: a crash while writing leaves the old one whole
    let tmp = p.with_extension("part");
    if let Err(e) = std::fs::write(&tmp, text).and_then(|()| std::fs::rename(&tmp, &p)) {
        eprintln!("measbot: could not keep {what} in {}: {e}", p.display());
    }
}

impl Platform for Desktop {
    fn open_text(&self, path: &str, done: crate::app::OpenDone) {
        let name = std::path::Path::new(path)
            .file_name()
            .map_or(path.to_string(), |n| n.to_string_lossy().into_owned());
        done(
            std::fs::read_to_string(path)
                .map(|t| (name, t))
                .map_err(|e| format!("could not open {path}: {e}")),
        );
    }

    fn keep(&self, key: &str, text: &str) {
        keep(kept_path(key), text, key);
    }

    fn kept(&self, key: &str) -> Option<String> {
        std::fs::read_to_string(kept_path(key)?).ok()
    }

    fn save_lab_answers(&self, json: &str) {
        keep(lab_answers_path(), json, "the lab answers");
    }

    fn restore_lab_answers(&self) -> Option<String> {
        std::fs::read_to_string(lab_answers_path()?).ok()
    }

    fn export_fmu(&self, file_name: &str, what: crate::app::FmuOf) -> String {
        match write_fmu(file_name, what, None) {
            Ok(()) => format!("saved {} (FMI 2.0, Model Exchange and Co-Simulation)", full_path(file_name)),
            Err(e) => format!("could not export the FMU: {e}"),
        }
    }

    fn save_png(&self, file_name: &str, svg: &str) -> String {
        match crate::png_export::svg_to_png(svg, 2.0) {
            Ok(png) => write_file(file_name, &png),
            Err(e) => format!("{file_name}: {e}"),
        }
    }

    fn save_text(&self, file_name: &str, _mime: &str, text: &str) -> String {
        write_file(file_name, text.as_bytes())
    }
}

/// The absolute path of a file just written (as given, if it cannot be resolved).
fn full_path(file_name: &str) -> String {
    std::fs::canonicalize(file_name)
        .map(|p| p.display().to_string())
        .unwrap_or_else(|_| file_name.into())
}

/// Writes the FMU of `what` to `file_name`, its binary `binary` or the built
/// `libmeasbot_fmu.so` found next to the executable (see `measbot_fmu::package::find_binary`).
pub fn write_fmu(file_name: &str, what: crate::app::FmuOf, binary: Option<&std::path::Path>) -> Result<(), String> {
    let source = match what {
        crate::app::FmuOf::Run(run) => measbot_fmu::Source::of_run(run),
        crate::app::FmuOf::Model { file_name, text, class } => measbot_fmu::Source::model(file_name, text, Some(class), &[]),
    };
    let bin = measbot_fmu::package::find_binary(binary)?;
    let bytes = std::fs::read(&bin).map_err(|e| format!("{}: cannot read: {e}", bin.display()))?;
    let fmu = measbot_fmu::fmu_archive(&source, &bytes)?;
    std::fs::write(file_name, fmu).map_err(|e| format!("cannot write {file_name}: {e}"))
}

/// Number of distinct colours in an image (a blank frame has one or two).
pub fn distinct_colours(pixels: &[egui::Color32]) -> usize {
    let mut v: Vec<u32> = pixels.iter().map(|c| u32::from_le_bytes(c.to_array())).collect();
    v.sort_unstable();
    v.dedup();
    v.len()
}

fn write_png(path: &str, img: &egui::ColorImage) -> Result<(), String> {
    let file = std::fs::File::create(path).map_err(|e| format!("{path}: {e}"))?;
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), img.size[0] as u32, img.size[1] as u32);
    enc.set_color(png::ColorType::Rgba);
    enc.set_depth(png::BitDepth::Eight);
    let mut w = enc.write_header().map_err(|e| e.to_string())?;
    let data: Vec<u8> = img.pixels.iter().flat_map(|c| c.to_array()).collect();
    w.write_image_data(&data).map_err(|e| e.to_string())
}

/// Runs the desktop app; returns the process exit status.
pub fn run() -> std::process::ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut scenario = Scenario::RobotCurrentStep;
    let mut link = None;
    let mut screenshot = None;
    let mut open = None;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--scenario" => match it.next().map(|s| Scenario::parse(s)) {
                Some(Ok(s)) => scenario = s,
                Some(Err(e)) => {
                    eprintln!("measbot: {e}");
                    return std::process::ExitCode::from(2);
                }
                None => {
                    eprintln!("measbot: --scenario needs a name");
                    return std::process::ExitCode::from(2);
                }
            },
            "--link" => link = it.next().cloned(),
            "--screenshot" => screenshot = it.next().cloned(),
            "--open" => match it.next() {
                Some(p) => open = Some(p.clone()),
                None => {
                    eprintln!("measbot: --open needs a Modelica file");
                    return std::process::ExitCode::from(2);
                }
            },
            "--help" | "-h" => {
                println!("measbot [--scenario NAME] [--link 'scenario=…&key=value…'] [--open FILE.mo] [--screenshot FILE.png]");
                return std::process::ExitCode::SUCCESS;
            }
            other => {
                eprintln!("measbot: unknown option '{other}' (see --help)");
                return std::process::ExitCode::from(2);
            }
        }
    }
    let fresh = link.is_none() && open.is_none() && !args.iter().any(|a| a == "--scenario");
    let state = match &link {
        Some(l) => AppState::from_fragment(l),
        None => AppState::new(scenario),
    };
    let mut state = state;
    if fresh {
        // a plain start: a new student starts at the lab guide
        state.mode = crate::state::Mode::Lab;
    }
    if let Some(path) = &open {
        let text = match std::fs::read_to_string(path) {
            Ok(t) => t,
            Err(e) => {
                eprintln!("measbot: {path}: {e}");
                return std::process::ExitCode::from(2);
            }
        };
        match measbot_sim::workbench::Document::open(&text) {
            Ok(doc) => {
                state.workbench = crate::workbench::WorkbenchState::new(doc);
                state.workbench.path_text = path.clone();
                state.mode = crate::state::Mode::Workbench;
                state.model_opened = true;
            }
            Err(e) => {
                eprintln!("measbot: {path}: {e}");
                return std::process::ExitCode::from(2);
            }
        }
    }
    let state = Rc::new(RefCell::new(state));
    let outcome: Arc<Mutex<Option<Result<usize, String>>>> = Arc::new(Mutex::new(None));
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1440.0, 900.0])
            .with_title("measbot — measurement robot simulator"),
        ..Default::default()
    };
    let out2 = outcome.clone();
    let result = eframe::run_native(
        "measbot",
        options,
        Box::new(move |_cc| {
            let mut app = MeasbotApp::new(state, Box::new(Desktop));
            // a model the start opened stays open; the autosave's versions are kept
            app.restore_autosave();
            app.restore_lab_answers();
            if let Some(path) = screenshot {
                let mut frames = 0u32;
                let captured: Arc<Mutex<Option<Arc<egui::ColorImage>>>> = Arc::new(Mutex::new(None));
                let mut requested = false;
                app.after_frame = Some(Box::new(move |ctx: &egui::Context, _report| {
                    frames += 1;
                    ctx.request_repaint();
                    if frames == 20 && !requested {
                        requested = true;
                        let c = captured.clone();
                        ctx.request_screenshot(move |img| *c.lock().unwrap() = Some(img));
                    }
                    let img = captured.lock().unwrap().take();
                    if let Some(img) = img {
                        let res = write_png(&path, &img).map(|_| distinct_colours(&img.pixels));
                        *out2.lock().unwrap() = Some(res);
                        ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                    }
                    if frames > 600 {
                        *out2.lock().unwrap() = Some(Err("no screenshot after 600 frames".into()));
                        ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                    }
                }));
            }
            Ok(Box::new(app))
        }),
    );
    if let Err(e) = result {
        eprintln!("measbot: could not open a window: {e}");
        return std::process::ExitCode::from(1);
    }
    let taken = outcome.lock().unwrap().take();
    match taken {
        None => std::process::ExitCode::SUCCESS,
        Some(Ok(colours)) => {
            println!("screenshot saved: {colours} distinct colours");
            if colours > 16 {
                std::process::ExitCode::SUCCESS
            } else {
                eprintln!("measbot: the window looks blank ({colours} colours)");
                std::process::ExitCode::from(3)
            }
        }
        Some(Err(e)) => {
            eprintln!("measbot: screenshot failed: {e}");
            std::process::ExitCode::from(3)
        }
    }
}
