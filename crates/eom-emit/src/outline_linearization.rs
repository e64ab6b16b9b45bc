//! The outline of the `linearize` analyses, one part each: the nominal
//! motion and the condition it needs, the cyclic coordinates, the linear
//! equations of the perturbation (M, C, K or A) with its variables, the
//! characteristic polynomial, the stability conditions in closed form, for
//! a conservative gyroscopic system its exact frequencies and their limits
//! as a rate grows (the fast top's ω ≈ C ω₃ / A) and, with the model's
//! values, the eigenvalues and the verdict.

use eom_cas::{Expr, Symbol};
use eom_mech::checks::Answers;
use eom_mech::linearize::{LinearForm, Linearization, Verdict};

use crate::document::{prose, Block, Part};
use crate::formula::{Math, Named, Notation, Relation};

/// One part per analysis; when the section is `asked` for alone and the
/// model has none, a part that says so.
pub(crate) fn parts<D: Answers>(
    n: &Notation<'_, D>,
    all: &[Linearization],
    asked: bool,
) -> Vec<Part> {
    let statements = &n.derivation.model().linearizations;
    if all.is_empty() && !statements.is_empty() {
        // Only the constraints kept implicit leave statements unanalysed.
        return statements
            .iter()
            .map(|s| {
                Part::new(
                    "Linearization",
                    vec![Block::text(format!(
                        "`{}`: the dependent speeds are kept implicit, so the perturbation's equations have no closed form here. `eom stability` linearizes the integrated equations numerically about this motion (the coordinates the holonomic constraints determine and the dependent speeds solved at each perturbed state) and prints their eigenvalues.",
                        s.label
                    ))],
                )
            })
            .collect();
    }
    if all.is_empty() && asked {
        return vec![Part::new(
            "Linearization",
            vec![Block::text(
                "The model has no `linearize` statement: write `linearize about q = ..., q' = ...` to analyse a nominal motion.",
            )],
        )];
    }
    all.iter()
        .enumerate()
        .map(|(i, l)| part(n, l, if all.len() > 1 { Some(i + 1) } else { None }))
        .collect()
}

fn part<D: Answers>(n: &Notation<'_, D>, l: &Linearization, number: Option<usize>) -> Part {
    let mut blocks = vec![Block::text(format!("`{}`: the nominal motion", l.label))];
    blocks.push(Block::formula(Math::Facts(
        l.nominal
            .iter()
            .map(|(s, v)| Math::symbol(s.clone()).equals(n.scalar(v)))
            .collect(),
    )));
    nominal_conditions(n, l, &mut blocks);
    equations(n, l, &mut blocks);
    polynomial(n, l, &mut blocks);
    stability(n, l, &mut blocks);
    frequencies(n, l, &mut blocks);
    eigenvalues(l, &mut blocks);
    let heading = match number {
        Some(k) => format!("Linearization {k}"),
        None => "Linearization".to_string(),
    };
    Part::new(&heading, blocks)
}

fn symbols(list: &[Symbol]) -> Math {
    Math::Tuple(list.iter().cloned().map(Math::symbol).collect())
}

fn nominal_conditions<D: Answers>(n: &Notation<'_, D>, l: &Linearization, blocks: &mut Vec<Block>) {
    if l.conditions.is_empty() {
        blocks.push(Block::text(
            "It is a motion: every equation holds there, the held coordinates' rates vanish.",
        ));
    } else {
        blocks.push(Block::text(
            "It is a motion when its constants satisfy (the analysis below holds under it):",
        ));
        for c in &l.conditions {
            blocks.push(Block::result(n.scalar(c).equals(Math::zero()), None));
        }
    }
    if !l.cyclic.is_empty() {
        blocks.push(prose![
            "Cyclic coordinates (the equations do not depend on them): ",
            symbols(&l.cyclic),
            "; they leave the perturbation, their rates stay.",
        ]);
    }
    blocks.push(prose![
        "The perturbation variables are the small changes δ of ",
        symbols(&l.variables),
        ".",
    ]);
}

fn matrix<D: Answers>(n: &Notation<'_, D>, name: &str, m: &[Vec<Expr>]) -> Block {
    Block::formula(
        Math::name(Named::Vector(name.to_string())).equals(Math::Matrix {
            rows: n.matrix_rows(m),
            basis: None,
        }),
    )
}

fn equations<D: Answers>(n: &Notation<'_, D>, l: &Linearization, blocks: &mut Vec<Block>) {
    match &l.form {
        LinearForm::SecondOrder {
            mass,
            damping,
            stiffness,
        } => {
            blocks.push(Block::text(
                "The linear equations of the perturbation, M δq̈ + C δq̇ + K δq = 0 over every coordinate (C holds the gyroscopic and damping terms; K has no column for a cyclic coordinate):",
            ));
            blocks.push(matrix(n, "M", mass));
            blocks.push(matrix(n, "C", damping));
            blocks.push(matrix(n, "K", stiffness));
        }
        LinearForm::FirstOrder(a) => {
            blocks.push(Block::text(
                "The linear equations of the perturbation in first-order form, δẋ = A δx, x the variables above:",
            ));
            blocks.push(matrix(n, "A", a));
        }
    }
}

fn polynomial<D: Answers>(n: &Notation<'_, D>, l: &Linearization, blocks: &mut Vec<Block>) {
    let s = Math::symbol(l.variable.clone());
    let degree = l.polynomial.len() - 1;
    let coefficient = |k: usize| Math::symbol(Symbol::param(&format!("a_{k}")));
    blocks.push(prose![
        "The characteristic polynomial det(sI − A), monic of degree ",
        degree.to_string(),
        " in ",
        s,
        ", with its coefficients a_k (of ",
        Math::symbol(l.variable.clone()),
        "^k; those not listed are zero):",
    ]);
    for (k, c) in l.polynomial.iter().enumerate().rev().skip(1) {
        if !c.is_zero() {
            blocks.push(Block::result(coefficient(k).equals(n.scalar(c)), None));
        }
    }
    if l.zero_roots > 0 {
        blocks.push(Block::text(format!(
            "{} of its roots {} zero: neighbouring steady motions (a cyclic rate or a nominal constant changed a little), left out of the verdict.",
            l.zero_roots,
            if l.zero_roots == 1 { "is" } else { "are" }
        )));
    }
}

fn stability<D: Answers>(n: &Notation<'_, D>, l: &Linearization, blocks: &mut Vec<Block>) {
    let Some(conditions) = &l.stability else {
        blocks.push(Block::text(
            "Its degree allows no closed-form stability condition here: see the eigenvalues.",
        ));
        return;
    };
    if conditions.is_empty() {
        return;
    }
    blocks.push(Block::text(if l.even {
        "The polynomial is even (a conservative gyroscopic system): the motion is stable (marginally) when every root in s² is real and negative:"
    } else {
        "Routh–Hurwitz: every root has a negative real part when"
    }));
    for c in conditions.iter().filter(|c| !always_positive(&c.positive)) {
        blocks.push(Block::result(
            n.scalar(&c.positive)
                .related(Relation::Greater, Math::zero()),
            None,
        ));
        blocks.push(Block::text(format!("({})", c.why)));
    }
}

/// The exact frequencies (ω² of each root in s²) and the limits of the
/// roots as a rate grows.
/// `name` when the model declares no such name, else with `_n` appended
/// (ω_n): a frequency's letter never reads as one of the model's names.
fn free_name<D: Answers>(n: &Notation<'_, D>, name: &str) -> String {
    let model = n.derivation.model();
    let mut out = name.to_string();
    while model.declares(&out) {
        out.push('_');
        out.push('n');
    }
    out
}

fn frequencies<D: Answers>(n: &Notation<'_, D>, l: &Linearization, blocks: &mut Vec<Block>) {
    let s = Expr::symbol(l.variable.clone());
    let s_squared = s.mul(&s);
    let frequency = Expr::param(&free_name(n, "omega"));
    if !l.frequencies.is_empty() {
        blocks.push(prose![
            "The roots in ",
            n.scalar(&s_squared),
            " are ",
            n.scalar(&frequency.mul(&frequency).neg()),
            ", the natural frequencies ",
            n.scalar(&frequency),
            " (",
            n.scalar(&s),
            " = ±i",
            n.scalar(&frequency),
            "; real where the conditions above hold):",
        ]);
        if let [f] = l.frequencies.as_slice() {
            let omega = Expr::param(&free_name(n, "omega"));
            blocks.push(Block::result(
                n.scalar(&omega.mul(&omega)).equals(n.scalar(f)),
                None,
            ));
        } else {
            // Two roots: the quadratic formula in the coefficients printed
            // above (the exact expressions, written out, are the JSON's).
            let letter = if (0..=l.zero_roots + 2)
                .all(|k| free_name(n, &format!("a_{k}")) == format!("a_{k}"))
            {
                "a"
            } else {
                "c"
            };
            let a = |j: usize| Expr::param(&format!("{letter}_{}", l.zero_roots + 2 * j));
            let discriminant = a(1)
                .mul(&a(1))
                .sub(&a(0).scale(&eom_cas::Rational::from(4)));
            let half = eom_cas::Rational::small(1, 2);
            for (k, sign) in [(1, -1), (2, 1)] {
                let root = discriminant.sqrt().scale(&eom_cas::Rational::from(sign));
                let omega = Expr::param(&free_name(n, &format!("omega_{k}")));
                blocks.push(Block::result(
                    n.scalar(&omega.mul(&omega))
                        .equals(n.scalar(&a(1).add(&root).scale(&half))),
                    None,
                ));
            }
        }
    }
    if l.limits.is_empty() {
        return;
    }
    blocks.push(Block::text(
        "As a rate grows without bound (the other parameters and the nominal's constants held), the leading term of each root in s² (the Newton polygon of the polynomial in that rate, each leading coefficient checked exactly); the exact root's ratio to it tends to 1:",
    ));
    let omega = Expr::param(&free_name(n, "omega"));
    for limit in &l.limits {
        let p = Math::symbol(limit.parameter.clone());
        match (&limit.frequency, limit.oscillating) {
            (Some(f), _) => {
                blocks.push(prose!["As ", p, " → ∞, a frequency:"]);
                blocks.push(Block::result(
                    n.scalar(&omega)
                        .related(Relation::Approximately, n.scalar(f)),
                    None,
                ));
            }
            (None, true) => {
                blocks.push(prose!["As ", p, " → ∞, a frequency:"]);
                blocks.push(Block::result(
                    n.scalar(&omega.mul(&omega))
                        .related(Relation::Approximately, n.scalar(&limit.square.neg())),
                    None,
                ));
            }
            (None, false) => {
                blocks.push(prose!["As ", p, " → ∞, a positive root in s² (unstable):"]);
                blocks.push(Block::result(
                    n.scalar(&s_squared)
                        .related(Relation::Approximately, n.scalar(&limit.square)),
                    None,
                ));
            }
        }
    }
}

/// A positive number: a condition that always holds.
fn always_positive(e: &Expr) -> bool {
    e.as_rational()
        .is_some_and(|r| r > eom_cas::Rational::from_integer(0.into()))
}

/// A number for the text, 0 for what rounding left of zero.
fn tidy(x: f64, scale: f64) -> f64 {
    if x.abs() <= 1e-12 * scale {
        0.0
    } else {
        x
    }
}

fn eigenvalues(l: &Linearization, blocks: &mut Vec<Block>) {
    let Some((roots, verdict)) = &l.eigenvalues else {
        return;
    };
    let scale = roots.iter().map(|z| z.0.hypot(z.1)).fold(1.0, f64::max);
    let listed: Vec<String> = roots
        .iter()
        .map(|&(re, im)| (tidy(re, scale), tidy(im, scale)))
        .map(|(re, im)| {
            if im == 0.0 {
                format!("{re:.6}")
            } else {
                format!(
                    "{re:.6} {} {:.6} i",
                    if im < 0.0 { "−" } else { "+" },
                    im.abs()
                )
            }
        })
        .collect();
    let word = match verdict {
        Verdict::AsymptoticallyStable => "asymptotically stable",
        Verdict::Marginal => "marginally stable (purely imaginary roots)",
        Verdict::Unstable => "unstable",
    };
    blocks.push(Block::text(format!(
        "With the model's values, the eigenvalues: {}. The nominal motion is {word}.",
        listed.join(", ")
    )));
}
