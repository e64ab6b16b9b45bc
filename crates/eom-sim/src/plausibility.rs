//! Whether the model's inertia, with its `values`, is one a real body can
//! have: the central principal moments are non-negative and each is at most
//! the sum of the other two. The language specification asks for a warning,
//! not an error, so this reports and never refuses.

use eom_cas::{rational_to_f64, Symbol};
use eom_mech::Model;
use nalgebra::{Matrix3, SymmetricEigen};

/// The warnings for `model`'s inertia, empty when it is plausible or when
/// the values needed to decide are missing.
pub fn inertia_warnings(model: &Model) -> Vec<String> {
    let Some(moments) = central_moments(model) else {
        return Vec::new();
    };
    let scale = moments.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let tolerance = 1e-9 * scale;
    let shown = |x: f64| format!("{x:.6e}");
    let listed = moments.map(shown).join(", ");
    let mut out = Vec::new();
    if moments.iter().any(|&x| x < -tolerance) {
        out.push(format!(
            "with the model's values the central principal moments of inertia are {listed}: a negative moment, which no body has"
        ));
        return out;
    }
    for k in 0..3 {
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        if moments[i] + moments[j] < moments[k] - tolerance {
            out.push(format!(
                "with the model's values the central principal moments of inertia are {listed}: {} + {} < {}, which breaks the triangle inequality no body breaks",
                shown(moments[i]),
                shown(moments[j]),
                shown(moments[k])
            ));
            break;
        }
    }
    out
}

/// The principal moments about the mass center: the derivation's own
/// inertia operator at G (carried there by parallel axes), in numbers.
fn central_moments(model: &Model) -> Option<[f64; 3]> {
    let value = |s: &Symbol| -> Option<f64> {
        let Symbol::Param(name) = s else { return None };
        model
            .values
            .iter()
            .find(|(n, _)| n.as_str() == &**name)
            .map(|(_, v)| rational_to_f64(v))
    };
    // A model of particles only has no inertia to check.
    let body = model.bodies.first()?;
    let central = eom_mech::dynamics::inertia_of(model, body, body.center).ok()?;
    let mut matrix = Matrix3::zeros();
    for (i, row) in central.matrix.iter().enumerate() {
        for (j, entry) in row.iter().enumerate() {
            matrix[(i, j)] = entry.eval(&value).ok().filter(|x| x.is_finite())?;
        }
    }
    let eigen = SymmetricEigen::new(matrix);
    Some([
        eigen.eigenvalues[0],
        eigen.eigenvalues[1],
        eigen.eigenvalues[2],
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEAVY_TOP: &str = include_str!("../../../models/heavy_top.eom");

    fn warnings(text: &str) -> Vec<String> {
        let checked = eom_lang::load("test.eom", text.as_bytes()).expect("checks");
        inertia_warnings(&eom_mech::lower(&checked).expect("lowers"))
    }

    #[test]
    fn the_exam_top_is_a_real_body() {
        assert!(warnings(HEAVY_TOP).is_empty());
    }

    #[test]
    fn a_moment_at_o_smaller_than_m_l_squared_leaves_a_negative_central_one() {
        // A_G = A − m l² = 1e-4 − 0.5 · 0.04² < 0.
        let w = warnings(&HEAVY_TOP.replace("A = 1.2e-3", "A = 1e-4"));
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(w[0].contains("a negative moment"), "{}", w[0]);
    }

    #[test]
    fn central_moments_must_satisfy_the_triangle_inequality() {
        let text = HEAVY_TOP
            .replace(
                "inertia at O in 1 = diag(A, A, C)",
                "inertia at G in 1 = diag(A, A, C)",
            )
            .replace("C = 4e-4", "C = 3e-3");
        let w = warnings(&text);
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(w[0].contains("triangle inequality"), "{}", w[0]);
    }

    #[test]
    fn without_values_nothing_is_decided() {
        let start = HEAVY_TOP.find("values m").expect("a values line");
        let end = HEAVY_TOP[start..]
            .find('\n')
            .map_or(HEAVY_TOP.len(), |e| start + e);
        let text = format!("{}{}", &HEAVY_TOP[..start], &HEAVY_TOP[end..]);
        assert!(warnings(&text.replace("A = 1.2e-3", "")).is_empty());
    }
}
