//! Task 2 in the Scenarios mode: the Preparation 1 block diagram next to the component model
//! (`motor-block-diagram`), with the largest difference and the way to open the diagram itself.

use measbot_sim::scenario::BlockComparison;

/// The block-diagram comparison `b` of the current run; true when the student asks to open
/// the diagram itself (then [`crate::state::AppState::open_block_diagram`]).
pub fn block_diagram_ui(ui: &mut egui::Ui, b: &BlockComparison, open: Option<bool>) -> bool {
    let mut clicked = false;
    egui::CollapsingHeader::new("Block diagram vs components (Task 2)")
        .open(open)
        .default_open(true)
        .show(ui, |ui| {
            egui::Grid::new("task2").show(ui, |ui| {
                ui.label("largest |Δi|");
                ui.label(format!("{:.3e} A", b.max_current_difference_a));
                ui.end_row();
                ui.label("largest |Δω|");
                ui.label(format!("{:.3e} rad/s", b.max_speed_difference_rad_per_s));
                ui.end_row();
                ui.label("relative to the peak");
                ui.label(format!("{:.2e}", b.max_relative_difference));
                ui.end_row();
                ui.label("block-diagram solver");
                ui.label(format!("{} ({} steps)", b.solver.method, b.solver.steps));
                ui.end_row();
            });
            ui.label(egui::RichText::new(&b.explanation).small());
            if ui
                .button("Open the block diagram")
                .on_hover_text("Preparation 1's integrators, gains and sums in the workbench, compared with the component motor")
                .clicked()
            {
                clicked = true;
            }
        });
    clicked
}
