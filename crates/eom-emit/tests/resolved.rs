//! Documents asked for on one frame's basis (`Basis::Frame`): every vector
//! they print is written with that frame's unit vectors only, and is the
//! same vector, exactly, as the one the default (mixed-basis) document
//! prints. The vectors are read back from the JSON `terms` (each
//! coefficient's `source` parsed by the model language) and compared in
//! the canonical form, never as strings.

mod documents_support;

use std::path::Path;

use documents_support::*;
use eom_cas::Expr;
use eom_emit::{json_document, json_document_with, text_document, text_document_with};
use eom_emit::{Basis, DocumentOptions};
use eom_frames::{FrameId, FrameTree, Vector};
use eom_mech::model::ModelExpr;
use eom_mech::Derivation;
use serde_json::Value;

/// A model as the language checked it, lowered, and derived: reading a
/// `source` back needs the first two.
struct Loaded {
    name: String,
    checked: eom_lang::Model,
    model: eom_mech::Model,
    derivation: Derivation,
}

fn load(path: &Path) -> Loaded {
    let name = path.display().to_string();
    let text = std::fs::read(path).expect("a model file");
    let checked = eom_lang::load(&name, &text).unwrap_or_else(|e| panic!("{}", e.render()));
    let model = eom_mech::lower(&checked).unwrap_or_else(|e| panic!("{}", e.render()));
    let derivation = eom_mech::derive(&model).unwrap_or_else(|e| panic!("{name}: {e}"));
    Loaded {
        name,
        checked,
        model,
        derivation,
    }
}

impl Loaded {
    fn tree(&self) -> &FrameTree {
        &self.model.tree
    }

    /// An expression of the model language, lowered.
    fn read(&self, source: &str) -> ModelExpr {
        let parsed = eom_lang::parse_expression(&self.checked, source)
            .unwrap_or_else(|e| panic!("{}: `{source}` does not parse: {}", self.name, e.render()));
        eom_mech::lower_expression(&self.checked, &self.model, &parsed)
            .unwrap_or_else(|e| panic!("{}: `{source}` does not lower: {}", self.name, e.message))
    }

    fn scalar(&self, source: &str) -> Expr {
        match self.read(source) {
            ModelExpr::Scalar(x) => x,
            _ => panic!("{}: `{source}` is not a scalar", self.name),
        }
    }

    /// A JSON vector rebuilt from its `terms`: each coefficient read back,
    /// times the unit vector named.
    fn vector_from_terms(&self, v: &Value) -> Vector {
        Vector::from_terms(terms(v).into_iter().map(|(unit, coefficient)| {
            let e = self
                .tree()
                .unit_vector(&unit)
                .unwrap_or_else(|| panic!("{}: no unit vector {unit}", self.name));
            (e, self.scalar(&coefficient))
        }))
    }

    /// A JSON vector read back from its whole `source`.
    fn vector_from_source(&self, v: &Value) -> Vector {
        let source = v["source"].as_str().expect("a vector's source");
        match self.read(source) {
            ModelExpr::Vector(x) => x,
            ModelExpr::Scalar(s) if s.is_zero() => Vector::zero(),
            _ => panic!("{}: `{source}` is not a vector", self.name),
        }
    }

    fn options(&self, frame: FrameId) -> DocumentOptions {
        DocumentOptions {
            basis: Basis::Frame(frame),
            ..DocumentOptions::default()
        }
    }
}

/// `(unit vector, coefficient source)` of each term of a JSON vector.
fn terms(v: &Value) -> Vec<(String, String)> {
    v["terms"]
        .as_array()
        .expect("a vector's terms")
        .iter()
        .map(|t| {
            (
                t["unit_vector"]
                    .as_str()
                    .expect("a unit vector")
                    .to_string(),
                t["coefficient"]["source"]
                    .as_str()
                    .expect("a coefficient source")
                    .to_string(),
            )
        })
        .collect()
}

/// Every vector of a JSON document (an object with `terms`), with where it
/// is, in document order.
fn vectors<'v>(v: &'v Value, at: &str, out: &mut Vec<(String, &'v Value)>) {
    match v {
        Value::Object(map) if map.contains_key("terms") => out.push((at.to_string(), v)),
        Value::Object(map) => {
            for (key, x) in map {
                vectors(x, &format!("{at}.{key}"), out);
            }
        }
        Value::Array(items) => {
            for (i, x) in items.iter().enumerate() {
                vectors(x, &format!("{at}[{i}]"), out);
            }
        }
        _ => {}
    }
}

fn vectors_of(document: &Value) -> Vec<(String, &Value)> {
    let mut out = Vec::new();
    vectors(document, "", &mut out);
    out
}

#[test]
fn every_vector_resolved_on_a_frame_is_on_its_basis_and_the_same_vector() {
    for path in model_paths() {
        let m = load(&path);
        let tree = m.tree();
        let mixed = json_document(&m.derivation, None);
        let mixed_vectors = vectors_of(&mixed);
        assert!(mixed_vectors.len() > 10, "{}: {mixed_vectors:?}", m.name);
        for frame in tree.frames() {
            let frame_name = tree.frame_name(frame);
            let basis: Vec<&str> = tree
                .basis(frame)
                .iter()
                .map(|e| tree.unit_vector_name(*e))
                .collect();
            let resolved = json_document_with(&m.derivation, &m.options(frame));
            assert_eq!(resolved["resolved_on"]["frame"], frame_name);
            let resolved_vectors = vectors_of(&resolved);
            assert_eq!(resolved_vectors.len(), mixed_vectors.len(), "{}", m.name);
            for ((at, r), (mixed_at, x)) in resolved_vectors.iter().zip(&mixed_vectors) {
                assert_eq!(at, mixed_at);
                let what = format!("{} on {frame_name}, {at}", m.name);
                let positions: Vec<usize> = terms(r)
                    .iter()
                    .map(|(unit, _)| {
                        basis
                            .iter()
                            .position(|b| *b == unit.as_str())
                            .unwrap_or_else(|| panic!("{what}: {unit} in {r}"))
                    })
                    .collect();
                assert!(
                    positions.windows(2).all(|w| w[0] < w[1]),
                    "{what}: terms out of the basis's order: {r}"
                );
                let original = m.vector_from_terms(x);
                let from_terms = m.vector_from_terms(r);
                assert!(
                    from_terms.sub(&original).is_zero(tree),
                    "{what}: {r} is not {x}"
                );
                assert!(
                    m.vector_from_source(r).same_terms(&from_terms),
                    "{what}: the source is not the terms: {r}"
                );
            }
        }
    }
}

#[test]
fn a_resolved_text_document_still_reads_in_80_columns() {
    for path in model_paths() {
        let m = load(&path);
        for frame in m.tree().frames() {
            let text = text_document_with(&m.derivation, &m.options(frame));
            for line in text.lines() {
                assert!(columns(line) <= 80, "{}: {line}", m.name);
            }
        }
    }
}

#[test]
fn the_default_options_print_the_default_documents() {
    for d in all_derivations() {
        let options = DocumentOptions::default();
        assert_eq!(text_document_with(&d, &options), text_document(&d, None));
        assert_eq!(json_document_with(&d, &options), json_document(&d, None));
        assert_eq!(
            eom_emit::latex_document_with(&d, &options),
            eom_emit::latex_document(&d, None)
        );
    }
}

fn heavy_top() -> Loaded {
    load(&models_dir().join("heavy_top.eom"))
}

fn frame(m: &Loaded, name: &str) -> FrameId {
    m.tree().frame(name).expect("a frame of the heavy top")
}

/// The exam's a(G) on b (û, ŵ, ẑ₁): its v̂ component l ψ̇² sin θ moves
/// into ŵ and ẑ₁, since v̂ = cos θ ŵ − sin θ ẑ₁.
#[test]
fn the_heavy_tops_acceleration_on_b_has_its_v_component_in_w_and_z1() {
    let m = heavy_top();
    let resolved = json_document_with(&m.derivation, &m.options(frame(&m, "b")));
    let a = &resolved["kinematics"]["center_acceleration"];
    let units: Vec<String> = terms(a).into_iter().map(|(u, _)| u).collect();
    assert_eq!(units, ["u", "w", "z1"]);
    let (l, theta) = (Expr::param("l"), Expr::coord("theta", 0));
    let (s, c) = (theta.sin(), theta.cos());
    let (psi1, psi2) = (Expr::coord("psi", 1), Expr::coord("psi", 2));
    let (theta1, theta2) = (Expr::coord("theta", 1), Expr::coord("theta", 2));
    let v_component = &l * &psi1 * &psi1 * &s;
    let expected = [
        &l * &psi2 * &s + &l * &psi1 * &theta1 * &c * Expr::int(2),
        -(&l * &theta2) + &v_component * &c,
        -(&l * &theta1 * &theta1) - &v_component * &s,
    ];
    for ((unit, source), want) in terms(a).iter().zip(&expected) {
        let got = m.scalar(source);
        assert!(got.equals(want), "a(G) on {unit}: {got}, not {want}");
    }
    // The exam's mixed form is unchanged in the default document.
    let mixed = json_document(&m.derivation, None);
    let units: Vec<String> = terms(&mixed["kinematics"]["center_acceleration"])
        .into_iter()
        .map(|(u, _)| u)
        .collect();
    assert_eq!(units, ["u", "v", "w", "z1"]);
}

#[test]
fn the_heavy_tops_text_on_b_writes_a_g_without_v_and_names_the_basis() {
    let m = heavy_top();
    let text = text_document_with(&m.derivation, &m.options(frame(&m, "b")));
    let mixed = text_document(&m.derivation, None);
    let formula = |doc: &str, start: &str| -> String {
        let lines: Vec<&str> = doc.lines().collect();
        let i = lines
            .iter()
            .position(|l| l.starts_with(start))
            .unwrap_or_else(|| panic!("no line starts with {start}:\n{doc}"));
        let mut out = lines[i].to_string();
        for l in &lines[i + 1..] {
            if !l.starts_with("      ") {
                break;
            }
            out.push_str(l);
        }
        out
    };
    let a = formula(&text, "  a(G) = ");
    assert!(!a.contains("v\u{302}"), "{a}");
    assert!(
        a.contains(&decompose("ŵ")) && a.contains(&decompose("ẑ₁")),
        "{a}"
    );
    // v(G) and H(O) already are on b: the same lines as the exam's.
    for start in ["  v(G) = ", "  H(O) = "] {
        assert_eq!(formula(&text, start), formula(&mixed, start));
    }
    assert!(
        squeeze(&text).contains(&decompose(&squeeze(
            "both resolved on the basis b (û, ŵ, ẑ₁):"
        ))),
        "the sentence names the basis"
    );
    assert!(squeeze(&mixed).contains(&squeeze("kept in the mixed basis")));
}

#[test]
fn the_heavy_top_resolved_on_the_referential_writes_gravity_along_z0() {
    let m = heavy_top();
    let zero = m.tree().referential();
    let resolved = json_document_with(&m.derivation, &m.options(zero));
    let loads = resolved["actions"]["loads"].as_array().expect("the loads");
    let gravity = loads
        .iter()
        .find(|l| l["gravity"] == true)
        .expect("gravity");
    let weight = m.vector_from_terms(&gravity["screw"]["resultant"]);
    let z0 = m.tree().unit_vector("z0").expect("z0");
    let expected = Vector::term(z0, -(Expr::param("m") * Expr::param("g")));
    assert!(weight.same_terms(&expected), "{}", m.tree().show(&weight));
}
