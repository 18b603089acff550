//! Charts drawn with `plotters` and written as PNG or SVG, with bytes that depend on the data
//! only. Every picture of the lab (learning curves, a sweep's box plots) is drawn here.
//!
//! Text is set in a font compiled into the binary (Hack, a monospaced face shipped by the
//! `epaint_default_fonts` crate; plotters sets no kerning, which a monospaced face does not
//! need) through plotters' `ab_glyph` renderer, so no system font is looked up; the picture is
//! drawn into a plain RGB buffer and encoded by tiny-skia, whose PNGs carry no time stamp. The
//! same data therefore gives the same bytes on every machine. An SVG names the font instead of
//! embedding it, with generic fallbacks, since its text is laid out by whoever shows it.

use plotters::coord::Shift;
use plotters::prelude::*;
use std::sync::OnceLock;

/// The family name charts use for text. It doubles as the SVG's CSS font list, so a viewer
/// without Hack still picks a monospaced face of about the widths the layout assumed.
pub const FONT: &str = "Hack, DejaVu Sans Mono, monospace";

/// Blue for collisions, yellow for attractive contacts and red for monotonies, as in the
/// thesis's learning graphic; the yellow is darkened so it reads on white.
pub const COLLISIONS: RGBColor = RGBColor(20, 60, 220);
/// Yellow for attractive contacts.
pub const ATTRACTIVE: RGBColor = RGBColor(215, 165, 0);
/// Red for monotonies.
pub const MONOTONY: RGBColor = RGBColor(220, 20, 20);
/// Grid lines and secondary marks.
pub const GRID: RGBColor = RGBColor(225, 225, 225);
/// Grey for secondary marks: the phase-start lines and their names.
pub const MUTED: RGBColor = RGBColor(110, 110, 110);

/// Registers [`FONT`] with plotters (once per process), also as plotters' default family
/// `sans-serif`, which its axes and legends use unless told otherwise.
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

/// The drawing area a chart is drawn on, for either backend.
pub type Area<DB> = DrawingArea<DB, Shift>;

/// A plotters error as the message the lab reports.
pub fn drawing_error<E: std::error::Error + Send + Sync>(error: DrawingAreaErrorKind<E>) -> String {
    error.to_string()
}

/// Draws a `width` × `height` picture on a white background with `draw` and encodes it as PNG.
pub fn render_png(
    width: u32,
    height: u32,
    draw: impl FnOnce(&Area<BitMapBackend>) -> Result<(), String>,
) -> Result<Vec<u8>, String> {
    register_font()?;
    let mut rgb = vec![0u8; width as usize * height as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(drawing_error)?;
        draw(&root)?;
        root.present().map_err(drawing_error)?;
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

/// Draws a `width` × `height` picture on a white background with `draw` as an SVG document.
pub fn render_svg(
    width: u32,
    height: u32,
    draw: impl FnOnce(&Area<SVGBackend>) -> Result<(), String>,
) -> Result<String, String> {
    // The layout measures text with the embedded font, as for a PNG.
    register_font()?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(drawing_error)?;
        draw(&root)?;
        root.present().map_err(drawing_error)?;
    }
    Ok(svg)
}

#[cfg(test)]
// A backend borrows its buffer, so `draw` must accept any borrow; the generic `text` named as
// a function fixes one, and only a closure around it is general enough.
#[expect(clippy::redundant_closure)]
mod tests {
    use super::*;

    fn text<DB: DrawingBackend>(area: &Area<DB>) -> Result<(), String> {
        area.draw_text(
            "collisions 123",
            &(FONT, 20).into_font().color(&BLACK),
            (10, 10),
        )
        .map_err(drawing_error)
    }

    #[test]
    fn text_renders_with_the_embedded_font_and_the_same_bytes_twice() {
        let a = render_png(200, 50, |a| text(a)).unwrap();
        let b = render_png(200, 50, |a| text(a)).unwrap();
        assert_eq!(a, b);
        assert_eq!(&a[1..4], b"PNG");
        let blank = render_png(200, 50, |_| Ok(())).unwrap();
        assert_ne!(a, blank, "the text must have drawn something");
    }

    #[test]
    fn svg_keeps_text_as_text_with_fallback_fonts() {
        let a = render_svg(200, 50, |a| text(a)).unwrap();
        assert_eq!(a, render_svg(200, 50, |a| text(a)).unwrap());
        assert!(a.starts_with("<svg"), "{a}");
        assert!(a.contains("collisions 123"), "{a}");
        assert!(a.contains(&format!("font-family=\"{FONT}\"")), "{a}");
    }
}
