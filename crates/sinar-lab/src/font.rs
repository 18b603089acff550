//! A tiny embedded 5×7 bitmap font, because tiny-skia draws shapes but no text.
//!
//! Each glyph is seven rows of five pixels; a lit pixel is drawn as a filled square of `scale`
//! device pixels, so text is crisp at any integer scale. Lower-case letters are drawn with the
//! upper-case glyphs (small caps read well at plot sizes and halve the table); characters
//! without a glyph are drawn as a hollow box so missing ones are visible, not silent.

use tiny_skia::{Color, Paint, Pixmap, Rect, Transform};

/// Glyph width and height in font pixels.
pub const GLYPH_WIDTH: u32 = 5;
pub const GLYPH_HEIGHT: u32 = 7;
/// Font pixels between glyphs.
pub const SPACING: u32 = 1;

/// Rows of a glyph, top to bottom; `#` is lit.
fn glyph_rows(c: char) -> Option<[&'static str; 7]> {
    let rows = match c.to_ascii_uppercase() {
        '0' => [
            " ### ", "#   #", "#  ##", "# # #", "##  #", "#   #", " ### ",
        ],
        '1' => [
            "  #  ", " ##  ", "  #  ", "  #  ", "  #  ", "  #  ", " ### ",
        ],
        '2' => [
            " ### ", "#   #", "    #", "   # ", "  #  ", " #   ", "#####",
        ],
        '3' => [
            "#####", "   # ", "  #  ", "   # ", "    #", "#   #", " ### ",
        ],
        '4' => [
            "   # ", "  ## ", " # # ", "#  # ", "#####", "   # ", "   # ",
        ],
        '5' => [
            "#####", "#    ", "#### ", "    #", "    #", "#   #", " ### ",
        ],
        '6' => [
            "  ## ", " #   ", "#    ", "#### ", "#   #", "#   #", " ### ",
        ],
        '7' => [
            "#####", "    #", "   # ", "  #  ", " #   ", " #   ", " #   ",
        ],
        '8' => [
            " ### ", "#   #", "#   #", " ### ", "#   #", "#   #", " ### ",
        ],
        '9' => [
            " ### ", "#   #", "#   #", " ####", "    #", "   # ", " ##  ",
        ],
        'A' => [
            " ### ", "#   #", "#   #", "#####", "#   #", "#   #", "#   #",
        ],
        'B' => [
            "#### ", "#   #", "#   #", "#### ", "#   #", "#   #", "#### ",
        ],
        'C' => [
            " ### ", "#   #", "#    ", "#    ", "#    ", "#   #", " ### ",
        ],
        'D' => [
            "###  ", "#  # ", "#   #", "#   #", "#   #", "#  # ", "###  ",
        ],
        'E' => [
            "#####", "#    ", "#    ", "#### ", "#    ", "#    ", "#####",
        ],
        'F' => [
            "#####", "#    ", "#    ", "#### ", "#    ", "#    ", "#    ",
        ],
        'G' => [
            " ### ", "#   #", "#    ", "# ###", "#   #", "#   #", " ####",
        ],
        'H' => [
            "#   #", "#   #", "#   #", "#####", "#   #", "#   #", "#   #",
        ],
        'I' => [
            " ### ", "  #  ", "  #  ", "  #  ", "  #  ", "  #  ", " ### ",
        ],
        'J' => [
            "  ###", "   # ", "   # ", "   # ", "   # ", "#  # ", " ##  ",
        ],
        'K' => [
            "#   #", "#  # ", "# #  ", "##   ", "# #  ", "#  # ", "#   #",
        ],
        'L' => [
            "#    ", "#    ", "#    ", "#    ", "#    ", "#    ", "#####",
        ],
        'M' => [
            "#   #", "## ##", "# # #", "# # #", "#   #", "#   #", "#   #",
        ],
        'N' => [
            "#   #", "#   #", "##  #", "# # #", "#  ##", "#   #", "#   #",
        ],
        'O' => [
            " ### ", "#   #", "#   #", "#   #", "#   #", "#   #", " ### ",
        ],
        'P' => [
            "#### ", "#   #", "#   #", "#### ", "#    ", "#    ", "#    ",
        ],
        'Q' => [
            " ### ", "#   #", "#   #", "#   #", "# # #", "#  # ", " ## #",
        ],
        'R' => [
            "#### ", "#   #", "#   #", "#### ", "# #  ", "#  # ", "#   #",
        ],
        'S' => [
            " ####", "#    ", "#    ", " ### ", "    #", "    #", "#### ",
        ],
        'T' => [
            "#####", "  #  ", "  #  ", "  #  ", "  #  ", "  #  ", "  #  ",
        ],
        'U' => [
            "#   #", "#   #", "#   #", "#   #", "#   #", "#   #", " ### ",
        ],
        'V' => [
            "#   #", "#   #", "#   #", "#   #", "#   #", " # # ", "  #  ",
        ],
        'W' => [
            "#   #", "#   #", "#   #", "# # #", "# # #", "# # #", " # # ",
        ],
        'X' => [
            "#   #", "#   #", " # # ", "  #  ", " # # ", "#   #", "#   #",
        ],
        'Y' => [
            "#   #", "#   #", " # # ", "  #  ", "  #  ", "  #  ", "  #  ",
        ],
        'Z' => [
            "#####", "    #", "   # ", "  #  ", " #   ", "#    ", "#####",
        ],
        ' ' => [
            "     ", "     ", "     ", "     ", "     ", "     ", "     ",
        ],
        '.' => [
            "     ", "     ", "     ", "     ", "     ", " ##  ", " ##  ",
        ],
        ',' => [
            "     ", "     ", "     ", "     ", " ##  ", "  #  ", " #   ",
        ],
        ':' => [
            "     ", " ##  ", " ##  ", "     ", " ##  ", " ##  ", "     ",
        ],
        ';' => [
            "     ", " ##  ", " ##  ", "     ", " ##  ", "  #  ", " #   ",
        ],
        '-' => [
            "     ", "     ", "     ", "#####", "     ", "     ", "     ",
        ],
        '+' => [
            "     ", "  #  ", "  #  ", "#####", "  #  ", "  #  ", "     ",
        ],
        '=' => [
            "     ", "     ", "#####", "     ", "#####", "     ", "     ",
        ],
        '_' => [
            "     ", "     ", "     ", "     ", "     ", "     ", "#####",
        ],
        '/' => [
            "     ", "    #", "   # ", "  #  ", " #   ", "#    ", "     ",
        ],
        '(' => [
            "   # ", "  #  ", " #   ", " #   ", " #   ", "  #  ", "   # ",
        ],
        ')' => [
            " #   ", "  #  ", "   # ", "   # ", "   # ", "  #  ", " #   ",
        ],
        '[' => [
            " ### ", " #   ", " #   ", " #   ", " #   ", " #   ", " ### ",
        ],
        ']' => [
            " ### ", "   # ", "   # ", "   # ", "   # ", "   # ", " ### ",
        ],
        '%' => [
            "##   ", "##  #", "   # ", "  #  ", " #   ", "#  ##", "   ##",
        ],
        '#' => [
            " # # ", " # # ", "#####", " # # ", "#####", " # # ", " # # ",
        ],
        '\'' => [
            "  #  ", "  #  ", " #   ", "     ", "     ", "     ", "     ",
        ],
        '"' => [
            " # # ", " # # ", "     ", "     ", "     ", "     ", "     ",
        ],
        '!' => [
            "  #  ", "  #  ", "  #  ", "  #  ", "  #  ", "     ", "  #  ",
        ],
        '?' => [
            " ### ", "#   #", "    #", "   # ", "  #  ", "     ", "  #  ",
        ],
        '<' => [
            "   # ", "  #  ", " #   ", "#    ", " #   ", "  #  ", "   # ",
        ],
        '>' => [
            " #   ", "  #  ", "   # ", "    #", "   # ", "  #  ", " #   ",
        ],
        '*' => [
            "     ", "# # #", " ### ", "#####", " ### ", "# # #", "     ",
        ],
        '|' => [
            "  #  ", "  #  ", "  #  ", "  #  ", "  #  ", "  #  ", "  #  ",
        ],
        '&' => [
            " ##  ", "#  # ", "# #  ", " #   ", "# # #", "#  # ", " ## #",
        ],
        '×' => [
            "     ", "#   #", " # # ", "  #  ", " # # ", "#   #", "     ",
        ],
        '·' => [
            "     ", "     ", "     ", " ##  ", " ##  ", "     ", "     ",
        ],
        _ => return None,
    };
    Some(rows)
}

/// Whether `c` has its own glyph (rather than the missing-glyph box).
pub fn has_glyph(c: char) -> bool {
    glyph_rows(c).is_some()
}

/// The lit pixels of `c` as (column, row) pairs.
pub fn glyph_pixels(c: char) -> Vec<(u32, u32)> {
    const MISSING: [&str; 7] = [
        "#####", "#   #", "#   #", "#   #", "#   #", "#   #", "#####",
    ];
    let rows = glyph_rows(c).unwrap_or(MISSING);
    let mut pixels = Vec::new();
    for (row, line) in rows.iter().enumerate() {
        for (column, byte) in line.bytes().enumerate() {
            if byte == b'#' {
                pixels.push((column as u32, row as u32));
            }
        }
    }
    pixels
}

/// Width in device pixels of `text` at `scale` (no trailing spacing).
pub fn text_width(text: &str, scale: u32) -> u32 {
    let glyphs = text.chars().count() as u32;
    if glyphs == 0 {
        return 0;
    }
    (glyphs * (GLYPH_WIDTH + SPACING) - SPACING) * scale
}

/// Height in device pixels of one line at `scale`.
pub fn text_height(scale: u32) -> u32 {
    GLYPH_HEIGHT * scale
}

/// Draws `text` with its top-left corner at (x, y).
pub fn draw_text(pixmap: &mut Pixmap, text: &str, x: f32, y: f32, scale: u32, colour: Color) {
    let mut paint = Paint::default();
    paint.set_color(colour);
    // Crisp squares: no anti-aliasing on pixel-aligned rectangles.
    paint.anti_alias = false;
    let s = scale as f32;
    let (x, y) = (x.round(), y.round());
    for (index, c) in text.chars().enumerate() {
        let origin = x + (index as u32 * (GLYPH_WIDTH + SPACING)) as f32 * s;
        for (column, row) in glyph_pixels(c) {
            if let Some(rect) =
                Rect::from_xywh(origin + column as f32 * s, y + row as f32 * s, s, s)
            {
                pixmap.fill_rect(rect, &paint, Transform::identity(), None);
            }
        }
    }
}

/// Where a text is anchored horizontally.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Align {
    Left,
    Center,
    Right,
}

/// Draws `text` aligned on `x`, its top at `y`.
pub fn draw_text_aligned(
    pixmap: &mut Pixmap,
    text: &str,
    x: f32,
    y: f32,
    scale: u32,
    colour: Color,
    align: Align,
) {
    let width = text_width(text, scale) as f32;
    let left = match align {
        Align::Left => x,
        Align::Center => x - width / 2.0,
        Align::Right => x - width,
    };
    draw_text(pixmap, text, left, y, scale, colour);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_glyph_is_five_by_seven() {
        let chars = "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZ .,:;-+=_/()[]%#'\"!?<>*|&×·";
        for c in chars.chars() {
            let rows = glyph_rows(c).unwrap_or_else(|| panic!("no glyph for {c:?}"));
            for row in rows {
                assert_eq!(row.chars().count(), 5, "glyph {c:?} row {row:?}");
            }
        }
        assert!(has_glyph('a'), "lower case falls back to upper case");
        assert!(!has_glyph('€'));
    }

    #[test]
    fn measures_text() {
        assert_eq!(text_width("", 2), 0);
        assert_eq!(text_width("A", 1), 5);
        assert_eq!(text_width("AB", 2), 22);
        assert_eq!(text_height(3), 21);
        assert_eq!(glyph_pixels('1').len(), 10);
        assert_eq!(glyph_pixels(' ').len(), 0);
    }

    #[test]
    fn draws_lit_pixels_only() {
        let mut pixmap = Pixmap::new(20, 10).unwrap();
        draw_text(&mut pixmap, "-", 1.0, 1.0, 1, Color::BLACK);
        // '-' lights row 3, columns 0..5 → device (1..6, 4).
        let lit: Vec<(u32, u32)> = (0..10)
            .flat_map(|y| (0..20).map(move |x| (x, y)))
            .filter(|&(x, y)| pixmap.pixel(x, y).unwrap().alpha() > 0)
            .collect();
        assert_eq!(lit, (1..6).map(|x| (x, 4)).collect::<Vec<_>>());
    }
}
