//! Contact sheets: many rooms side by side, each drawn by `sinar-render` in the thesis's
//! colours (ch. 3.6) with its name underneath, to see at a glance what a family draws.
//!
//! Names are written with a small built-in 5×7 pixel font (lower-case letters, digits and a
//! few signs), so that the crate needs no font files and the picture is the same everywhere.

use crate::error::RoomsError;
use crate::room::GeneratedRoom;
use sinar_render::{RenderOptions, render_environment};
use std::path::Path;
use tiny_skia::{Color, Paint, Pixmap, PixmapPaint, Rect, Transform};

/// Room picture size in a tile, in pixels.
const THUMB: (u32, u32) = (360, 270);
/// Height of the label band under each picture.
const LABEL: u32 = 24;
const PAD: u32 = 8;
/// Font pixels per screen pixel.
const SCALE: f32 = 2.0;

/// Writes a PNG of `rooms` in a grid of `columns`, each with its name (atomically).
pub fn contact_sheet(
    rooms: &[GeneratedRoom],
    columns: usize,
    path: &Path,
) -> Result<(), RoomsError> {
    let columns = columns.clamp(1, rooms.len().max(1));
    let rows = rooms.len().div_ceil(columns).max(1);
    let tile = (THUMB.0 + PAD, THUMB.1 + LABEL + PAD);
    let (w, h) = (columns as u32 * tile.0 + PAD, rows as u32 * tile.1 + PAD);
    let mut sheet = Pixmap::new(w, h)
        .ok_or_else(|| RoomsError::Render(format!("a {w} x {h} sheet is too large")))?;
    sheet.fill(Color::from_rgba8(235, 235, 235, 255));
    for (k, room) in rooms.iter().enumerate() {
        let (x0, y0) = (
            PAD + (k % columns) as u32 * tile.0,
            PAD + (k / columns) as u32 * tile.1,
        );
        let [rw, rh] = room.environment.size();
        let margin = 5.0;
        let k_px = (THUMB.0 as f64 / (rw + 2.0 * margin)).min(THUMB.1 as f64 / (rh + 2.0 * margin));
        let scene = render_environment(
            &room.environment,
            RenderOptions {
                pixels_per_unit: k_px,
                margin,
            },
        )
        .map_err(|e| RoomsError::Render(e.to_string()))?;
        let pic = scene.pixmap();
        let dx = x0 + (THUMB.0 - pic.width().min(THUMB.0)) / 2;
        let dy = y0 + (THUMB.1 - pic.height().min(THUMB.1)) / 2;
        sheet.draw_pixmap(
            dx as i32,
            dy as i32,
            pic.as_ref(),
            &PixmapPaint::default(),
            Transform::identity(),
            None,
        );
        text(
            &mut sheet,
            &room.name,
            x0 as f32 + 2.0,
            (y0 + THUMB.1 + 5) as f32,
        );
    }
    let bytes = sheet
        .encode_png()
        .map_err(|e| RoomsError::Render(e.to_string()))?;
    atomic_file::write_atomic(path, &bytes).map_err(|e| RoomsError::Io {
        path: path.display().to_string(),
        message: format!("cannot write the contact sheet: {e}"),
    })
}

fn text(pix: &mut Pixmap, s: &str, x: f32, y: f32) {
    let mut paint = Paint::default();
    paint.set_color(Color::BLACK);
    for (n, ch) in s.chars().enumerate() {
        let rows = glyph(ch.to_ascii_lowercase());
        let gx = x + n as f32 * 6.0 * SCALE;
        for (r, bits) in rows.iter().enumerate() {
            for c in 0..5 {
                if bits & (0b10000 >> c) != 0
                    && let Some(rect) =
                        Rect::from_xywh(gx + c as f32 * SCALE, y + r as f32 * SCALE, SCALE, SCALE)
                {
                    pix.fill_rect(rect, &paint, Transform::identity(), None);
                }
            }
        }
    }
}

/// A 5×7 glyph, one row per byte, the leftmost pixel in bit 4.
fn glyph(c: char) -> [u8; 7] {
    match c {
        '0' => [0x0e, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0e],
        '1' => [0x04, 0x0c, 0x04, 0x04, 0x04, 0x04, 0x0e],
        '2' => [0x0e, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1f],
        '3' => [0x1e, 0x01, 0x01, 0x0e, 0x01, 0x01, 0x1e],
        '4' => [0x02, 0x06, 0x0a, 0x12, 0x1f, 0x02, 0x02],
        '5' => [0x1f, 0x10, 0x1e, 0x01, 0x01, 0x11, 0x0e],
        '6' => [0x06, 0x08, 0x10, 0x1e, 0x11, 0x11, 0x0e],
        '7' => [0x1f, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08],
        '8' => [0x0e, 0x11, 0x11, 0x0e, 0x11, 0x11, 0x0e],
        '9' => [0x0e, 0x11, 0x11, 0x0f, 0x01, 0x02, 0x0c],
        'a' => [0x00, 0x00, 0x0e, 0x01, 0x0f, 0x11, 0x0f],
        'b' => [0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x1e],
        'c' => [0x00, 0x00, 0x0e, 0x10, 0x10, 0x11, 0x0e],
        'd' => [0x01, 0x01, 0x0d, 0x13, 0x11, 0x11, 0x0f],
        'e' => [0x00, 0x00, 0x0e, 0x11, 0x1f, 0x10, 0x0e],
        'f' => [0x06, 0x09, 0x08, 0x1c, 0x08, 0x08, 0x08],
        'g' => [0x00, 0x0f, 0x11, 0x11, 0x0f, 0x01, 0x0e],
        'h' => [0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x11],
        'i' => [0x04, 0x00, 0x0c, 0x04, 0x04, 0x04, 0x0e],
        'j' => [0x02, 0x00, 0x06, 0x02, 0x02, 0x12, 0x0c],
        'k' => [0x10, 0x10, 0x12, 0x14, 0x18, 0x14, 0x12],
        'l' => [0x0c, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0e],
        'm' => [0x00, 0x00, 0x1a, 0x15, 0x15, 0x11, 0x11],
        'n' => [0x00, 0x00, 0x16, 0x19, 0x11, 0x11, 0x11],
        'o' => [0x00, 0x00, 0x0e, 0x11, 0x11, 0x11, 0x0e],
        'p' => [0x00, 0x00, 0x1e, 0x11, 0x1e, 0x10, 0x10],
        'q' => [0x00, 0x00, 0x0d, 0x13, 0x0f, 0x01, 0x01],
        'r' => [0x00, 0x00, 0x16, 0x19, 0x10, 0x10, 0x10],
        's' => [0x00, 0x00, 0x0e, 0x10, 0x0e, 0x01, 0x1e],
        't' => [0x08, 0x08, 0x1c, 0x08, 0x08, 0x09, 0x06],
        'u' => [0x00, 0x00, 0x11, 0x11, 0x11, 0x13, 0x0d],
        'v' => [0x00, 0x00, 0x11, 0x11, 0x11, 0x0a, 0x04],
        'w' => [0x00, 0x00, 0x11, 0x11, 0x15, 0x15, 0x0a],
        'x' => [0x00, 0x00, 0x11, 0x0a, 0x04, 0x0a, 0x11],
        'y' => [0x00, 0x00, 0x11, 0x11, 0x0f, 0x01, 0x0e],
        'z' => [0x00, 0x00, 0x1f, 0x02, 0x04, 0x08, 0x1f],
        '-' => [0x00, 0x00, 0x00, 0x1f, 0x00, 0x00, 0x00],
        '_' => [0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1f],
        '.' => [0x00, 0x00, 0x00, 0x00, 0x00, 0x0c, 0x0c],
        ' ' => [0; 7],
        _ => [0x1f, 0x11, 0x11, 0x11, 0x11, 0x11, 0x1f],
    }
}
