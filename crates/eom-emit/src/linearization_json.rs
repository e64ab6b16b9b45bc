//! One `linearize` analysis as JSON, the fields CLI.md gives: `nominal`,
//! `condition`, `cyclic`, `variables`, the matrices (`M`, `C`, `K`, or
//! `A`), `characteristic_polynomial`, `stability_conditions`, for an even
//! polynomial `frequencies` (ω² of each root in s²) and `limits` (each
//! `{parameter, power, square, oscillating, frequency}`: a root in s² ≈
//! `square` as `parameter` → ∞, `oscillating` when it is negative (ω² ≈
//! −`square`), `frequency` ω ≈ … when its root is exact, else null) and,
//! with values, `eigenvalues` and `verdict`. The expressions are written by the
//! caller's document (`{source, latex, text}`), so both JSON documents
//! share this shape.

use eom_cas::Expr;
use eom_mech::linearize::{LinearForm, Linearization};
use serde_json::{json, Map, Value};

/// The analysis `l`, each expression written by `expr`.
pub(crate) fn linearization(l: &Linearization, expr: &dyn Fn(&Expr) -> Value) -> Value {
    let matrix = |m: &[Vec<Expr>]| -> Value {
        m.iter()
            .map(|row| row.iter().map(expr).collect::<Vec<_>>())
            .collect()
    };
    let mut matrices = Map::new();
    match &l.form {
        LinearForm::SecondOrder {
            mass,
            damping,
            stiffness,
        } => {
            matrices.insert("M".into(), matrix(mass));
            matrices.insert("C".into(), matrix(damping));
            matrices.insert("K".into(), matrix(stiffness));
        }
        LinearForm::FirstOrder(a) => {
            matrices.insert("A".into(), matrix(a));
        }
    }
    let nominal: Map<String, Value> = l
        .nominal
        .iter()
        .map(|(s, v)| (s.to_string(), expr(v)))
        .collect();
    json!({
        "statement": l.label,
        "nominal": nominal,
        "condition": if l.conditions.is_empty() {
            Value::Null
        } else {
            l.conditions.iter().map(expr).collect()
        },
        "cyclic": l.cyclic.iter().map(|s| s.to_string()).collect::<Vec<_>>(),
        "variables": l.variables.iter().map(|s| s.to_string()).collect::<Vec<_>>(),
        "matrices": matrices,
        "characteristic_polynomial": {
            "variable": l.variable.to_string(),
            "coefficients": l.polynomial.iter().map(expr).collect::<Vec<_>>(),
            "zero_roots": l.zero_roots,
        },
        "stability_conditions": l.stability.as_ref().map(|conditions| {
            conditions
                .iter()
                .map(|c| json!({ "positive": expr(&c.positive), "why": c.why }))
                .collect::<Vec<_>>()
        }),
        "frequencies": l.frequencies.iter().map(|f| json!({ "squared": expr(f) })).collect::<Vec<_>>(),
        "limits": l.limits.iter().map(|limit| json!({
            "parameter": limit.parameter.to_string(),
            "power": limit.power,
            "square": expr(&limit.square),
            "oscillating": limit.oscillating,
            "frequency": limit.frequency.as_ref().map(expr),
        })).collect::<Vec<_>>(),
        "eigenvalues": l.eigenvalues.as_ref().map(|(roots, _)| {
            roots.iter().map(|(re, im)| json!([re, im])).collect::<Vec<_>>()
        }),
        "verdict": l.eigenvalues.as_ref().map(|(_, v)| v.word()),
    })
}
