//! The analysis panel's "State space (Preparation 1)" section: A, B, C, D of the current
//! configuration as labelled grids (x₁…, u₁…, y₁… with a legend of names and units, 4
//! significant digits, every entry's meaning on hover), the operating point when linearised,
//! and buttons copying the whole state space as text, MATLAB or NumPy.

use measbot_sim::analysis::state_space::{entry_text, StateSpace, Variable};

/// `x` with the index k + 1 as subscript digits (`x₁₂`).
fn sub(symbol: &str, k: usize) -> String {
    let digits: String = (k + 1)
        .to_string()
        .chars()
        .map(|c| char::from_u32(0x2080 + c.to_digit(10).unwrap_or(0)).unwrap_or(c))
        .collect();
    format!("{symbol}{digits}")
}

fn label(v: &Variable) -> String {
    format!("{} [{}]", v.name, v.unit)
}

/// One matrix with entries `entry(r, j)`: rows `rows` (symbol, variables), columns `cols`, only
/// the rows in `keep`.
fn matrix_ui(
    ui: &mut egui::Ui,
    name: &str,
    entry: impl Fn(usize, usize) -> f64,
    rows: (&str, &[Variable]),
    cols: (&str, &[Variable]),
    keep: &[usize],
) {
    ui.label(egui::RichText::new(format!("{name} ({}×{})", keep.len(), cols.1.len())).strong());
    if keep.is_empty() || cols.1.is_empty() {
        ui.label(egui::RichText::new("(empty)").weak());
        return;
    }
    super::sideways(ui, &format!("ss_scroll_{name}"), |ui| {
        egui::Grid::new(format!("ss_{name}"))
            .striped(true)
            .spacing([6.0, 1.0])
            .show(ui, |ui| {
                ui.label("");
                for (j, v) in cols.1.iter().enumerate() {
                    ui.label(egui::RichText::new(sub(cols.0, j)).size(12.0).strong())
                        .on_hover_text(label(v));
                }
                ui.end_row();
                for &r in keep {
                    let rv = &rows.1[r];
                    ui.label(egui::RichText::new(sub(rows.0, r)).size(12.0).strong())
                        .on_hover_text(label(rv));
                    for (j, cv) in cols.1.iter().enumerate() {
                        let v = entry(r, j);
                        let text = egui::RichText::new(entry_text(v)).monospace().size(11.0);
                        let text = if v == 0.0 { text.weak() } else { text };
                        ui.label(text).on_hover_text(format!(
                            "{name}[{}, {}] = ∂{}/∂{} = {v:e}\nrow: {}\ncolumn: {}",
                            r + 1,
                            j + 1,
                            sub(rows.0, r),
                            sub(cols.0, j).trim_start_matches('ẋ'),
                            label(rv),
                            label(cv)
                        ));
                    }
                    ui.end_row();
                }
            });
        // room for the scroll bar under the last row
        ui.add_space(8.0);
    });
}

/// The section's contents for a computed state space; `shown` are the plotted channels (C and D
/// show their rows unless "all outputs" is ticked).
pub fn show(ui: &mut egui::Ui, ss: &StateSpace, shown: &[&str]) {
    // wrap at the visible width: a wider widget above (a long row of the modes grid) widens the
    // panel's layout width beyond what the panel shows
    let visible = ui.clip_rect().right() - ui.max_rect().left();
    if visible > 120.0 && visible < ui.available_width() {
        ui.set_max_width(visible);
    }
    ui.add(egui::Label::new(egui::RichText::new(ss.form()).weak()).wrap());
    if let Some(op) = &ss.operating_point {
        ui.add(egui::Label::new(egui::RichText::new(format!("Operating point: {}", op.why)).small()).wrap());
    }
    let op = ss.operating_point.as_ref();
    super::sideways(ui, "ss_scroll_legend", |ui| {
        egui::Grid::new("ss_legend").spacing([6.0, 1.0]).show(ui, |ui| {
            let rows = |ui: &mut egui::Ui, symbol: &str, vars: &[Variable], values: Option<&[f64]>, notes: Option<&[String]>| {
                for (k, v) in vars.iter().enumerate() {
                    ui.label(egui::RichText::new(sub(symbol, k)).strong());
                    let r = ui.label(&v.name);
                    if let Some(n) = notes.and_then(|n| n.get(k)) {
                        r.on_hover_text(n);
                    }
                    ui.label(format!("[{}]", v.unit));
                    match values {
                        Some(x) => ui.label(egui::RichText::new(format!("{}₀ = {}", symbol, entry_text(x[k]))).small()),
                        None => ui.label(""),
                    };
                    ui.end_row();
                }
            };
            rows(ui, "x", &ss.states, op.map(|o| o.states.as_slice()), None);
            rows(ui, "u", &ss.inputs, op.map(|o| o.inputs.as_slice()), Some(&ss.input_descriptions));
        })
    });
    let id = ui.make_persistent_id("state_space_all_outputs");
    let mut all = ui.data(|d| d.get_temp::<bool>(id)).unwrap_or(false);
    ui.checkbox(&mut all, "all outputs (else the plotted channels)");
    ui.data_mut(|d| d.insert_temp(id, all));
    let keep_y: Vec<usize> = (0..ss.outputs.len())
        .filter(|&k| all || shown.contains(&ss.outputs[k].name.as_str()))
        .collect();
    super::sideways(ui, "ss_scroll_outputs", |ui| {
        egui::Grid::new("ss_outputs").spacing([6.0, 1.0]).show(ui, |ui| {
            for &k in &keep_y {
                ui.label(egui::RichText::new(sub("y", k)).strong());
                ui.label(&ss.outputs[k].name);
                ui.label(format!("[{}]", ss.outputs[k].unit));
                ui.end_row();
            }
        })
    });
    let all_x: Vec<usize> = (0..ss.states.len()).collect();
    matrix_ui(ui, "A", |r, j| ss.a[(r, j)], ("ẋ", &ss.states), ("x", &ss.states), &all_x);
    matrix_ui(ui, "B", |r, j| ss.b[(r, j)], ("ẋ", &ss.states), ("u", &ss.inputs), &all_x);
    matrix_ui(ui, "C", |r, j| ss.c[(r, j)], ("y", &ss.outputs), ("x", &ss.states), &keep_y);
    matrix_ui(ui, "D", |r, j| ss.d[(r, j)], ("y", &ss.outputs), ("u", &ss.inputs), &keep_y);
    ui.add(egui::Label::new(egui::RichText::new("The buttons copy A, B, C, D with every output, names and units.").small()).wrap());
    ui.horizontal_wrapped(|ui| {
        if ui.button("Copy as text").clicked() {
            ui.ctx().copy_text(ss.to_text());
        }
        if ui.button("Copy as MATLAB").clicked() {
            ui.ctx().copy_text(ss.to_matlab());
        }
        if ui.button("Copy as NumPy").clicked() {
            ui.ctx().copy_text(ss.to_numpy());
        }
    });
}
