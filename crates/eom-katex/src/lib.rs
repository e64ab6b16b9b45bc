//! Formulas rendered by KaTeX, in process.
//!
//! The LaTeX that eom prints is meant for KaTeX, and the tests prove it by
//! rendering every formula of every model; the HTML report renders its
//! formulas the same way when the page is written, so that the page needs no
//! script to show mathematics. Both go through [`render`], which runs the
//! KaTeX that the `katex` crate embeds (in QuickJS), so neither Node nor a
//! system package is needed.
//!
//! Errors are always thrown, never drawn in red: a formula KaTeX cannot
//! parse is an [`RenderError`] carrying KaTeX's message. The embedded
//! KaTeX's engine is per thread; the first formula on a thread loads KaTeX
//! (tens of milliseconds), later ones cost what KaTeX itself costs.
//!
//! The `katex` crate does not pass KaTeX's `strict` option, and KaTeX's
//! non-strict warnings go to a console the embedded engine does not have.
//! What strict mode would refuse in eom's output is Unicode in math, so
//! [`render`] refuses any formula that is not ASCII itself.
//!
//! A page of formulas goes through [`render_all`]: identical formulas are
//! rendered once, and the rest are shared between the calling thread and
//! helper threads that live as long as the process, each with its own
//! KaTeX (see `batch.rs` for why and what it measures). [`warm_up`] lets a
//! caller have the helpers load their KaTeX while it does other work.

mod batch;
mod stylesheet;

pub use batch::{render_all, warm_up};
pub use stylesheet::stylesheet;

use katex::{Opts, OutputType};

/// How a formula is set: in a line of text, or on a line of its own.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Layout {
    Inline,
    Display,
}

/// What KaTeX makes of a formula.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Markup {
    /// KaTeX's HTML, for the eye, and MathML, for screen readers.
    #[default]
    HtmlAndMathml,
    /// MathML alone.
    Mathml,
}

/// A formula KaTeX refused, with KaTeX's reason.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("KaTeX cannot render `{formula}`: {reason}")]
pub struct RenderError {
    pub formula: String,
    pub reason: String,
}

/// The most macro expansions one formula may make.
const MAX_EXPANSIONS: i32 = 10_000_000;

/// The version of the embedded KaTeX, as KaTeX numbers it.
pub fn katex_version() -> &'static str {
    katex::KATEX_VERSION.trim()
}

/// The markup of `formula`, rendered by the embedded KaTeX with `macros`
/// defined (`("\\dddot", "\\overset{\\cdot\\cdot\\cdot}{#1}")`).
pub fn render(
    formula: &str,
    layout: Layout,
    markup: Markup,
    macros: &[(&str, &str)],
) -> Result<String, RenderError> {
    let refuse = |reason: String| RenderError {
        formula: formula.to_string(),
        reason,
    };
    if let Some(c) = formula.chars().find(|c| !c.is_ascii()) {
        return Err(refuse(format!(
            "`{c}` is not ASCII: write it as a LaTeX command"
        )));
    }
    let opts = options(layout, markup, macros);
    let html = katex::render_with_opts(formula, &opts).map_err(|e| refuse(reason(&e)))?;
    if html.contains("katex-error") {
        return Err(refuse("KaTeX drew an error".to_string()));
    }
    Ok(html)
}

fn options(layout: Layout, markup: Markup, macros: &[(&str, &str)]) -> Opts {
    let mut opts = Opts::default();
    opts.set_display_mode(layout == Layout::Display);
    opts.set_throw_on_error(true);
    // The guard against a macro that expands for ever counts every
    // expansion of the formula (1000 by default): a bicycle's forcing
    // makes more than that, and eom's few macros cannot loop.
    opts.set_max_expand(Some(MAX_EXPANSIONS));
    opts.set_output_type(match markup {
        Markup::HtmlAndMathml => OutputType::HtmlAndMathml,
        Markup::Mathml => OutputType::Mathml,
    });
    for (name, expansion) in macros {
        opts.add_macro(name.to_string(), expansion.to_string());
    }
    opts
}

/// KaTeX's own message, without the wrapping of the JS engine's error.
fn reason(error: &katex::Error) -> String {
    let text = error.to_string();
    match text.find("KaTeX parse error:") {
        Some(start) => text[start..].lines().next().unwrap_or(&text).to_string(),
        None => text,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_formula_renders_as_html_and_mathml() {
        let html = render(r"\dot{\psi}", Layout::Inline, Markup::default(), &[]).unwrap();
        assert!(html.contains(r#"class="katex""#), "{html}");
        assert!(html.contains("<math"), "{html}");
        assert!(!html.contains("katex-display"), "{html}");
        let display = render(r"x", Layout::Display, Markup::default(), &[]).unwrap();
        assert!(display.contains("katex-display"), "{display}");
    }

    #[test]
    fn mathml_alone_has_no_html_boxes() {
        let mathml = render(r"x^2", Layout::Inline, Markup::Mathml, &[]).unwrap();
        assert!(mathml.contains("<math"), "{mathml}");
        assert!(!mathml.contains("katex-html"), "{mathml}");
    }

    #[test]
    fn errors_carry_katex_reason() {
        let error = render(r"\frac{1}{", Layout::Inline, Markup::default(), &[]).unwrap_err();
        assert_eq!(error.formula, r"\frac{1}{");
        assert!(error.reason.contains("KaTeX parse error"), "{error}");
        assert!(render(r"\notacommand x", Layout::Inline, Markup::default(), &[]).is_err());
        assert!(render(r"x^2^3", Layout::Display, Markup::default(), &[]).is_err());
    }

    #[test]
    fn unicode_in_math_is_refused() {
        let error = render("ψ̇", Layout::Inline, Markup::default(), &[]).unwrap_err();
        assert!(error.reason.contains("not ASCII"), "{error}");
    }

    #[test]
    fn macros_are_defined() {
        let macros = [("\\triple", "#1#1#1")];
        assert!(render(r"\triple{x}", Layout::Inline, Markup::default(), &[]).is_err());
        let html = render(r"\triple{x}", Layout::Inline, Markup::Mathml, &macros).unwrap();
        assert_eq!(html.matches("<mi>x</mi>").count(), 3, "{html}");
    }

    #[test]
    fn the_version_is_katex_s() {
        assert!(katex_version().starts_with("0.16."), "{}", katex_version());
    }
}
