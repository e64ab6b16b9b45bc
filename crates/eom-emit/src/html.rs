//! The report: one self-contained HTML page of the worked solution
//! ([`html_report`], [`html_system_report`]), another printer of the same
//! outline as the text and LaTeX documents, in the same order.
//!
//! Every formula is the LaTeX document's, typeset when the page is written
//! by a [`Typesetter`] (the command line's is the in-process KaTeX, with its
//! HTML for the eye and MathML for screen readers), so the page runs no
//! script to show mathematics, and carries the typesetter's stylesheet
//! (fonts inside) in its head: it opens with no network and nothing beside
//! it. Sections fold (`<details>`, no script either). Besides the
//! derivation the page holds what the caller computed and passes in
//! ([`Report`]): the model's source with line numbers, the plots of a
//! simulation as inline SVG, and the stability analyses. This module prints
//! them; it runs nothing.
//!
//! The page is built in memory and returned whole: the caller writes it or
//! not, never half of it.

use std::fmt::Write;

use eom_mech::{Derivation, SystemDerivation};

use crate::document::{Block, Inline, Outline};
use crate::document_latex;
use crate::options::{DocumentOptions, Section};
use crate::{outline, outline_system};

/// The page's own style: layout, type and folding (KaTeX's is the
/// typesetter's).
const PAGE_CSS: &str = include_str!("report.css");

/// How a formula is set.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Placement {
    /// Within a sentence.
    Inline,
    /// On a line of its own.
    Display,
}

/// What turns LaTeX into markup a browser shows without a script.
pub trait Typesetter {
    /// Each formula's markup, in the order given (a page asks once for all
    /// of its formulas); an error is the typesetter's reason.
    fn typeset(&self, formulas: &[(&str, Placement)]) -> Vec<Result<String, String>>;
    /// The stylesheet the markup needs, fonts included.
    fn stylesheet(&self) -> &str;
}

/// A formula the typesetter refused: a bug of eom's LaTeX, never drawn.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TypesetError {
    /// The LaTeX.
    pub formula: String,
    /// The typesetter's reason.
    pub reason: String,
}

impl std::fmt::Display for TypesetError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        // A derivation's formula can run to megabytes: its opening says
        // which one it is.
        const SHOWN: usize = 300;
        let shown: String = self.formula.chars().take(SHOWN).collect();
        let more = if shown.len() < self.formula.len() {
            "…"
        } else {
            ""
        };
        write!(f, "cannot typeset `{shown}{more}`: {}", self.reason)
    }
}

impl std::error::Error for TypesetError {}

/// A plot, as SVG.
#[derive(Clone, Debug, PartialEq)]
pub struct Plot {
    /// What it shows, in a sentence.
    pub caption: String,
    /// The `<svg>` element.
    pub svg: String,
}

/// What the page says of the simulation.
#[derive(Clone, Debug, PartialEq)]
pub enum Simulation {
    /// It ran: how (in words), its plots, and why it stopped early if it
    /// did.
    Ran {
        /// The values, initial state, span and samples, in a sentence.
        settings: String,
        /// Its plots.
        plots: Vec<Plot>,
        /// Why it stopped before its end, when it did.
        stopped: Option<String>,
    },
    /// It could not run, and why.
    NotRun(String),
}

/// A stability sweep beside the derivation: a sentence, formulas and the
/// eigenvalues swept over a parameter. The analyses of `linearize` are in
/// the outline (its section 9) and print with it; this is the place for
/// their sweeps, which a model does not yet say how to make (the command
/// line's `eom stability --sweep` is told), so no caller makes one yet.
/// Printed after the simulation, under "Stability".
#[derive(Clone, Debug, PartialEq)]
pub struct StabilityAnalysis {
    /// Its heading.
    pub title: String,
    /// Its steps, each a sentence and LaTeX formulas, displayed in order.
    pub steps: Vec<(String, Vec<String>)>,
    /// The eigenvalues swept over a parameter.
    pub sweep: Option<Plot>,
}

/// Everything on the page besides the derivation.
#[derive(Clone, Debug, PartialEq)]
pub struct Report<'a> {
    /// The name the model was read under.
    pub source_name: &'a str,
    /// The model's text.
    pub source: &'a str,
    /// The simulation of the model's values and initial state.
    pub simulation: Simulation,
    /// The stability sweeps, in order.
    pub stability: &'a [StabilityAnalysis],
}

/// The report of a single body's derivation.
pub fn html_report(
    d: &Derivation,
    report: &Report<'_>,
    typesetter: &dyn Typesetter,
) -> Result<String, TypesetError> {
    let outline = outline::outline(d, &DocumentOptions::default());
    let how = how_of(d);
    page(&outline, &how, report, typesetter)
}

/// The report of a system's derivation (several bodies, Kane's method).
pub fn html_system_report(
    d: &SystemDerivation,
    report: &Report<'_>,
    typesetter: &dyn Typesetter,
) -> Result<String, TypesetError> {
    let outline = outline_system::system_outline(d, &DocumentOptions::default());
    page(&outline, &[], report, typesetter)
}

/// Per section, each result's name and how it was obtained (a single
/// body's derivation says so step by step; `checks` go with the solved
/// form, where the document prints them).
fn how_of(d: &Derivation) -> Vec<(Section, Vec<(String, String)>)> {
    d.sections()
        .into_iter()
        .filter_map(|s| {
            let section = match s.name {
                "checks" => Section::Solved,
                name => name.parse().ok()?,
            };
            let steps = s
                .steps
                .iter()
                .map(|step| (step.name.clone(), step.method.to_string()))
                .collect::<Vec<_>>();
            Some((section, steps))
        })
        .fold(Vec::new(), |mut acc, (section, steps)| {
            match acc.iter_mut().find(|(s, _)| *s == section) {
                Some((_, all)) => all.extend(steps),
                None => acc.push((section, steps)),
            }
            acc
        })
}

/// The page is written twice by the same code: once asking for nothing
/// but the formulas, in order, then with their markup, so the typesetter
/// gets every formula in one call and each lands where it was asked.
fn page(
    outline: &Outline,
    how: &[(Section, Vec<(String, String)>)],
    report: &Report<'_>,
    typesetter: &dyn Typesetter,
) -> Result<String, TypesetError> {
    let mut wanted: Vec<(String, Placement)> = Vec::new();
    write_page(
        &mut Page::default(),
        outline,
        how,
        report,
        "",
        &mut |latex, placement| {
            wanted.push((latex.to_string(), placement));
            String::new()
        },
    );
    let asked: Vec<(&str, Placement)> = wanted.iter().map(|(f, p)| (f.as_str(), *p)).collect();
    let results = typesetter.typeset(&asked);
    if results.len() != asked.len() {
        return Err(TypesetError {
            formula: String::new(),
            reason: format!(
                "{} formulas asked for, {} typeset",
                asked.len(),
                results.len()
            ),
        });
    }
    let mut typeset = Vec::with_capacity(asked.len());
    for ((formula, _), result) in asked.iter().zip(results) {
        typeset.push(result.map_err(|reason| TypesetError {
            formula: formula.to_string(),
            reason,
        })?);
    }
    let mut markup = typeset.into_iter();
    let mut out = Page {
        html: String::with_capacity(1 << 20),
    };
    write_page(
        &mut out,
        outline,
        how,
        report,
        typesetter.stylesheet(),
        &mut |_, _| markup.next().unwrap_or_default(),
    );
    Ok(out.html)
}

#[derive(Default)]
struct Page {
    html: String,
}

impl Page {
    fn push(&mut self, s: &str) {
        self.html.push_str(s);
    }

    fn text(&mut self, s: &str) {
        escape_into(&mut self.html, s);
    }
}

type Math<'m> = dyn FnMut(&str, Placement) -> String + 'm;

fn write_page(
    out: &mut Page,
    outline: &Outline,
    how: &[(Section, Vec<(String, String)>)],
    report: &Report<'_>,
    stylesheet: &str,
    math: &mut Math<'_>,
) {
    out.push("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    out.push("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
    out.push("<meta name=\"generator\" content=\"eom ");
    out.push(env!("CARGO_PKG_VERSION"));
    out.push("\">\n<title>");
    out.text(&outline.title);
    out.push(" — worked solution</title>\n<style>\n");
    out.push(stylesheet);
    out.push("\n</style>\n<style>\n");
    out.push(PAGE_CSS);
    out.push("</style>\n</head>\n<body>\n<header>\n<h1>");
    out.text(&outline.title);
    out.push("</h1>\n<p class=\"lede\">The worked solution of <code>");
    out.text(report.source_name);
    out.push(
        "</code>, derived exactly by eom: each result with how it was obtained, \
         then a simulation of the model's values.</p>\n",
    );
    contents(out, outline, report);
    out.push("</header>\n<main>\n");
    model_source(out, report);
    for s in &outline.sections {
        section(out, s, how, math);
    }
    simulation(out, &report.simulation);
    stability(out, report.stability, math);
    out.push("</main>\n<footer>\n<p>Written by eom ");
    out.push(env!("CARGO_PKG_VERSION"));
    out.push(
        ". Formulas typeset by KaTeX when the page was written (MIT licence, \
         © 2013–2020 Khan Academy and other contributors); the page runs no script.</p>\n\
         </footer>\n</body>\n</html>\n",
    );
}

fn contents(out: &mut Page, outline: &Outline, report: &Report<'_>) {
    out.push("<nav aria-label=\"Contents\">\n<ol class=\"contents\">\n");
    out.push("<li><a href=\"#model\">The model</a></li>\n");
    for s in &outline.sections {
        let _ = writeln!(
            out.html,
            "<li><a href=\"#{}\">{}. {}</a></li>",
            s.section.name(),
            s.number,
            s.section.title()
        );
    }
    out.push("<li><a href=\"#simulation\">Simulation</a></li>\n");
    if !report.stability.is_empty() {
        out.push("<li><a href=\"#stability\">Stability</a></li>\n");
    }
    out.push("</ol>\n</nav>\n");
}

/// The model as written, one numbered line per line (the numbers are the
/// diagnostics' and `eom check`'s, and are not copied with the text).
/// Folded: the page opens on the derivation, as the text output does, and
/// the model is a click away.
fn model_source(out: &mut Page, report: &Report<'_>) {
    out.push("<details class=\"section\" id=\"model\">\n<summary><h2>The model</h2></summary>\n");
    out.push("<p class=\"file\"><code>");
    out.text(report.source_name);
    out.push("</code></p>\n<pre class=\"source\"><code>");
    for line in report.source.lines() {
        out.push("<span class=\"line\">");
        out.text(line);
        out.push("</span>\n");
    }
    out.push("</code></pre>\n</details>\n");
}

fn section(
    out: &mut Page,
    s: &crate::document::SectionOutline,
    how: &[(Section, Vec<(String, String)>)],
    math: &mut Math<'_>,
) {
    let _ = write!(
        out.html,
        "<details class=\"section\" id=\"{}\" open>\n<summary><h2>{}. {}</h2></summary>\n",
        s.section.name(),
        s.number,
        s.section.title()
    );
    for p in &s.parts {
        out.push("<section class=\"part\">\n<h3>");
        out.text(&p.heading);
        out.push("</h3>\n");
        for (i, b) in p.blocks.iter().enumerate() {
            block(out, b, &p.blocks[..i], math);
        }
        out.push("</section>\n");
    }
    if let Some((_, steps)) = how.iter().find(|(x, _)| *x == s.section) {
        if !steps.is_empty() {
            out.push(
                "<details class=\"how\">\n<summary>How each result was obtained</summary>\n<dl>\n",
            );
            for (name, method) in steps {
                out.push("<dt>");
                out.text(name);
                out.push("</dt><dd>");
                out.text(method);
                out.push("</dd>\n");
            }
            out.push("</dl>\n</details>\n");
        }
    }
    out.push("</details>\n");
}

fn block(out: &mut Page, b: &Block, before: &[Block], math: &mut Math<'_>) {
    match b {
        Block::Prose(pieces) => {
            out.push("<p>");
            for piece in pieces {
                match piece {
                    Inline::Text(t) => words(out, t),
                    Inline::Math(m) => {
                        let markup = math(&document_latex::math(m), Placement::Inline);
                        out.push(&markup);
                    }
                }
            }
            out.push("</p>\n");
        }
        Block::Formula(f) => {
            let class = if f.boxed { "formula result" } else { "formula" };
            let markup = math(&document_latex::formula(f), Placement::Display);
            let _ = writeln!(out.html, "<div class=\"{class}\">{markup}</div>");
        }
        Block::Screw(s) => {
            let markup = math(&document_latex::screw(s, before), Placement::Display);
            let _ = writeln!(out.html, "<div class=\"formula\">{markup}</div>");
        }
    }
}

/// Running text: quoted model statements (between backquotes) become
/// `<code>`.
fn words(out: &mut Page, text: &str) {
    for (i, piece) in text.split('`').enumerate() {
        if i % 2 == 1 {
            out.push("<code>");
            out.text(piece);
            out.push("</code>");
        } else {
            out.text(piece);
        }
    }
}

fn simulation(out: &mut Page, s: &Simulation) {
    out.push("<details class=\"section\" id=\"simulation\" open>\n<summary><h2>Simulation</h2></summary>\n");
    match s {
        Simulation::NotRun(why) => {
            out.push("<p>");
            words(out, why);
            out.push("</p>\n");
        }
        Simulation::Ran {
            settings,
            plots,
            stopped,
        } => {
            out.push("<p>");
            words(out, settings);
            out.push("</p>\n");
            if let Some(why) = stopped {
                out.push("<p class=\"stopped\">");
                words(out, why);
                out.push("</p>\n");
            }
            for p in plots {
                plot(out, p);
            }
        }
    }
    out.push("</details>\n");
}

fn plot(out: &mut Page, p: &Plot) {
    out.push("<figure class=\"plot\">\n");
    out.push(&p.svg);
    out.push("\n<figcaption>");
    words(out, &p.caption);
    out.push("</figcaption>\n</figure>\n");
}

fn stability(out: &mut Page, analyses: &[StabilityAnalysis], math: &mut Math<'_>) {
    if analyses.is_empty() {
        return;
    }
    out.push("<details class=\"section\" id=\"stability\" open>\n<summary><h2>Stability</h2></summary>\n");
    for a in analyses {
        out.push("<section class=\"part\">\n<h3>");
        out.text(&a.title);
        out.push("</h3>\n");
        for (sentence, formulas) in &a.steps {
            out.push("<p>");
            words(out, sentence);
            out.push("</p>\n");
            for f in formulas {
                let markup = math(f, Placement::Display);
                let _ = writeln!(out.html, "<div class=\"formula\">{markup}</div>");
            }
        }
        if let Some(p) = &a.sweep {
            plot(out, p);
        }
        out.push("</section>\n");
    }
    out.push("</details>\n");
}

/// Text in an element or an attribute.
fn escape_into(out: &mut String, s: &str) {
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Writes each formula back as `[D:latex]` or `[I:latex]`, refusing
    /// `\bad`.
    struct Echo;

    impl Typesetter for Echo {
        fn typeset(&self, formulas: &[(&str, Placement)]) -> Vec<Result<String, String>> {
            formulas
                .iter()
                .map(|(f, p)| {
                    if f.contains("\\bad") {
                        Err("refused".to_string())
                    } else {
                        let mut out = String::from(if *p == Placement::Display {
                            "[D:"
                        } else {
                            "[I:"
                        });
                        escape_into(&mut out, f);
                        out.push(']');
                        Ok(out)
                    }
                })
                .collect()
        }

        fn stylesheet(&self) -> &str {
            "/* typesetter */"
        }
    }

    fn report<'a>(source: &'a str, stability: &'a [StabilityAnalysis]) -> Report<'a> {
        Report {
            source_name: "a <model>.eom",
            source,
            simulation: Simulation::NotRun("not `here`".into()),
            stability,
        }
    }

    #[test]
    fn text_is_escaped_and_statements_are_code() {
        let mut page = Page::default();
        words(&mut page, "with `a < b` & more");
        assert_eq!(page.html, "with <code>a &lt; b</code> &amp; more");
    }

    #[test]
    fn the_source_is_numbered_line_by_line() {
        let mut page = Page::default();
        model_source(&mut page, &report("a\n<b>\n", &[]));
        assert_eq!(page.html.matches("<span class=\"line\">").count(), 2);
        assert!(page.html.contains("&lt;b&gt;"));
        assert!(page.html.contains("a &lt;model&gt;.eom"));
    }

    #[test]
    fn every_formula_lands_where_it_was_asked() {
        use crate::document::{Part, SectionOutline};
        use crate::formula::Math as M;
        let outline = Outline {
            title: "T".into(),
            sections: vec![SectionOutline {
                section: Section::Solved,
                number: 8,
                parts: vec![Part::new(
                    "P",
                    vec![
                        crate::document::prose!["one ", M::Constant, " two"],
                        Block::result(M::Constant, Some(3)),
                    ],
                )],
            }],
        };
        let analyses = [StabilityAnalysis {
            title: "S".into(),
            steps: vec![("s".into(), vec!["x^2".into()])],
            sweep: None,
        }];
        let html = page(&outline, &[], &report("m", &analyses), &Echo).unwrap();
        let first = html.find("[I:Cst]").expect("the inline formula");
        let second = html
            .find("[D:\\boxed{ Cst } \\quad (3)]")
            .expect("the result");
        let third = html.find("[D:x^2]").expect("the analysis");
        assert!(first < second && second < third);
        assert!(html.contains("/* typesetter */"));
        assert!(html.contains("id=\"stability\""));
        assert!(!html.contains("<script"));
    }

    #[test]
    fn a_refused_formula_is_an_error_and_no_page() {
        let analyses = [StabilityAnalysis {
            title: "S".into(),
            steps: vec![("s".into(), vec!["\\bad".into()])],
            sweep: None,
        }];
        let outline = Outline {
            title: "T".into(),
            sections: Vec::new(),
        };
        let error = page(&outline, &[], &report("m", &analyses), &Echo).unwrap_err();
        assert_eq!(error.formula, "\\bad");
    }

    #[test]
    fn without_analyses_there_is_no_stability_section() {
        let outline = Outline {
            title: "T".into(),
            sections: Vec::new(),
        };
        let html = page(&outline, &[], &report("m", &[]), &Echo).unwrap();
        assert!(!html.contains("id=\"stability\""));
        assert!(html.contains("id=\"simulation\""));
    }
}
