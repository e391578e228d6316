//! What a UI test's window looks like, rendered to a PNG to look at (Mesa's software renderer).
#![allow(dead_code)]

use egui_kittest::Harness;

/// Renders `h`'s window to `$CARGO_TARGET_TMPDIR/<name>.png` and checks it is not blank; on a
/// machine without a renderer it says so and skips.
pub fn save<S>(h: &mut Harness<'_, S>, name: &str) {
    match h.render() {
        Ok(image) => {
            let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("{name}.png"));
            if let Err(e) = image.save(&path) {
                panic!("{}: {e}", path.display());
            }
            let first = *image.get_pixel(0, 0);
            assert!(image.pixels().any(|p| *p != first), "{name}: the rendered window is blank");
            println!("screenshot: {}", path.display());
        }
        Err(e) => println!("no renderer on this machine, screenshot {name} skipped: {e}"),
    }
}
