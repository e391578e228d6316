//! Figures and report through the UI: the plots' SVG and PNG buttons, the "report" marks and
//! the Report button, clicked by their labels; the exported SVG carries the axis labels with
//! units and finite paths, the PNG (the desktop's resvg path) decodes and is not blank, and the
//! report carries the marked figures.

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use measbot::figures::{plot_key, ImageFormat, BODE_MAGNITUDE};
use measbot::state::{AppState, Request};
use measbot_sim::scenario::Scenario;

fn harness() -> Harness<'static, AppState> {
    harness_of_height(900.0)
}

fn harness_of_height(height: f32) -> Harness<'static, AppState> {
    Harness::builder()
        .with_size(egui::vec2(1440.0, height))
        .with_step_dt(1.0 / 60.0)
        .with_max_steps(64)
        .build_ui_state(
            |ui, state: &mut AppState| measbot::ui::show(ui, state),
            AppState::new(Scenario::RobotCurrentStep),
        )
}

/// Every number in the `d` attributes of the SVG's paths.
fn path_numbers(svg: &str) -> Vec<f64> {
    svg.split("<path d=\"")
        .skip(1)
        .flat_map(|p| {
            p[..p.find('"').unwrap_or(0)]
                .split([' ', ',', 'M', 'L'])
                .filter(|t| !t.is_empty())
                .map(|t| t.parse::<f64>().unwrap_or(f64::NAN))
                .collect::<Vec<_>>()
        })
        .collect()
}

/// The export request the last click left, by key and format.
fn exported(h: &Harness<'static, AppState>) -> Option<(String, ImageFormat)> {
    h.state().requests.iter().rev().find_map(|r| match r {
        Request::ExportFigure { key, format } => Some((key.clone(), *format)),
        _ => None,
    })
}

#[test]
fn the_svg_button_exports_what_the_plot_shows() {
    let mut h = harness();
    h.run();
    h.get_by_label("Pin as baseline").click();
    h.run();
    h.get_by_label("export spring.force as SVG").click();
    h.run();
    let (key, format) = exported(&h).expect("the click asks the platform for an export");
    assert_eq!((key.as_str(), format), ("plot:spring.force", ImageFormat::Svg));
    let svg = h.state().figure(&key).unwrap().to_svg();
    assert!(
        svg.contains(">time [s]</text>") && svg.contains(">spring.force [N]</text>"),
        "axis labels with units"
    );
    assert!(svg.contains(">baseline 1: defaults</text>"), "the pinned baseline is in the legend");
    assert!(svg.contains(">spring.force (live)</text>"));
    let nums = path_numbers(&svg);
    assert!(
        nums.len() > 1000 && nums.iter().all(|v| v.is_finite()),
        "{} coordinates, all finite",
        nums.len()
    );
    assert_eq!(
        h.state().figure_file_name(&key, format),
        "measbot-robot-current-step-spring.force.svg"
    );
}

#[test]
fn the_png_button_s_image_decodes_and_is_not_blank() {
    let mut h = harness();
    h.run();
    h.get_by_label("export arm.position as PNG").click();
    h.run();
    let (key, format) = exported(&h).expect("the click asks for an export");
    assert_eq!((key.as_str(), format), ("plot:arm.position", ImageFormat::Png));
    let figure = h.state().figure(&key).unwrap();
    let png = measbot::png_export::svg_to_png(&figure.to_svg(), 2.0).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let decoder = png::Decoder::new(std::io::Cursor::new(png));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let (w, h_px) = (info.width as usize, info.height as usize);
    assert_eq!((w, h_px), (1600, 840), "twice the figure's 800×420");
    let bpp = info.line_size / w;
    let luminance: Vec<f64> = buf[..info.buffer_size()]
        .chunks(bpp)
        .map(|p| 0.299 * f64::from(p[0]) + 0.587 * f64::from(p[1]) + 0.114 * f64::from(p[2]))
        .collect();
    let mean = luminance.iter().sum::<f64>() / luminance.len() as f64;
    let variance = luminance.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / luminance.len() as f64;
    assert!(variance > 50.0, "not one colour: luminance variance {variance}");
    // the live trace's colour is there, and the x-axis label under the plot is drawn as text:
    // dark pixels in the band of its baseline (12 px above the bottom, ×2), centred
    let live = measbot_sim::report::figure::LIVE_RGB;
    let trace = buf[..info.buffer_size()]
        .chunks(bpp)
        .filter(|p| (0..3).map(|i| (i32::from(p[i]) - i32::from(live[i])).abs()).sum::<i32>() < 40)
        .count();
    assert!(trace > 2000, "{trace} pixels of the live trace's colour");
    let dark_in_label = (h_px - 40..h_px - 16)
        .flat_map(|y| (w / 2 - 80..w / 2 + 80).map(move |x| (x, y)))
        .filter(|&(x, y)| luminance[y * w + x] < 110.0)
        .count();
    assert!(dark_in_label > 100, "the axis label is rendered: {dark_in_label} dark pixels");
    assert!(measbot::png_export::svg_to_png("<svg", 2.0).unwrap_err().contains("did not parse"));
}

#[test]
fn marked_plots_go_into_the_report() {
    let mut h = harness();
    h.state_mut().open_all_panels = true;
    h.run();
    h.get_by_label("mark motor.speed for the report").click();
    h.run();
    // the Bode plot is at the end of the analysis panel: scroll it into view
    h.get_by_label("export Bode magnitude as SVG").scroll_to_me();
    h.run();
    h.get_by_label("export Bode magnitude as SVG").click();
    h.run();
    assert_eq!(exported(&h).map(|e| e.0), Some(BODE_MAGNITUDE.to_string()));
    h.get_by_label("mark Bode magnitude for the report").click();
    h.run();
    assert_eq!(h.state().report_marks, vec![plot_key("motor.speed"), BODE_MAGNITUDE.to_string()]);
    h.get_by_label("Report").click();
    h.run();
    assert!(h.state().requests.contains(&Request::SaveReport));
    let html = h.state().report_html();
    assert_eq!(html.matches("<svg").count(), 2);
    assert!(html.contains(">motor.speed [rad/s]</text>") && html.contains(">|G| [dB]</text>"));
    assert!(h.state().fragment().contains("report=plot:motor.speed,bode:magnitude"));
    // unmarking takes it out again
    h.get_by_label("mark motor.speed for the report").click();
    h.run();
    assert_eq!(h.state().report_marks, vec![BODE_MAGNITUDE.to_string()]);
}
