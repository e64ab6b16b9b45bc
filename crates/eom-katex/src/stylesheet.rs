//! KaTeX's stylesheet with its fonts inside: [`stylesheet`].
//!
//! A page that shows KaTeX's HTML needs KaTeX's CSS and fonts, of the
//! version that made the HTML. Both are KaTeX 0.16.4's, taken from the npm
//! package `katex` (its `dist/katex.min.css` and `dist/fonts/*.woff2`, MIT,
//! the notice in `vendor/katex-0.16.4/LICENSE`), the version the `katex`
//! crate embeds. The fonts go in as base64 `data:` URLs, woff2 only (every
//! browser that reads woff2 is asked for nothing else), so that a page
//! needs no network and no file beside it.

use std::sync::OnceLock;

use base64::Engine;

const CSS: &str = include_str!("../vendor/katex-0.16.4/katex.min.css");

/// Every font the stylesheet names, by file name without `.woff2`.
const FONTS: &[(&str, &[u8])] = &[
    (
        "KaTeX_AMS-Regular",
        include_bytes!("../vendor/katex-0.16.4/fonts/KaTeX_AMS-Regular.woff2"),
    ),
    (
        "KaTeX_Caligraphic-Bold",
        include_bytes!("../vendor/katex-0.16.4/fonts/KaTeX_Caligraphic-Bold.woff2"),
    ),
    (
        "KaTeX_Caligraphic-Regular",
        include_bytes!("../vendor/katex-0.16.4/fonts/KaTeX_Caligraphic-Regular.woff2"),
    ),
    (
        "KaTeX_Fraktur-Bold",
        include_bytes!("../vendor/katex-0.16.4/fonts/KaTeX_Fraktur-Bold.woff2"),
    ),
    (
        "KaTeX_Fraktur-Regular",
        include_bytes!("../vendor/katex-0.16.4/fonts/KaTeX_Fraktur-Regular.woff2"),
    ),
    (
        "KaTeX_Main-Bold",
        include_bytes!("../vendor/katex-0.16.4/fonts/KaTeX_Main-Bold.woff2"),
    ),
    (
        "KaTeX_Main-BoldItalic",
        include_bytes!("../vendor/katex-0.16.4/fonts/KaTeX_Main-BoldItalic.woff2"),
    ),
    (
        "KaTeX_Main-Italic",
        include_bytes!("../vendor/katex-0.16.4/fonts/KaTeX_Main-Italic.woff2"),
    ),
    (
        "KaTeX_Main-Regular",
        include_bytes!("../vendor/katex-0.16.4/fonts/KaTeX_Main-Regular.woff2"),
    ),
    (
        "KaTeX_Math-BoldItalic",
        include_bytes!("../vendor/katex-0.16.4/fonts/KaTeX_Math-BoldItalic.woff2"),
    ),
    (
        "KaTeX_Math-Italic",
        include_bytes!("../vendor/katex-0.16.4/fonts/KaTeX_Math-Italic.woff2"),
    ),
    (
        "KaTeX_SansSerif-Bold",
        include_bytes!("../vendor/katex-0.16.4/fonts/KaTeX_SansSerif-Bold.woff2"),
    ),
    (
        "KaTeX_SansSerif-Italic",
        include_bytes!("../vendor/katex-0.16.4/fonts/KaTeX_SansSerif-Italic.woff2"),
    ),
    (
        "KaTeX_SansSerif-Regular",
        include_bytes!("../vendor/katex-0.16.4/fonts/KaTeX_SansSerif-Regular.woff2"),
    ),
    (
        "KaTeX_Script-Regular",
        include_bytes!("../vendor/katex-0.16.4/fonts/KaTeX_Script-Regular.woff2"),
    ),
    (
        "KaTeX_Size1-Regular",
        include_bytes!("../vendor/katex-0.16.4/fonts/KaTeX_Size1-Regular.woff2"),
    ),
    (
        "KaTeX_Size2-Regular",
        include_bytes!("../vendor/katex-0.16.4/fonts/KaTeX_Size2-Regular.woff2"),
    ),
    (
        "KaTeX_Size3-Regular",
        include_bytes!("../vendor/katex-0.16.4/fonts/KaTeX_Size3-Regular.woff2"),
    ),
    (
        "KaTeX_Size4-Regular",
        include_bytes!("../vendor/katex-0.16.4/fonts/KaTeX_Size4-Regular.woff2"),
    ),
    (
        "KaTeX_Typewriter-Regular",
        include_bytes!("../vendor/katex-0.16.4/fonts/KaTeX_Typewriter-Regular.woff2"),
    ),
];

/// KaTeX's CSS, each `@font-face` reading its woff2 font from a `data:`
/// URL. Built once per process (about 350 kB).
pub fn stylesheet() -> &'static str {
    static SHEET: OnceLock<String> = OnceLock::new();
    SHEET.get_or_init(|| inline_fonts(CSS))
}

/// `src:url(fonts/NAME.woff2) format("woff2"),url(fonts/NAME.woff) …`
/// becomes `src:url(data:font/woff2;base64,…) format("woff2")`.
fn inline_fonts(css: &str) -> String {
    const START: &str = "src:url(fonts/";
    let mut out = String::with_capacity(css.len() + 400_000);
    let mut rest = css;
    while let Some(at) = rest.find(START) {
        let after = &rest[at + START.len()..];
        let (Some(name_end), Some(decl_end)) = (after.find(".woff2)"), after.find(['}', ';']))
        else {
            break;
        };
        let name = &after[..name_end];
        let Some((_, font)) = FONTS.iter().find(|(n, _)| *n == name) else {
            break;
        };
        out.push_str(&rest[..at]);
        out.push_str("src:url(data:font/woff2;base64,");
        out.push_str(&base64::engine::general_purpose::STANDARD.encode(font));
        out.push_str(") format(\"woff2\")");
        rest = &after[decl_end..];
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_font_is_inside_and_nothing_is_fetched() {
        let sheet = stylesheet();
        assert!(!sheet.contains("url(fonts/"), "a font left outside");
        assert_eq!(
            sheet.matches("@font-face").count(),
            sheet.matches("url(data:font/woff2;base64,").count()
        );
        assert_eq!(sheet.matches("@font-face").count(), FONTS.len());
    }

    #[test]
    fn the_stylesheet_is_the_embedded_katex_s_version() {
        let version = format!("content:\"{}\"", crate::katex_version());
        assert!(
            CSS.contains(&version),
            "the CSS is not KaTeX {}",
            crate::katex_version()
        );
    }
}
