//! The web entry: starts the app on `<canvas id="measbot_canvas">`, restores the state from the
//! URL fragment, keeps the fragment in sync, offers CSV downloads, shows panics and start-up
//! failures on the page, and exposes the scripting API:
//!
//! * `window.measbot.snapshot()` → JSON string with the same keys and numbers as
//!   `measbot-cli analyse --format json` (`modes`, `time_constants`, `limits`, `states`, `solver`, …)
//!   plus `scenario`, `params`, `last`, `solve_ms`, `error`, `fragment`;
//! * `window.measbot.set(KEY, VALUE)` → `{ok: true, solve_ms}` or `{ok: false, error}`: acts like
//!   moving that slider (or switching that option) and re-simulates at once;
//! * `window.measbot.firstFrameMs`: `performance.now()` at the first drawn frame;
//! * `window.measbot.frames`: frames drawn so far; `window.measbot.frameMs`: the CPU time of the
//!   last frame whose time is known (eframe's `frame.info().cpu_usage`: logic, tessellation and
//!   paint calls), `window.measbot.frameMsOf`: that frame's number — so `set()`'s time plus the
//!   next frame's is the whole latency of a change;
//! * `window.measbot.uiMs`: the app code's share of the last frame (layout, without eframe's
//!   tessellation and paint); `snapshot().simulate_ms`: the simulation's share of `solve_ms`;
//! * `window.measbot.openAllPanels()`: opens every collapsible section of the analysis panel;
//! * `window.measbot.markForReport(KEY)`, `exportFigure(KEY, "svg" | "png")`, `saveReport()`:
//!   the plots' Report mark and export buttons and the Report button (see `install_report_api`).

use crate::app::{MeasbotApp, Platform};
use crate::state::AppState;
use measbot_sim::scenario::Scenario;
use std::cell::RefCell;
use std::rc::Rc;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

fn document() -> Option<web_sys::Document> {
    web_sys::window()?.document()
}

/// Shows a message in the page's `#error` element (and hides the loading text).
fn show_error(msg: &str) {
    web_sys::console::error_1(&JsValue::from_str(msg));
    if let Some(doc) = document() {
        if let Some(el) = doc.get_element_by_id("error") {
            el.set_text_content(Some(msg));
            let _ = el.remove_attribute("hidden");
        }
        if let Some(el) = doc.get_element_by_id("loading") {
            let _ = el.set_attribute("hidden", "");
        }
    }
}

struct Web;

/// A Blob of `text` with the MIME type `mime`.
fn text_blob(text: &str, mime: &str) -> Result<web_sys::Blob, JsValue> {
    let parts = js_sys::Array::of1(&JsValue::from_str(text));
    let opts = web_sys::BlobPropertyBag::new();
    opts.set_type(mime);
    web_sys::Blob::new_with_str_sequence_and_options(&parts, &opts)
}

/// Downloads `blob` as `file_name` (a link clicked on the page's behalf).
fn download_blob(blob: &web_sys::Blob, file_name: &str) -> Result<(), JsValue> {
    let url = web_sys::Url::create_object_url_with_blob(blob)?;
    let a: web_sys::HtmlAnchorElement = document().ok_or("no document")?.create_element("a")?.dyn_into()?;
    a.set_href(&url);
    a.set_download(file_name);
    a.click();
    web_sys::Url::revoke_object_url(&url)
}

/// PNG export: the SVG loaded as an image, drawn onto a canvas at twice its size, and the
/// canvas' PNG (`toBlob`) downloaded, all by the browser (no rasterizer in the wasm). A failure
/// after the start is written to the console.
fn svg_to_png_download(file_name: &str, svg: &str) -> Result<(), JsValue> {
    let url = web_sys::Url::create_object_url_with_blob(&text_blob(svg, "image/svg+xml")?)?;
    let img = web_sys::HtmlImageElement::new()?;
    let (image, name, source) = (img.clone(), file_name.to_string(), url.clone());
    let on_load = Closure::once(move || {
        let draw = || -> Result<(), JsValue> {
            const SCALE: f64 = 2.0;
            let canvas: web_sys::HtmlCanvasElement = document().ok_or("no document")?.create_element("canvas")?.dyn_into()?;
            let (w, h) = (image.natural_width().max(1), image.natural_height().max(1));
            canvas.set_width((f64::from(w) * SCALE) as u32);
            canvas.set_height((f64::from(h) * SCALE) as u32);
            let ctx: web_sys::CanvasRenderingContext2d = canvas.get_context("2d")?.ok_or("the browser gave no 2D canvas")?.dyn_into()?;
            ctx.set_fill_style_str("#ffffff");
            ctx.fill_rect(0.0, 0.0, f64::from(w) * SCALE, f64::from(h) * SCALE);
            ctx.scale(SCALE, SCALE)?;
            ctx.draw_image_with_html_image_element(&image, 0.0, 0.0)?;
            let file = name.clone();
            let on_blob = Closure::once(move |blob: JsValue| match blob.dyn_into::<web_sys::Blob>() {
                Ok(b) => {
                    if let Err(e) = download_blob(&b, &file) {
                        web_sys::console::error_1(&e);
                    }
                }
                Err(_) => web_sys::console::error_1(&JsValue::from_str(&format!("{file}: the canvas gave no PNG"))),
            });
            canvas.to_blob_with_type(on_blob.as_ref().unchecked_ref(), "image/png")?;
            on_blob.forget();
            Ok(())
        };
        if let Err(e) = draw() {
            web_sys::console::error_1(&e);
        }
        web_sys::Url::revoke_object_url(&source).ok();
    });
    let failed_name = file_name.to_string();
    let on_error = Closure::once(move || {
        web_sys::console::error_1(&JsValue::from_str(&format!(
            "{failed_name}: the browser could not draw the figure's SVG"
        )));
    });
    img.set_onload(Some(on_load.as_ref().unchecked_ref()));
    img.set_onerror(Some(on_error.as_ref().unchecked_ref()));
    // the image element holds the handlers as long as it may fire them
    on_load.forget();
    on_error.forget();
    img.set_src(&url);
    Ok(())
}

/// The browser storage key of what the app keeps under `key` (see [`Platform::keep`]).
fn storage_key(key: &str) -> String {
    format!("measbot.{key}")
}

/// The browser storage key of the lab answers.
pub const LAB_ANSWERS_KEY: &str = "measbot.lab.answers.json";

fn local_storage() -> Option<web_sys::Storage> {
    web_sys::window()?.local_storage().ok().flatten()
}

/// Keeps `text` in the browser's storage under `key`; a refusal (full, private mode) is said on
/// the console, naming `what`.
fn store(key: &str, text: &str, what: &str) {
    if let Some(s) = local_storage() {
        if s.set_item(key, text).is_err() {
            web_sys::console::warn_1(&JsValue::from_str(&format!("measbot: the browser refused to store {what}")));
        }
    }
}

impl Platform for Web {
    fn open_text(&self, _path: &str, done: crate::app::OpenDone) {
        let pick = || -> Result<(), JsValue> {
            let doc = document().ok_or("no document")?;
            let input: web_sys::HtmlInputElement = doc.create_element("input")?.dyn_into()?;
            input.set_type("file");
            input.set_accept(".mo,text/plain");
            let done = Rc::new(RefCell::new(Some(done)));
            let el = input.clone();
            let on_change = Closure::<dyn FnMut()>::new(move || {
                let Some(done) = done.borrow_mut().take() else { return };
                let Some(file) = el.files().and_then(|f| f.get(0)) else {
                    done(Err("no file was chosen".into()));
                    return;
                };
                let name = file.name();
                wasm_bindgen_futures::spawn_local(async move {
                    let text = wasm_bindgen_futures::JsFuture::from(file.text()).await;
                    done(match text.ok().and_then(|t| t.as_string()) {
                        Some(t) => Ok((name, t)),
                        None => Err(format!("{name}: could not be read as text")),
                    });
                });
            });
            input.set_onchange(Some(on_change.as_ref().unchecked_ref()));
            // the input lives as long as the page may still fire it
            on_change.forget();
            input.click();
            Ok(())
        };
        if let Err(e) = pick() {
            web_sys::console::error_1(&e);
        }
    }

    fn keep(&self, key: &str, text: &str) {
        store(&storage_key(key), text, key);
    }

    fn kept(&self, key: &str) -> Option<String> {
        local_storage()?.get_item(&storage_key(key)).ok().flatten()
    }

    fn save_lab_answers(&self, json: &str) {
        store(LAB_ANSWERS_KEY, json, "the lab answers");
    }

    fn restore_lab_answers(&self) -> Option<String> {
        local_storage()?.get_item(LAB_ANSWERS_KEY).ok().flatten()
    }

    fn save_text(&self, file_name: &str, mime: &str, text: &str) -> String {
        let run = || -> Result<(), JsValue> {
            let blob = text_blob(text, mime)?;
            download_blob(&blob, file_name)
        };
        match run() {
            Ok(()) => format!("downloaded {file_name}"),
            Err(e) => format!("download failed: {e:?}"),
        }
    }

    fn save_png(&self, file_name: &str, svg: &str) -> String {
        match svg_to_png_download(file_name, svg) {
            Ok(()) => format!("downloading {file_name} (the browser draws the figure's SVG)"),
            Err(e) => format!("PNG export failed: {e:?}"),
        }
    }

    fn state_changed(&self, fragment: &str) {
        if let Some(w) = web_sys::window() {
            if let Ok(h) = w.history() {
                let _ = h.replace_state_with_url(&JsValue::NULL, "", Some(&format!("#{fragment}")));
            }
        }
    }
}

fn set_prop(obj: &JsValue, key: &str, v: &JsValue) {
    let _ = js_sys::Reflect::set(obj, &JsValue::from_str(key), v);
}

fn install_api(state: Rc<RefCell<AppState>>, ctx: Rc<RefCell<Option<egui::Context>>>) -> JsValue {
    let api: JsValue = js_sys::Object::new().into();
    let s1 = state.clone();
    let snapshot = Closure::<dyn Fn() -> String>::new(move || match s1.try_borrow() {
        Ok(s) => s.snapshot_json(),
        Err(_) => "{\"error\":\"busy\"}".into(),
    });
    set_prop(&api, "snapshot", snapshot.as_ref());
    snapshot.forget();
    let ctx4 = ctx.clone();
    let s2 = state.clone();
    let set = Closure::<dyn Fn(String, JsValue) -> JsValue>::new(move |key: String, value: JsValue| {
        let out: JsValue = js_sys::Object::new().into();
        let text = value
            .as_f64()
            .map(|v| v.to_string())
            .or_else(|| value.as_string())
            .unwrap_or_default();
        let result = match s2.try_borrow_mut() {
            Ok(mut s) => s.set(&key, &text).map(|_| s.solve_ms),
            Err(_) => Err("busy: try again".into()),
        };
        match result {
            Ok(ms) => {
                set_prop(&out, "ok", &JsValue::TRUE);
                set_prop(&out, "solve_ms", &JsValue::from_f64(ms));
            }
            Err(e) => {
                set_prop(&out, "ok", &JsValue::FALSE);
                set_prop(&out, "error", &JsValue::from_str(&e));
            }
        }
        if let Some(c) = ctx.borrow().as_ref() {
            c.request_repaint();
        }
        out
    });
    set_prop(&api, "set", set.as_ref());
    set.forget();
    let ctx5 = ctx4.clone();
    let s4 = state.clone();
    let open_all = Closure::<dyn Fn() -> bool>::new(move || {
        let ok = s4.try_borrow_mut().map(|mut s| s.open_all_panels = true).is_ok();
        if let Some(c) = ctx4.borrow().as_ref() {
            c.request_repaint();
        }
        ok
    });
    set_prop(&api, "openAllPanels", open_all.as_ref());
    open_all.forget();
    install_report_api(&api, state.clone(), ctx5.clone());
    install_workbench_api(&api, state.clone(), ctx5);
    if let Some(w) = web_sys::window() {
        set_prop(&w, "measbot", &api);
        // a link edited in the address bar restores too
        let s3 = state;
        let on_hash = Closure::<dyn Fn()>::new(move || {
            let hash = web_sys::window().and_then(|w| w.location().hash().ok()).unwrap_or_default();
            if let Ok(mut s) = s3.try_borrow_mut() {
                if hash.trim_start_matches('#') != s.fragment() {
                    let base = s.base_url.clone();
                    let pinned = std::mem::take(&mut s.pinned);
                    // the workbench stays (a model the new link carries opens in it, undoably)
                    let mut workbench = std::mem::take(&mut s.workbench);
                    // and the lab guide with the student's answers
                    let lab = std::mem::take(&mut s.lab);
                    *s = AppState::from_fragment(&hash);
                    s.base_url = base;
                    s.pinned = pinned;
                    s.lab = lab;
                    if s.model_opened {
                        let text = s.workbench.text();
                        // it opened once: the message says it
                        workbench.open_text("the link's model", &text).ok();
                    }
                    s.workbench = workbench;
                }
            }
        });
        let _ = w.add_event_listener_with_callback("hashchange", on_hash.as_ref().unchecked_ref());
        on_hash.forget();
    }
    api
}

/// The figures' scripting API (for the e2e test and for scripts), doing what the plot buttons do:
///
/// * `measbot.markForReport(KEY)` → `"marked"` or `"unmarked"` (KEY: `plot:arm.position`,
///   `bode:magnitude`, `bode:phase`, `workbench:VARIABLE`), or an error naming the key;
/// * `measbot.exportFigure(KEY, "svg" | "png")` → `"requested"` (the next frame downloads it)
///   or an error;
/// * `measbot.saveReport()` → `"requested"`: the next frame downloads the report.
fn install_report_api(api: &JsValue, state: Rc<RefCell<AppState>>, ctx: Rc<RefCell<Option<egui::Context>>>) {
    use crate::figures::{is_figure_key, FigureAction, ImageFormat};
    fn act(
        state: &Rc<RefCell<AppState>>,
        ctx: &Rc<RefCell<Option<egui::Context>>>,
        f: &dyn Fn(&mut AppState) -> Result<String, String>,
    ) -> String {
        let out = match state.try_borrow_mut() {
            Ok(mut s) => f(&mut s).unwrap_or_else(|e| format!("error: {e}")),
            Err(_) => "error: busy, try again".into(),
        };
        if let Some(c) = ctx.borrow().as_ref() {
            c.request_repaint();
        }
        out
    }
    let (s, c) = (state.clone(), ctx.clone());
    let mark = Closure::<dyn Fn(String) -> String>::new(move |key: String| {
        act(&s, &c, &|st| {
            if !is_figure_key(&key) {
                return Err(format!(
                    "'{key}' is not a plot (plot:CHANNEL, bode:magnitude, bode:phase, workbench:VARIABLE)"
                ));
            }
            st.figure_action(&key, FigureAction::ToggleMark);
            Ok(if st.is_marked(&key) { "marked" } else { "unmarked" }.into())
        })
    });
    set_prop(api, "markForReport", mark.as_ref());
    mark.forget();
    let (s, c) = (state.clone(), ctx.clone());
    let export = Closure::<dyn Fn(String, String) -> String>::new(move |key: String, format: String| {
        act(&s, &c, &|st| {
            let format = match format.as_str() {
                "svg" => ImageFormat::Svg,
                "png" => ImageFormat::Png,
                other => return Err(format!("'{other}' is not an image format (svg, png)")),
            };
            if st.figure(&key).is_none() {
                return Err(format!("'{key}': there is no such plot now"));
            }
            st.figure_action(&key, FigureAction::Export(format));
            Ok("requested".into())
        })
    });
    set_prop(api, "exportFigure", export.as_ref());
    export.forget();
    let (s, c) = (state, ctx);
    let report = Closure::<dyn Fn() -> String>::new(move || {
        act(&s, &c, &|st| {
            st.requests.push(crate::state::Request::SaveReport);
            Ok("requested".into())
        })
    });
    set_prop(api, "saveReport", report.as_ref());
    report.forget();
}

/// The workbench's scripting API (for the e2e test and for scripts):
///
/// * `measbot.setMode("lab" | "workbench" | "scenarios")`;
/// * `measbot.openModel(TEXT)` → JSON: the workbench's snapshot after opening the Modelica text
///   (`open_ms`: text → document; `update_ms`: check, compose and simulate), or `{error}`;
/// * `measbot.setModelParam(COMPONENT, PARAMETER, VALUE)` → JSON snapshot or `{error}`: as the
///   parameter field does, re-checked and re-simulated at once;
/// * `measbot.workbench()` → JSON snapshot (`components`, `states`, `time_constants_s`, `ok`,
///   `errors`, `stale`, `update_ms`, `open_ms`, …);
/// * `measbot.widgetRect(NAME)` → JSON `{x, y, w, h}` in CSS pixels: where the widget was last
///   drawn ("Text view", "Modelica text"), for a script that clicks and types as a person does.
fn install_workbench_api(api: &JsValue, state: Rc<RefCell<AppState>>, ctx: Rc<RefCell<Option<egui::Context>>>) {
    fn answer(
        state: &Rc<RefCell<AppState>>,
        ctx: &Rc<RefCell<Option<egui::Context>>>,
        f: &dyn Fn(&mut AppState) -> Result<(), String>,
    ) -> String {
        let out = match state.try_borrow_mut() {
            Ok(mut s) => match f(&mut s) {
                Ok(()) => s.workbench.snapshot().to_string(),
                Err(e) => serde_json::json!({ "error": e }).to_string(),
            },
            Err(_) => serde_json::json!({ "error": "busy: try again" }).to_string(),
        };
        if let Some(c) = ctx.borrow().as_ref() {
            c.request_repaint();
        }
        out
    }
    let (s, c) = (state.clone(), ctx.clone());
    let set_mode = Closure::<dyn Fn(String) -> String>::new(move |mode: String| {
        answer(&s, &c, &|st| {
            st.mode = match mode.as_str() {
                "workbench" => crate::state::Mode::Workbench,
                "scenarios" => crate::state::Mode::Scenarios,
                "lab" => crate::state::Mode::Lab,
                other => return Err(format!("'{other}' is not a mode (lab, workbench, scenarios)")),
            };
            st.generation += 1;
            Ok(())
        })
    });
    set_prop(api, "setMode", set_mode.as_ref());
    set_mode.forget();
    let (s, c) = (state.clone(), ctx.clone());
    let open =
        Closure::<dyn Fn(String) -> String>::new(move |text: String| answer(&s, &c, &|st| st.workbench.open_text("script.mo", &text)));
    set_prop(api, "openModel", open.as_ref());
    open.forget();
    let (s, c) = (state.clone(), ctx.clone());
    let set_param = Closure::<dyn Fn(String, String, f64) -> String>::new(move |comp: String, param: String, value: f64| {
        answer(&s, &c, &|st| {
            st.workbench
                .edit(crate::workbench::Change::Model, |d| d.set_param(&comp, &param, value))
                .map(|_| ())
        })
    });
    set_prop(api, "setModelParam", set_param.as_ref());
    set_param.forget();
    let (s, c) = (state, ctx.clone());
    let snap = Closure::<dyn Fn() -> String>::new(move || answer(&s, &c, &|_| Ok(())));
    set_prop(api, "workbench", snap.as_ref());
    snap.forget();
    let rect = Closure::<dyn Fn(String) -> String>::new(move |name: String| {
        let found = ctx.borrow().as_ref().and_then(|c| crate::ui::remembered_rect(c, &name));
        match found {
            Some(r) => serde_json::json!({ "x": r.left(), "y": r.top(), "w": r.width(), "h": r.height() }).to_string(),
            None => serde_json::json!({ "error": format!("'{name}' was not drawn (the widgets that report their place: Text view, Modelica text)") }).to_string(),
        }
    });
    set_prop(api, "widgetRect", rect.as_ref());
    rect.forget();
}

/// Starts the web app.
pub fn start() {
    std::panic::set_hook(Box::new(|info| {
        show_error(&format!(
            "measbot stopped with an internal error: {info}. Reload the page; your settings are in the link."
        ))
    }));
    wasm_bindgen_futures::spawn_local(async {
        let Some(window) = web_sys::window() else { return };
        let Some(doc) = window.document() else { return };
        let Some(canvas) = doc
            .get_element_by_id("measbot_canvas")
            .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok())
        else {
            show_error("measbot: the page has no <canvas id=\"measbot_canvas\">");
            return;
        };
        let hash = window.location().hash().unwrap_or_default();
        let href = window.location().href().unwrap_or_default();
        let base = href.split('#').next().unwrap_or_default().to_string();
        let mut st = if hash.trim_start_matches('#').is_empty() {
            // a fresh page: a new student starts at the lab guide
            let mut st = AppState::new(Scenario::RobotCurrentStep);
            st.mode = crate::state::Mode::Lab;
            st
        } else {
            AppState::from_fragment(&hash)
        };
        st.base_url = base;
        let state = Rc::new(RefCell::new(st));
        let ctx_cell: Rc<RefCell<Option<egui::Context>>> = Rc::new(RefCell::new(None));
        let api = install_api(state.clone(), ctx_cell.clone());
        // The WebGL2 context eframe will find on the canvas: opaque, without the browser's
        // multisampling (egui anti-aliases its shapes itself by feathering) and without a depth
        // buffer (egui draws none). On software WebGL (SwiftShader: lab PCs without a GPU driver, virtual
        // machines, remote desktops) the default 4× MSAA framebuffer multiplies every frame's
        // fill and resolve cost. The first `getContext` fixes the attributes; eframe's own
        // `getContext("webgl2")` then returns this context.
        let attributes: JsValue = js_sys::Object::new().into();
        set_prop(&attributes, "antialias", &JsValue::FALSE);
        set_prop(&attributes, "depth", &JsValue::FALSE);
        set_prop(&attributes, "stencil", &JsValue::FALSE);
        // opaque: the page compositor then copies the canvas instead of blending it
        set_prop(&attributes, "alpha", &JsValue::FALSE);
        if canvas.get_context_with_context_options("webgl2", &attributes).is_err() {
            web_sys::console::warn_1(&JsValue::from_str(
                "measbot: could not create the WebGL2 context with its attributes; eframe tries its own",
            ));
        }
        let runner = eframe::WebRunner::new();
        let options = eframe::WebOptions {
            renderer: eframe::Renderer::Glow,
            ..Default::default()
        };
        let started = runner
            .start(
                canvas,
                options,
                Box::new(move |cc| {
                    *ctx_cell.borrow_mut() = Some(cc.egui_ctx.clone());
                    crate::ui::install_fonts(&cc.egui_ctx);
                    let mut app = MeasbotApp::new(state, Box::new(Web));
                    // a link's model that opened stays open; the autosave's versions are kept
                    app.restore_autosave();
                    app.restore_lab_answers();
                    let mut first = true;
                    app.after_frame = Some(Box::new(move |_ctx, report| {
                        set_prop(&api, "frames", &JsValue::from_f64(report.frames as f64));
                        set_prop(&api, "uiMs", &JsValue::from_f64(report.ui_ms));
                        if let Some((n, ms)) = report.previous_frame {
                            set_prop(&api, "frameMs", &JsValue::from_f64(ms));
                            set_prop(&api, "frameMsOf", &JsValue::from_f64(n as f64));
                        }
                        if first {
                            first = false;
                            let now = web_sys::window().and_then(|w| w.performance()).map(|p| p.now()).unwrap_or(0.0);
                            set_prop(&api, "firstFrameMs", &JsValue::from_f64(now));
                            if let Some(el) = document().and_then(|d| d.get_element_by_id("loading")) {
                                let _ = el.set_attribute("hidden", "");
                            }
                        }
                    }));
                    Ok(Box::new(app))
                }),
            )
            .await;
        if let Err(e) = started {
            show_error(&format!(
                "measbot could not start: it needs WebGL2, which this browser did not provide. Enable hardware acceleration or try another browser. (Details: {})",
                e.as_string().unwrap_or_else(|| format!("{e:?}"))
            ));
        }
    });
}
