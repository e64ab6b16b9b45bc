//! The pest grammar (`grammars/eom.pest`) and the translation of its failures
//! into syntax errors that say, in plain words, what was expected.

use pest::error::{ErrorVariant, InputLocation};

use crate::diagnostic::{closest_name, Diagnostic, ErrorCode};
use crate::source::Span;

/// The generated parser.
#[derive(pest_derive::Parser)]
#[grammar = "../../grammars/eom.pest"]
pub(crate) struct EomParser;

/// Words that start a statement, in the order the help lists them.
const STATEMENT_KEYWORDS: &[&str] = &[
    "model",
    "referential",
    "coordinates",
    "parameters",
    "unknowns",
    "frame",
    "point",
    "body",
    "particle",
    "joint",
    "gravity",
    "force",
    "torque",
    "speeds",
    "equations",
    "method",
    "constraint",
    "rolling",
    "dependent",
    "linearize",
    "approximate",
    "check",
    "values",
    "initial",
];

/// Every keyword of the language (they cannot be names).
pub const KEYWORDS: &[&str] = &[
    "model",
    "referential",
    "coordinates",
    "parameters",
    "unknowns",
    "frame",
    "rotate",
    "by",
    "about",
    "point",
    "fixed",
    "in",
    "body",
    "mass",
    "center",
    "inertia",
    "at",
    "diag",
    "joint",
    "spherical",
    "between",
    "reaction",
    "gravity",
    "along",
    "force",
    "torque",
    "on",
    "equations",
    "moment",
    "approximate",
    "check",
    "integral",
    "equation",
    "values",
    "initial",
    "particle",
    "revolute",
    "prismatic",
    "speeds",
    "of",
    "resultant",
    "method",
    "constraint",
    "rolling",
    "dependent",
    "linearize",
    "all",
];

/// Functions and derived quantities, for the "no space before `(`" hint.
const CALLABLE: &[&str] = &[
    "sin", "cos", "tan", "sqrt", "dot", "cross", "omega", "alpha", "v", "a", "r", "H", "D", "p",
    "T", "V",
];

fn is_statement_keyword(rule: Rule) -> bool {
    matches!(
        rule,
        Rule::kw_model
            | Rule::kw_referential
            | Rule::kw_coordinates
            | Rule::kw_parameters
            | Rule::kw_unknowns
            | Rule::kw_frame
            | Rule::kw_point
            | Rule::kw_body
            | Rule::kw_particle
            | Rule::kw_joint
            | Rule::kw_gravity
            | Rule::kw_force
            | Rule::kw_torque
            | Rule::kw_speeds
            | Rule::kw_method
            | Rule::kw_constraint
            | Rule::kw_rolling
            | Rule::kw_dependent
            | Rule::kw_linearize
            | Rule::kw_equations
            | Rule::kw_approximate
            | Rule::kw_check
            | Rule::kw_values
            | Rule::kw_initial
    )
}

fn is_operator(rule: Rule) -> bool {
    matches!(
        rule,
        Rule::plus | Rule::minus | Rule::times | Rule::divide | Rule::power
    )
}

/// How a rule reads in "expected ...".
fn describe(rule: Rule) -> String {
    let text = match rule {
        Rule::EOI | Rule::line_end => "the end of the line",
        Rule::name | Rule::declaration => "a name",
        Rule::frame_name => "a frame name",
        Rule::string => "a quoted title (\"...\")",
        Rule::expr | Rule::term | Rule::number | Rule::variable | Rule::callee | Rule::call => {
            "an expression"
        }
        Rule::group | Rule::negate => "an expression",
        Rule::unit => "a unit in brackets, like `[kg]`",
        Rule::unit_product | Rule::unit_factor | Rule::unit_name | Rule::unit_group => {
            "a unit name (kg, m, s, N, rad)"
        }
        Rule::unit_one => "`1`",
        Rule::unit_exponent | Rule::integer | Rule::natural => "an integer exponent",
        Rule::assignment => "`NAME = NUMBER`",
        Rule::basis => "a basis `(e1, e2, e3)`",
        Rule::position => "a point name",
        Rule::point_fixed => "`fixed in FRAME`",
        Rule::diagonal => "`diag(a, b, c)`",
        Rule::matrix | Rule::matrix_row => "a matrix `[[a, b, c], [b, d, e], [c, e, f]]`",
        Rule::mass_item => "`mass`",
        Rule::center_item => "`center`",
        Rule::inertia_item => "`inertia`",
        Rule::joint_at => "`at`",
        Rule::joint_reaction => "`reaction`",
        Rule::joint_moment => "`moment`",
        Rule::spherical_joint => "`spherical`",
        Rule::revolute_joint => "`revolute`",
        Rule::prismatic_joint => "`prismatic`",
        Rule::fixed_joint => "`fixed`",
        Rule::speed => "`NAME = EXPR`",
        Rule::body_list => "a body name or `all`",
        // An argument of a call: `all` or an expression.
        Rule::all_bodies => "an expression",
        Rule::isolation_moment => "`moment`",
        Rule::isolation_resultant => "`resultant`",
        Rule::method_name
        | Rule::method_kane
        | Rule::method_lagrange
        | Rule::method_newton_euler => "`kane`, `lagrange` or `newton-euler`",
        Rule::semicolon => "`;`",
        Rule::lparen => "`(`",
        Rule::rparen => "`)`",
        Rule::lbracket => "`[`",
        Rule::rbracket => "`]`",
        Rule::lbrace => "`{`",
        Rule::rbrace => "`}`",
        Rule::comma => "`,`",
        Rule::equals => "`=`",
        Rule::plus => "`+`",
        Rule::minus => "`-`",
        Rule::times => "`*`",
        Rule::divide => "`/`",
        Rule::power => "`^`",
        other => {
            let name = format!("{other:?}");
            return match name.strip_prefix("kw_") {
                Some(keyword) => format!("`{keyword}`"),
                None => name.replace('_', " "),
            };
        }
    };
    text.to_string()
}

/// Joins phrases as "a, b or c".
fn one_of(phrases: &[String]) -> String {
    match phrases {
        [] => "something else".to_string(),
        [only] => only.clone(),
        [init @ .., last] => format!("{} or {}", init.join(", "), last),
    }
}

/// What was expected, as readable phrases without repetition.
fn expected_phrases(positives: &[Rule]) -> Vec<String> {
    let mut phrases: Vec<String> = Vec::new();
    let mut push = |phrase: String| {
        if !phrases.contains(&phrase) {
            phrases.push(phrase);
        }
    };
    let statements = positives
        .iter()
        .filter(|r| is_statement_keyword(**r))
        .count();
    let operators = positives.iter().filter(|r| is_operator(**r)).count();
    // The operators first: after an operand they are the likeliest want.
    let mut ordered: Vec<Rule> = positives
        .iter()
        .copied()
        .filter(|r| is_operator(*r))
        .collect();
    ordered.extend(positives.iter().copied().filter(|r| !is_operator(*r)));
    for rule in ordered {
        // Blank lines are free, so where a statement may start, "a statement"
        // says all.
        if statements >= 3 && matches!(rule, Rule::line_end | Rule::EOI) {
            continue;
        }
        if statements >= 3 && is_statement_keyword(rule) {
            push("a statement".to_string());
        } else if operators >= 4 && is_operator(rule) {
            push("an operator (+ - * / ^)".to_string());
        } else {
            push(describe(rule));
        }
    }
    phrases
}

/// The word (name or number) starting at `offset`, or the single character
/// there.
fn token_at(text: &str, offset: usize) -> Span {
    let rest = &text[offset..];
    let word = rest
        .char_indices()
        .take_while(|(_, c)| c.is_alphanumeric() || *c == '_' || *c == '\'' || *c == '.')
        .last()
        .map(|(i, c)| i + c.len_utf8());
    match word {
        Some(end) => Span::new(offset, offset + end),
        None => match rest.chars().next() {
            Some('\n') | Some('\r') | None => Span::at(offset),
            Some(c) => Span::new(offset, offset + c.len_utf8()),
        },
    }
}

/// The word just before `offset`, skipping spaces.
fn word_before(text: &str, offset: usize) -> Option<&str> {
    let before = text[..offset].trim_end_matches([' ', '\t']);
    let start = before
        .char_indices()
        .rev()
        .take_while(|(_, c)| c.is_alphanumeric() || *c == '_' || *c == '\'' || *c == '.')
        .last()
        .map(|(i, _)| i)?;
    Some(&before[start..])
}

fn found(text: &str, span: Span) -> String {
    let token = &text[span.start..span.end];
    if token.is_empty() {
        if span.start >= text.len() {
            "the end of the input".to_string()
        } else {
            "the end of the line".to_string()
        }
    } else {
        format!("`{token}`")
    }
}

/// Turns a pest failure into a syntax (or keyword-as-name) diagnostic.
pub(crate) fn syntax_error(text: &str, error: pest::error::Error<Rule>) -> Diagnostic {
    let mut offset = match error.location {
        InputLocation::Pos(p) => p,
        InputLocation::Span((s, _)) => s,
    };
    offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let positives = match &error.variant {
        ErrorVariant::ParsingError { positives, .. } => positives.clone(),
        ErrorVariant::CustomError { .. } => Vec::new(),
    };
    let span = token_at(text, offset);
    let word = &text[span.start..span.end];

    let wants_name = positives
        .iter()
        .any(|r| matches!(r, Rule::name | Rule::frame_name | Rule::declaration));
    if wants_name && KEYWORDS.contains(&word) {
        return Diagnostic::new(
            ErrorCode::KeywordAsName,
            span,
            format!("`{word}` is a keyword and cannot be used as a name"),
        )
        .with_label("keyword used as a name")
        .with_help(format!(
            "choose another name (such as `{word}_1`); if a name is missing here, write it before `{word}`"
        ));
    }

    let phrases = expected_phrases(&positives);
    let expected = one_of(&phrases);
    let mut diagnostic = Diagnostic::new(
        ErrorCode::Syntax,
        span,
        format!("expected {expected}, found {}", found(text, span)),
    )
    .with_label(format!("expected {expected}"));

    let wants_operator = positives.iter().any(|r| is_operator(*r));
    let wants_statement = positives.iter().any(|r| is_statement_keyword(*r));
    let starts_operand = word
        .chars()
        .next()
        .is_some_and(|c| c.is_alphanumeric() || c == '(');
    if wants_operator && starts_operand {
        if let Some(previous) = word_before(text, offset) {
            diagnostic = if word == "(" && CALLABLE.contains(&previous) {
                diagnostic.with_help(format!(
                    "a function call is written without a space: `{previous}(...)`"
                ))
            } else {
                diagnostic.with_help(format!(
                    "multiplication is written with `*`: `{previous}*{word}`"
                ))
            };
        }
    } else if wants_statement && !word.is_empty() {
        let help = match closest_name(word, STATEMENT_KEYWORDS.iter().copied()) {
            Some(keyword) => format!("did you mean `{keyword}`?"),
            None => format!(
                "a line starts with one of: {}",
                STATEMENT_KEYWORDS.join(", ")
            ),
        };
        diagnostic = diagnostic.with_help(help);
    } else if word.starts_with('"') && positives.contains(&Rule::string) {
        diagnostic = diagnostic.with_help("a title is closed by `\"` on the same line");
    }
    diagnostic
}

#[cfg(test)]
mod tests {
    use super::*;
    use pest::Parser;

    /// Whether the grammar's `keyword` rule takes the whole of `word`.
    fn is_keyword(word: &str) -> bool {
        EomParser::parse(Rule::keyword, word)
            .is_ok_and(|mut pairs| pairs.next().is_some_and(|p| p.as_str() == word))
    }

    #[test]
    fn the_grammar_reserves_exactly_the_keywords() {
        for keyword in KEYWORDS {
            assert!(is_keyword(keyword), "`{keyword}` is not reserved");
            for suffix in ["s", "_", "0", "x"] {
                let longer = format!("{keyword}{suffix}");
                assert!(
                    KEYWORDS.contains(&longer.as_str()) || !is_keyword(&longer),
                    "`{longer}` is reserved"
                );
            }
            // One letter changed, first or last: a name.
            for changed in [
                format!("q{}", &keyword[1..]),
                format!("{}q", &keyword[..keyword.len() - 1]),
            ] {
                assert!(!is_keyword(&changed), "`{changed}` is reserved");
            }
            // Every proper prefix is a name unless it is a keyword itself.
            for end in 1..keyword.len() {
                let prefix = &keyword[..end];
                assert_eq!(is_keyword(prefix), KEYWORDS.contains(&prefix), "`{prefix}`");
            }
        }
        for name in ["and", "internal", "a", "z1", "theta", "omega", "c"] {
            assert!(!is_keyword(name), "`{name}` is reserved");
        }
    }
}
