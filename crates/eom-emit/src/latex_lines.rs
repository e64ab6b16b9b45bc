//! Display formulas too wide for a page, broken over lines.
//!
//! A relation `lhs = rhs` whose LaTeX would be wider than [`PAGE_WIDTH`]
//! becomes an `aligned` environment: the sign of the relation aligned, each
//! side cut between the terms of its outermost sum, and, when a single
//! term is still too wide, inside it: the sum in a product's factor
//! (`\frac{1}{6}ml^2\Big( … \\ … \Big)`), the numerator of a quotient
//! (`\frac{1}{l_3}\Big( … \Big)`). The delimiters of a broken group are
//! `\Big(`/`\Big)`, which, unlike `\left`/`\right`, may sit on different
//! lines. Widths are estimated from the LaTeX itself ([`width`]): a glyph
//! counts one, a fraction its wider part, a script half its width. A
//! formula that has nothing to cut at (one long product) stays on one line.

use eom_cas::present::Shape;

use crate::document_latex::relation_sign;
use crate::formula::{Math, Relation, VectorForm};
use crate::latex::{latex, latex_name, latex_operand, latex_product, latex_unit_vector};
use crate::reading::{is_additive, split_sign};

/// The widest a line of a displayed formula may be, in glyphs.
pub(crate) const PAGE_WIDTH: usize = 72;

/// How much narrower a continued line is (its `\quad`).
const INDENT: usize = 4;

/// The narrowest room a nested part is cut to.
const MIN_ROOM: usize = 16;

/// The rows of `m` when it is a formula too wide for one line: the
/// relation's sign aligned (`&=`), continued rows indented (`&\quad`).
pub(crate) fn broken(m: &Math, render: &dyn Fn(&Math) -> String) -> Option<Vec<String>> {
    if width(&render(m)) <= PAGE_WIDTH {
        return None;
    }
    let (first, rest) = match m {
        Math::Chain(first, rest) => (first.as_ref(), rest.as_slice()),
        other => (other, &[][..]),
    };
    let head = render(first);
    if let [(
        Relation::Equal,
        Math::Matrix {
            rows: entries,
            basis,
        },
    )] = rest
    {
        if entries.first().is_some_and(|r| !r.is_empty()) {
            return Some(matrix_by_entries(&head, entries, basis.as_deref()));
        }
    }
    let mut rows = Vec::new();
    let mut sides = rest.iter();
    if width(&head) <= PAGE_WIDTH / 2 && !rest.is_empty() {
        // `lhs &= …`: the first side beside the head.
        let (relation, side) = sides.next().expect("a first side");
        let lead = format!("{head} &{}", relation_sign(*relation));
        let room = narrower(PAGE_WIDTH, width(&head) + 2);
        push_rows(&mut rows, &lead, side_lines(side, room, render));
    } else {
        push_rows(&mut rows, "&", side_lines(first, PAGE_WIDTH, render));
    }
    for (relation, side) in sides {
        let lead = format!("&{}", relation_sign(*relation));
        push_rows(&mut rows, &lead, side_lines(side, PAGE_WIDTH - 2, render));
    }
    (rows.len() > 1).then_some(rows)
}

/// A matrix too wide for a page: its entries named in it, then each entry
/// on its own rows (once for a symmetric matrix, zeros left in place).
fn matrix_by_entries(head: &str, entries: &[Vec<Shape>], basis: Option<&str>) -> Vec<String> {
    let column = entries.iter().all(|r| r.len() == 1);
    let square = entries.iter().all(|r| r.len() == entries.len());
    let symmetric = square
        && entries
            .iter()
            .enumerate()
            .all(|(i, r)| r.iter().enumerate().all(|(j, x)| entries[j][i] == *x));
    let name = |i: usize, j: usize| {
        let (i, j) = if symmetric && j < i { (j, i) } else { (i, j) };
        if column {
            format!("{{{head}}}_{{{}}}", i + 1)
        } else if entries.len().max(entries[0].len()) < 10 {
            format!("{{{head}}}_{{{}{}}}", i + 1, j + 1)
        } else {
            format!("{{{head}}}_{{{},{}}}", i + 1, j + 1)
        }
    };
    let is_zero = |x: &Shape| latex(x) == "0";
    let named: Vec<String> = entries
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let cells: Vec<String> = r
                .iter()
                .enumerate()
                .map(|(j, x)| if is_zero(x) { "0".into() } else { name(i, j) })
                .collect();
            cells.join(" & ")
        })
        .collect();
    let basis = basis
        .map(|b| format!("_{{{}}}", latex_name(b)))
        .unwrap_or_default();
    let mut rows = vec![format!(
        "{head} &= \\begin{{bmatrix}} {} \\end{{bmatrix}}{basis}",
        named.join(" \\\\ ")
    )];
    for (i, r) in entries.iter().enumerate() {
        for (j, x) in r.iter().enumerate() {
            if is_zero(x) || (symmetric && j < i) {
                continue;
            }
            let label = name(i, j);
            let room = narrower(PAGE_WIDTH, width(&label) + 2);
            push_rows(&mut rows, &format!("{label} &="), shape_lines(x, room));
        }
    }
    rows
}

/// The rows joined into one `aligned` environment.
pub(crate) fn aligned(rows: &[String]) -> String {
    format!(
        "\\begin{{aligned}} {} \\end{{aligned}}",
        rows.join(" \\\\ ")
    )
}

/// `lead first-line`, then the other lines continued.
fn push_rows(rows: &mut Vec<String>, lead: &str, lines: Vec<String>) {
    let mut lines = lines.into_iter();
    rows.push(format!("{lead} {}", lines.next().unwrap_or_default()));
    rows.extend(lines.map(continued));
}

fn continued(line: String) -> String {
    format!("&\\quad {line}")
}

/// One side of a relation in lines at most `room` wide where it can be cut.
fn side_lines(side: &Math, room: usize, render: &dyn Fn(&Math) -> String) -> Vec<String> {
    match side {
        Math::Scalar(s) => shape_lines(s, room),
        Math::Vector(v) => vector_lines(v, room),
        other => vec![render(other)],
    }
}

/// A scalar in lines.
pub(crate) fn shape_lines(shape: &Shape, room: usize) -> Vec<String> {
    let whole = latex(shape);
    if width(&whole) <= room {
        return vec![whole];
    }
    let (negative, magnitude) = split_sign(shape);
    if negative {
        let inner = if is_additive(&magnitude) {
            grouped(shape_lines(&magnitude, room), "", "")
        } else {
            shape_lines(&magnitude, room)
        };
        return prefixed("-", inner);
    }
    match &magnitude {
        Shape::Sum(terms) => sum_lines(terms, room),
        Shape::Product(factors) => product_lines(factors, room).unwrap_or_else(|| vec![whole]),
        Shape::Quotient(n, d) => quotient_lines(n, d, room),
        _ => vec![whole],
    }
}

/// Terms packed greedily, each with its sign; a term too wide for a line
/// of its own is cut inside.
fn sum_lines(terms: &[Shape], room: usize) -> Vec<String> {
    let pieces = terms.iter().enumerate().map(|(i, term)| {
        let (negative, magnitude) = split_sign(term);
        let sign = sign_of_term(negative, i);
        let printed = if negative {
            latex_operand(&magnitude)
        } else {
            latex(&magnitude)
        };
        if width(&printed) < room {
            return vec![format!("{sign}{printed}")];
        }
        let inner = shape_lines(&magnitude, narrower(room, INDENT));
        let inner = if negative && is_additive(&magnitude) {
            grouped(inner, "", "")
        } else {
            inner
        };
        prefixed(sign, inner)
    });
    pack(pieces, room)
}

/// The sign a term is printed with: `-`, `+`, or none for the first.
fn sign_of_term(negative: bool, index: usize) -> &'static str {
    match (negative, index) {
        (true, _) => "-",
        (false, 0) => "",
        (false, _) => "+",
    }
}

/// Pieces packed onto lines: a piece that is already several lines starts
/// and ends its own.
fn pack(pieces: impl Iterator<Item = Vec<String>>, room: usize) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut current = String::new();
    for piece in pieces {
        if let [single] = piece.as_slice() {
            if !current.is_empty() && width(&current) + width(single) > room {
                lines.push(std::mem::take(&mut current));
            }
            current.push_str(single);
            continue;
        }
        if !current.is_empty() {
            lines.push(std::mem::take(&mut current));
        }
        let mut piece = piece;
        current = piece.pop().unwrap_or_default();
        lines.extend(piece);
    }
    if !current.is_empty() {
        lines.push(current);
    }
    lines
}

/// `c\Big( … \Big)d`: the widest factor cut, the others around it.
fn product_lines(factors: &[Shape], room: usize) -> Option<Vec<String>> {
    let (widest, _) = factors
        .iter()
        .enumerate()
        .map(|(i, f)| (i, width(&latex(f))))
        .max_by_key(|&(i, w)| (w, std::cmp::Reverse(i)))?;
    let factor = &factors[widest];
    if !matches!(factor, Shape::Sum(_) | Shape::Neg(_) | Shape::Quotient(..)) {
        return None;
    }
    let before = &factors[..widest];
    let after = &factors[widest + 1..];
    let before = if before.is_empty() {
        String::new()
    } else {
        latex_product(before)
    };
    let after = if after.is_empty() {
        String::new()
    } else {
        latex_product(after)
    };
    let inner = shape_lines(factor, narrower(room, width(&before)));
    // A negative quotient is grouped too, or `m-\frac{1}{d}…` would read
    // as a subtraction.
    Some(if is_additive(factor) || split_sign(factor).0 {
        grouped(inner, &before, &after)
    } else {
        let inner = prefixed(&before, inner);
        suffixed(inner, &after)
    })
}

/// `\frac{1}{d}\Big( n \Big)`, or `\Big( n \Big)\Big/\Big( d \Big)` when
/// the denominator is wide too.
fn quotient_lines(n: &Shape, d: &Shape, room: usize) -> Vec<String> {
    let denominator = latex(d);
    if width(&denominator) <= room / 2 {
        let over = format!("\\frac{{1}}{{{denominator}}}");
        let numerator = shape_lines(n, narrower(room, width(&over)));
        return if numerator.len() == 1 && !is_additive(n) {
            prefixed(&over, numerator)
        } else {
            grouped(numerator, &over, "")
        };
    }
    let mut lines = grouped(shape_lines(n, room), "", "");
    let last = lines.pop().unwrap_or_default();
    lines.push(format!("{last}\\Big/"));
    lines.extend(grouped(shape_lines(d, room), "", ""));
    lines
}

/// A vector's terms packed on lines, its common factor in front.
fn vector_lines(v: &VectorForm, room: usize) -> Vec<String> {
    let factor = v.factor.as_ref().map(latex).unwrap_or_default();
    let room = narrower(room, width(&factor));
    let pieces = v.terms.iter().enumerate().map(|(i, (coefficient, unit))| {
        let unit = latex_unit_vector(unit);
        let (negative, magnitude) = split_sign(coefficient);
        let sign = sign_of_term(negative, i);
        let printed = match latex(&magnitude).as_str() {
            "1" => String::new(),
            _ if is_additive(&magnitude) => latex_operand(&magnitude),
            other => other.to_string(),
        };
        if width(&printed) + width(&unit) < room {
            return vec![format!("{sign}{printed}{unit}")];
        }
        let inner = shape_lines(&magnitude, narrower(room, INDENT));
        prefixed(sign, grouped(inner, "", &unit))
    });
    let lines = pack(pieces, room);
    if factor.is_empty() {
        lines
    } else {
        grouped(lines, &factor, "")
    }
}

/// `room` less `by`, never below half of it nor below a few glyphs: a
/// deep nesting gets lines a little wider rather than none.
fn narrower(room: usize, by: usize) -> usize {
    room.saturating_sub(by).max(room / 2).max(MIN_ROOM)
}

/// `before\Big(` on the first line, `\Big)after` on the last.
fn grouped(lines: Vec<String>, before: &str, after: &str) -> Vec<String> {
    if lines.len() == 1 {
        let only = &lines[0];
        return vec![format!("{before}\\left({only}\\right){after}")];
    }
    let lines = prefixed(&format!("{before}\\Big("), lines);
    suffixed(lines, &format!("\\Big){after}"))
}

fn prefixed(prefix: &str, mut lines: Vec<String>) -> Vec<String> {
    if let Some(first) = lines.first_mut() {
        first.insert_str(0, prefix);
    }
    lines
}

fn suffixed(mut lines: Vec<String>, suffix: &str) -> Vec<String> {
    if let Some(last) = lines.last_mut() {
        last.push_str(suffix);
    }
    lines
}

/// The printed width of LaTeX, estimated in glyphs: a control word that
/// prints a symbol counts one, a fraction its wider part, a script half.
pub(crate) fn width(latex: &str) -> usize {
    let chars: Vec<char> = latex.chars().collect();
    let mut at = 0;
    sequence(&chars, &mut at).div_ceil(2)
}

/// Twice the width of a sequence, up to a closing brace or the end.
fn sequence(chars: &[char], at: &mut usize) -> usize {
    let mut total = 0;
    while let Some(&c) = chars.get(*at) {
        match c {
            '}' => break,
            _ => total += atom(chars, at),
        }
    }
    total
}

/// Twice the width of one item: a group, a control word with its
/// arguments, a script or a glyph.
fn atom(chars: &[char], at: &mut usize) -> usize {
    let Some(&c) = chars.get(*at) else {
        return 0;
    };
    *at += 1;
    match c {
        '{' => {
            let w = sequence(chars, at);
            *at += 1; // the closing brace
            w
        }
        '^' | '_' => chars.get(*at).map_or(0, |_| atom(chars, at)).div_ceil(2),
        '&' | ' ' => 0,
        '\\' => control(chars, at),
        _ => 2,
    }
}

fn control(chars: &[char], at: &mut usize) -> usize {
    let start = *at;
    while chars.get(*at).is_some_and(char::is_ascii_alphabetic) {
        *at += 1;
    }
    if *at == start {
        // `\\`, `\,`, `\{`: one character after the backslash.
        *at += 1;
        return 1;
    }
    let word: String = chars[start..*at].iter().collect();
    match word.as_str() {
        "frac" => {
            let numerator = atom(chars, at);
            let denominator = atom(chars, at);
            numerator.max(denominator) + 1
        }
        "left" | "right" | "Big" => atom(chars, at),
        "begin" => {
            atom(chars, at); // the environment's name
            environment(chars, at)
        }
        "boldsymbol" | "hat" | "dot" | "ddot" | "dddot" | "mathrm" | "boxed" | "end"
        | "operatorname" => 0,
        "sin" | "cos" | "tan" => 6,
        "quad" => 4,
        _ => 2,
    }
}

/// Twice the width of a matrix or an `aligned` body: its widest row, up to
/// and past its `\end{…}`.
fn environment(chars: &[char], at: &mut usize) -> usize {
    let (mut widest, mut row) = (0, 0);
    while let Some(&c) = chars.get(*at) {
        let next = chars.get(*at + 1).copied();
        if c == '\\' && next == Some('\\') {
            widest = widest.max(row);
            row = 0;
            *at += 2;
        } else if c == '\\' && chars[*at + 1..].starts_with(&['e', 'n', 'd']) {
            *at += 4;
            atom(chars, at); // the environment's name
            break;
        } else if c == '}' {
            *at += 1;
        } else {
            row += if c == '&' { 2 } else { atom(chars, at) };
            if c == '&' {
                *at += 1;
            }
        }
    }
    widest.max(row) + 2
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formula::Math;

    #[test]
    fn widths_count_glyphs_and_the_wider_part_of_a_fraction() {
        assert_eq!(width("mgl"), 3);
        assert_eq!(width("\\frac{1}{2}mL^2"), 4);
        assert_eq!(width("\\dot{\\theta}\\boldsymbol{\\hat{u}}"), 2);
        assert_eq!(width("\\sin\\theta"), 4);
        // A column's width is its widest row's.
        assert_eq!(width("f = \\begin{bmatrix} mgl \\\\ ab \\end{bmatrix}"), 6);
    }

    fn long_sum(n: usize) -> Shape {
        Shape::Sum(
            (1..=n)
                .map(|i| {
                    Shape::Product(vec![
                        Shape::int(i as i64),
                        Shape::param("m"),
                        Shape::Sin(Box::new(Shape::coord(&format!("q{i}"), 0))),
                    ])
                })
                .collect(),
        )
    }

    fn render(m: &Math) -> String {
        crate::document_latex::math(m)
    }

    #[test]
    fn a_short_formula_is_not_broken() {
        let m = Math::symbol(eom_cas::Symbol::coord("x", 2)).equals(Math::Scalar(long_sum(3)));
        assert!(broken(&m, &render).is_none());
    }

    #[test]
    fn a_long_sum_is_cut_between_terms_and_every_line_fits() {
        let m = Math::symbol(eom_cas::Symbol::coord("x", 2)).equals(Math::Scalar(long_sum(40)));
        let rows = broken(&m, &render).expect("broken");
        assert!(rows.len() > 2, "{rows:?}");
        assert!(rows[0].starts_with("\\ddot{x} &= "), "{}", rows[0]);
        assert!(rows.iter().all(|r| width(r) <= PAGE_WIDTH), "{rows:?}");
        // Nothing lost: the lines put back together are the formula.
        let joined: String = rows
            .iter()
            .map(|r| r.replace("&\\quad ", "").replace(" &= ", "="))
            .collect();
        assert_eq!(joined, render(&m).replace(" = ", "="));
    }

    #[test]
    fn a_long_factor_is_grouped_over_lines() {
        let product = Shape::Product(vec![
            Shape::Number(eom_cas::Rational::small(1, 6)),
            Shape::param("m"),
            long_sum(40),
        ]);
        let lines = shape_lines(&product, 60);
        assert!(lines[0].starts_with("\\frac{1}{6}m\\Big("), "{lines:?}");
        assert!(lines.last().unwrap().ends_with("\\Big)"), "{lines:?}");
    }
}
