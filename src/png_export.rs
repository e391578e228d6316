//! PNG export on the desktop: the figure's SVG rasterized by resvg with the app's own font
//! (the subset DejaVu Sans the UI draws with), so that the PNG shows exactly what the SVG does.
//! The web lets the browser rasterize the same SVG instead (`web.rs`), which costs no wasm.

use std::sync::{Arc, OnceLock};

/// The font database: only the app's font (no system fonts are read: the same PNG everywhere).
fn fonts() -> &'static (Arc<resvg::usvg::fontdb::Database>, String) {
    static FONTS: OnceLock<(Arc<resvg::usvg::fontdb::Database>, String)> = OnceLock::new();
    FONTS.get_or_init(|| {
        let mut db = resvg::usvg::fontdb::Database::new();
        db.load_font_data(crate::ui::FALLBACK_FONT.to_vec());
        let family = db
            .faces()
            .next()
            .and_then(|f| f.families.first().map(|(name, _)| name.clone()))
            .unwrap_or_else(|| "DejaVu Sans".into());
        db.set_sans_serif_family(family.clone());
        (Arc::new(db), family)
    })
}

/// Rasterizes an SVG document at `scale` × its size (2 for a sharp print) and encodes it as PNG;
/// an SVG that does not parse or a size of zero or above 8192 px is refused with the reason.
pub fn svg_to_png(svg: &str, scale: f32) -> Result<Vec<u8>, String> {
    let (db, family) = fonts();
    let options = resvg::usvg::Options {
        fontdb: db.clone(),
        font_family: family.clone(),
        ..Default::default()
    };
    let tree = resvg::usvg::Tree::from_str(svg, &options).map_err(|e| format!("the figure's SVG did not parse: {e}"))?;
    let size = tree.size();
    let (w, h) = ((size.width() * scale).ceil() as u32, (size.height() * scale).ceil() as u32);
    if w == 0 || h == 0 || w > 8192 || h > 8192 {
        return Err(format!("a {w}×{h} px PNG is not drawn (1 to 8192 px a side)"));
    }
    let mut pixmap = resvg::tiny_skia::Pixmap::new(w, h).ok_or_else(|| format!("no {w}×{h} px image"))?;
    pixmap.fill(resvg::tiny_skia::Color::WHITE);
    resvg::render(&tree, resvg::tiny_skia::Transform::from_scale(scale, scale), &mut pixmap.as_mut());
    pixmap.encode_png().map_err(|e| format!("PNG encoding failed: {e}"))
}
