//! Breaking long text formulas at their top-level `+` and `−`.

mod common;

use common::*;
use eom_emit::names::display_width;
use eom_emit::{text, wrap};

fn nutation_text() -> String {
    text(&present(&(nutation_left() - nutation_right())))
}

/// The ` + ` and ` − ` outside parentheses, after a line's own leading
/// operator.
fn top_level_operators(line: &str) -> usize {
    let body = line
        .strip_prefix("+ ")
        .or_else(|| line.strip_prefix("− "))
        .unwrap_or(line);
    let mut depth = 0;
    let mut count = 0;
    for (i, c) in body.char_indices() {
        match c {
            '(' => depth += 1,
            ')' => depth -= 1,
            ' ' if depth == 0 => {
                let rest = &body[i + 1..];
                if rest.starts_with("+ ") || rest.starts_with("− ") {
                    count += 1;
                }
            }
            _ => {}
        }
    }
    count
}

#[test]
fn a_line_that_fits_is_left_alone() {
    let line = nutation_text();
    assert_eq!(wrap(&line, 80, 4), line);
}

#[test]
fn a_long_formula_breaks_before_its_operators() {
    let line = nutation_text();
    assert_eq!(
        wrap(&line, 40, 4),
        "A θ̈ + (C − A) ψ̇² sin θ cos θ\n    + C ψ̇ φ̇ sin θ − m g l sin θ"
    );
    assert_eq!(
        wrap(&line, 20, 2),
        "A θ̈\n  + (C − A) ψ̇² sin θ cos θ\n  + C ψ̇ φ̇ sin θ\n  − m g l sin θ"
    );
}

#[test]
fn every_wrapped_line_fits_and_nothing_is_lost() {
    let line = format!("{} = {}", nutation_text(), text(&present(&energy())));
    for width in [30, 50, 80] {
        let wrapped = wrap(&line, width, 6);
        for l in wrapped.lines() {
            assert!(
                display_width(l) <= width || top_level_operators(l.trim_start()) == 0,
                "{width}: {l:?} is too wide though it could break"
            );
        }
        assert_eq!(wrapped.replace("\n      ", " "), line, "{width}");
    }
}

#[test]
fn a_formula_never_breaks_inside_parentheses() {
    let inner = "(a + b + c + d + e + f + g + h + i + j + k)";
    let line = format!("x {inner} + y");
    assert_eq!(wrap(&line, 20, 2), format!("x {inner}\n  + y"));
}

#[test]
fn combining_marks_do_not_count_toward_the_width() {
    // 13 columns although 17 characters.
    let line = "ψ̇ + θ̇ + φ̇ + ψ̇";
    assert_eq!(line.chars().count(), 17);
    assert_eq!(display_width(line), 13);
    assert_eq!(wrap(line, 13, 2), line);
    assert_eq!(wrap(line, 12, 2), "ψ̇ + θ̇ + φ̇\n  + ψ̇");
}

#[test]
fn each_line_is_wrapped_on_its_own() {
    let got = wrap("a + b + c\nd + e", 5, 1);
    assert_eq!(got, "a + b\n + c\nd + e");
}

#[test]
fn a_leading_minus_is_not_a_break() {
    assert_eq!(wrap("−a − b", 3, 0), "−a\n− b");
}
