//! Charts drawn with `plotters` and written as PNG, with bytes that depend on the data only.
//!
//! Text is set in a font compiled into the binary (Hack, a monospaced face shipped by the
//! `epaint_default_fonts` crate; plotters sets no kerning, which a monospaced face does not need) through plotters' `ab_glyph` renderer, so no system font is
//! looked up; the picture is drawn into a plain RGB buffer and encoded by tiny-skia, whose PNGs
//! carry no time stamp. The same data therefore gives the same bytes on every machine.

use plotters::coord::Shift;
use plotters::prelude::*;
use std::sync::OnceLock;

/// The family name charts use for text.
pub const FONT: &str = "sinar-sans";

/// Registers [`FONT`] with plotters (once per process), also as plotters' default family
/// `sans-serif`, which its axes use unless told otherwise.
pub fn register_font() -> Result<(), String> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = REGISTERED.get_or_init(|| {
        [FONT, "sans-serif"].iter().all(|family| {
            plotters::style::register_font(
                family,
                FontStyle::Normal,
                epaint_default_fonts::HACK_REGULAR,
            )
            .is_ok()
        })
    });
    if *ok {
        Ok(())
    } else {
        Err("the embedded chart font cannot be read".into())
    }
}

/// The drawing area a chart is drawn on.
pub type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// Draws a `width` × `height` picture on a white background with `draw` and encodes it as PNG.
pub fn render_png(
    width: u32,
    height: u32,
    draw: impl FnOnce(&Area) -> Result<(), String>,
) -> Result<Vec<u8>, String> {
    register_font()?;
    let mut rgb = vec![0u8; width as usize * height as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        draw(&root)?;
        root.present().map_err(|e| e.to_string())?;
    }
    let mut pixmap = tiny_skia::Pixmap::new(width, height).ok_or("an empty picture")?;
    for (pixel, colour) in pixmap
        .data_mut()
        .chunks_exact_mut(4)
        .zip(rgb.chunks_exact(3))
    {
        pixel[..3].copy_from_slice(colour);
        pixel[3] = 255;
    }
    pixmap.encode_png().map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_renders_with_the_embedded_font_and_the_same_bytes_twice() {
        let draw = |area: &Area| {
            area.draw_text(
                "collisions 123",
                &(FONT, 20).into_font().color(&BLACK),
                (10, 10),
            )
            .map_err(|e| e.to_string())
        };
        let a = render_png(200, 50, draw).unwrap();
        let b = render_png(200, 50, draw).unwrap();
        assert_eq!(a, b);
        assert_eq!(&a[1..4], b"PNG");
        let blank = render_png(200, 50, |_| Ok(())).unwrap();
        assert_ne!(a, blank, "the text must have drawn something");
    }
}
