//! Colour literals: one grammar for scene and plot files.
//!
//! ```text
//! "#rgb"        hex digits; each digit d stands for dd (#f80 = #ff8800)
//! "#rrggbb"     8-bit sRGB components
//! "#rrggbbaa"   with straight alpha (plots only)
//! [r, g, b]     components in [0, 1] (integers allowed)
//! [r, g, b, a]  with straight alpha in [0, 1] (plots only)
//! ```
//!
//! Scene colours (backgrounds, objects, lights) are opaque, so a scene refuses the two forms
//! with alpha; plot colours take all five. Colours are used as written: no gamma step.

/// A colour as written, before it is turned into a scene's or a plot's colour type.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum ColorLiteral {
    /// From hex digits: 8-bit components (alpha 255 when not written).
    Hex([u8; 4]),
    /// From an array: components in `[0, 1]` (alpha 1 when not written).
    Components([f64; 4]),
}

/// Why a value is not a colour literal.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum ColorProblem {
    /// Neither a hex string of 3, 6 or 8 digits nor an array of 3 or 4 numbers.
    NotAColour,
    /// An array with a component outside `[0, 1]`.
    OutOfRange,
}

impl ColorLiteral {
    /// Reads a TOML value by the grammar above; the second value tells whether an alpha
    /// component was written.
    pub(crate) fn parse(v: &toml::Value) -> Result<(ColorLiteral, bool), ColorProblem> {
        match v {
            toml::Value::String(s) => parse_hex(s).ok_or(ColorProblem::NotAColour),
            toml::Value::Array(items) if items.len() == 3 || items.len() == 4 => {
                let mut c = [1.0f64; 4];
                for (k, it) in items.iter().enumerate() {
                    c[k] = match it {
                        toml::Value::Float(f) => *f,
                        toml::Value::Integer(i) => *i as f64,
                        _ => return Err(ColorProblem::NotAColour),
                    };
                }
                if c.iter().all(|x| (0.0..=1.0).contains(x)) {
                    Ok((ColorLiteral::Components(c), items.len() == 4))
                } else {
                    Err(ColorProblem::OutOfRange)
                }
            }
            _ => Err(ColorProblem::NotAColour),
        }
    }

    /// 8-bit components: hex as written, array components `round(255 x)`.
    #[must_use]
    pub(crate) fn to_rgba8(self) -> [u8; 4] {
        match self {
            ColorLiteral::Hex(c) => c,
            ColorLiteral::Components(c) => c.map(|x| (x * 255.0).round() as u8),
        }
    }
}

/// `"#rgb"`, `"#rrggbb"` or `"#rrggbbaa"` → components, and whether alpha was written.
fn parse_hex(s: &str) -> Option<(ColorLiteral, bool)> {
    let h = s.strip_prefix('#')?;
    if !h.bytes().all(|b| b.is_ascii_hexdigit()) {
        return None;
    }
    let byte = |i: usize| u8::from_str_radix(&h[i..i + 2], 16).ok();
    let digit = |i: usize| u8::from_str_radix(&h[i..i + 1], 16).ok().map(|d| d * 17);
    let (c, alpha) = match h.len() {
        3 => ([digit(0)?, digit(1)?, digit(2)?, 255], false),
        6 => ([byte(0)?, byte(2)?, byte(4)?, 255], false),
        8 => ([byte(0)?, byte(2)?, byte(4)?, byte(6)?], true),
        _ => return None,
    };
    Some((ColorLiteral::Hex(c), alpha))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(src: &str) -> Result<(ColorLiteral, bool), ColorProblem> {
        let t: toml::Table = format!("c = {src}").parse().unwrap();
        ColorLiteral::parse(&t["c"])
    }

    #[test]
    fn every_form_of_the_grammar() {
        let hex = |c: [u8; 4], a| Ok((ColorLiteral::Hex(c), a));
        assert_eq!(parse("\"#ff8000\""), hex([255, 128, 0, 255], false));
        assert_eq!(parse("\"#F80\""), hex([255, 136, 0, 255], false));
        assert_eq!(parse("\"#ff800080\""), hex([255, 128, 0, 128], true));
        assert_eq!(
            parse("[1, 0.5, 0]"),
            Ok((ColorLiteral::Components([1.0, 0.5, 0.0, 1.0]), false))
        );
        assert_eq!(
            parse("[1, 0.5, 0, 0.25]"),
            Ok((ColorLiteral::Components([1.0, 0.5, 0.0, 0.25]), true))
        );
        assert_eq!(
            parse("[1, 0.5, 0]").unwrap().0.to_rgba8(),
            [255, 128, 0, 255]
        );
    }

    #[test]
    fn what_is_not_a_colour() {
        for bad in [
            "\"ff8000\"",
            "\"#ff800\"",
            "\"#gg0000\"",
            "\"#é12\"", // multi-byte characters must not panic on slicing
            "\"red\"",
            "[1, 0]",
            "[1, 0, 0, 0, 0]",
            "[\"a\", 0, 0]",
            "5",
        ] {
            assert_eq!(parse(bad), Err(ColorProblem::NotAColour), "{bad}");
        }
        assert_eq!(parse("[1.5, 0, 0]"), Err(ColorProblem::OutOfRange));
        assert_eq!(parse("[0, 0, 0, -0.1]"), Err(ColorProblem::OutOfRange));
    }
}
