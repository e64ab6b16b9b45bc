//! The derivation documents of every model in `models/`: the heavy top's
//! LaTeX prints the exam's results as the exam prints them (up to white
//! space), the text reads in 80 columns, `--only` selects one section, and
//! the JSON carries every expression in three notations.

mod documents_support;

use documents_support::*;
use eom_emit::{json_document, latex_document, text_document, Section};
use serde_json::Value;

/// The exam's formulas, as the exam's printed solution gives them.
const EXAM_VELOCITY: &str = r"\boldsymbol{v}_G = l(\dot{\psi}\sin\theta\boldsymbol{\hat{u}}- \dot{\theta}\boldsymbol{\hat{w}})";
const EXAM_ACCELERATION: &str = r"\boldsymbol{a}_G = l(\ddot{\psi}\sin\theta+ 2\dot{\psi}\dot{\theta}\cos\theta) \boldsymbol{\hat{u}} + l\dot{\psi}^2 \sin\theta\boldsymbol{\hat{v}}- l\ddot{\theta}\boldsymbol{\hat{w}}- l\dot{\theta}^2 \boldsymbol{\hat{z}}_1";
const EXAM_PRECESSION: &str =
    r"(A\sin^2\theta+C \cos^2 \theta)\dot{\psi}+ C\dot{\phi}\cos\theta= Cst";
const EXAM_NUTATION: &str = r"A\ddot{\theta}+ (C-A)\dot{\psi}^2 \sin\theta\cos\theta+ C\dot{\psi}\dot{\phi}\sin\theta=mg l \sin\theta";
const EXAM_SPIN: &str = r"\dot{\psi}\cos\theta+\dot{\phi}= Cst";
const EXAM_GYROSCOPIC: &str = r"\dot{\phi}= \dot{\phi}_0, \quad \theta= \theta_0 , \quad \dot{\psi}= \frac{mgl}{C\dot{\phi}_0}";
const EXAM_MOMENTUM: &str = r"A\dot{\theta}\boldsymbol{\hat{u}}+ A\dot{\psi}\sin\theta\boldsymbol{\hat{w}}+ C(\dot{\psi}\cos\theta+\dot{\phi})\boldsymbol{\hat{z}}_1";
const EXAM_W_RATE: &str =
    r"-\dot{\psi}\cos\theta\boldsymbol{\hat{u}}+ \dot{\theta}\boldsymbol{\hat{z}}_1";
const EXAM_Z1_RATE: &str =
    r"\dot{\psi}\sin\theta\boldsymbol{\hat{u}}- \dot{\theta}\boldsymbol{\hat{w}}";
const EXAM_GRAVITY_MOMENT: &str = r"mg l \sin\theta\boldsymbol{\hat{u}}";

fn heavy_top_latex() -> Vec<String> {
    display_formulas(&latex_document(&derivation("heavy_top"), None))
}

fn assert_as_the_exam(what: &str, got: &str, exam: &str) {
    assert_eq!(squeeze(got), squeeze(exam), "{what}: got {got}");
}

/// The content of the boxed formula that `pick` selects.
fn boxed(formulas: &[String], what: &str, pick: impl Fn(&str) -> bool) -> String {
    let found: Vec<String> = formulas
        .iter()
        .filter_map(|f| boxed_content(f))
        .filter(|b| pick(b))
        .collect();
    assert!(!found.is_empty(), "no boxed {what} in {formulas:#?}");
    found[0].clone()
}

/// The right side of the last `=` of the formula starting with `start`.
fn last_side(formulas: &[String], start: &str) -> String {
    let f = formulas
        .iter()
        .find(|f| f.starts_with(start))
        .unwrap_or_else(|| panic!("no formula starts with {start}"));
    f.rsplit(" = ").next().expect("a side").to_string()
}

#[test]
fn the_velocity_and_acceleration_of_the_mass_center_are_the_exams() {
    let formulas = heavy_top_latex();
    let v = boxed(&formulas, "v_G", |b| b.starts_with(r"\boldsymbol{v}_G"));
    assert_as_the_exam("v_G", &v, EXAM_VELOCITY);
    let a = boxed(&formulas, "a_G", |b| b.starts_with(r"\boldsymbol{a}_G"));
    assert_as_the_exam("a_G", &a, EXAM_ACCELERATION);
}

#[test]
fn the_equations_of_motion_are_the_exams_1_2_3() {
    let formulas = heavy_top_latex();
    for (number, exam) in [(1, EXAM_PRECESSION), (2, EXAM_NUTATION), (3, EXAM_SPIN)] {
        let tag = format!(r"\quad ({number})");
        let f = formulas
            .iter()
            .find(|f| f.ends_with(&tag))
            .unwrap_or_else(|| panic!("no equation ({number})"));
        let content = boxed_content(f).expect("a boxed equation");
        assert_as_the_exam(&format!("({number})"), &content, exam);
    }
}

#[test]
fn the_gyroscopic_solution_is_the_exams() {
    let formulas = heavy_top_latex();
    let q5 = boxed(&formulas, "Q5 solution", |b| {
        b.starts_with(r"\dot{\phi} = ")
    });
    assert_as_the_exam("Q5", &q5, EXAM_GYROSCOPIC);
}

#[test]
fn the_angular_momentum_and_the_unit_vector_rates_are_the_exams() {
    let formulas = heavy_top_latex();
    let h = last_side(&formulas, r"\boldsymbol{H}_O = ");
    assert_as_the_exam("H_O", &h, EXAM_MOMENTUM);
    let w = last_side(&formulas, r"\frac{d\boldsymbol{\hat{w}}}{dt} = ");
    assert_as_the_exam("dw/dt", &w, EXAM_W_RATE);
    let z1 = last_side(&formulas, r"\frac{d\boldsymbol{\hat{z}}_1}{dt} = ");
    assert_as_the_exam("dz1/dt", &z1, EXAM_Z1_RATE);
}

#[test]
fn the_gravity_moment_is_the_exams() {
    let formulas = heavy_top_latex();
    let screw = formulas
        .iter()
        .find(|f| f.starts_with(r"\{{\cal A}_{\bar{1}\to 1}\} = "))
        .expect("the action screw");
    let sides = last_screw_sides(screw);
    assert_as_the_exam("M_O", &sides[1], EXAM_GRAVITY_MOMENT);
}

#[test]
fn the_heavy_top_equations_read_as_in_the_exam_in_text() {
    let text = text_document(&derivation("heavy_top"), Some(Section::Equations));
    for line in [
        "  (1)  (A sin²θ + C cos²θ) ψ̇ + C φ̇ cos θ = const",
        "  (2)  A θ̈ + (C − A) ψ̇² sin θ cos θ + C ψ̇ φ̇ sin θ = m g l sin θ",
        "  (3)  ψ̇ cos θ + φ̇ = const",
    ] {
        let line = decompose(line);
        assert!(
            text.lines().any(|l| l == line),
            "no line {line:?} in\n{text}"
        );
    }
}

#[test]
fn the_heavy_top_text_has_its_conditions_and_singular_configurations() {
    let text = text_document(&derivation("heavy_top"), None);
    for needle in [
        "assuming φ̇₀ ≠ 0, sin θ₀ ≠ 0:",
        "  φ̇ = φ̇₀,  θ = θ₀,  ψ̇ = m g l/(C φ̇₀)",
        "dividing by sin θ ≠ 0:",
        "  C² φ̇² ≥ 4 m g l(A − C) cos θ",
        "  sin θ = 0: θ = 0, π",
        "verified: its time derivative vanishes",
        "  (5)  F_u = m l(ψ̈ sin θ + 2 ψ̇ θ̇ cos θ)",
    ] {
        assert!(
            text.contains(&decompose(needle)),
            "no {needle:?} in\n{text}"
        );
    }
}

/// The sections a whole document prints: the exam's eight, and the
/// linearization when the model has a `linearize` statement.
fn printed_sections(d: &eom_mech::Derivation) -> Vec<Section> {
    Section::ALL
        .into_iter()
        .filter(|s| *s != Section::Linearization || !d.linearizations.is_empty())
        .collect()
}

#[test]
fn sections_come_in_the_exams_order() {
    for d in all_derivations() {
        let text = text_document(&d, None);
        let positions: Vec<usize> = printed_sections(&d)
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let heading = format!("\n{}. {}\n", i + 1, s.title());
                text.find(&heading)
                    .unwrap_or_else(|| panic!("{}: no heading {heading:?}", d.model.title))
            })
            .collect();
        assert!(
            positions.windows(2).all(|w| w[0] < w[1]),
            "{}",
            d.model.title
        );
    }
}

#[test]
fn only_one_section_is_printed_when_asked() {
    let d = derivation("heavy_top");
    for s in Section::ALL {
        let text = text_document(&d, Some(s));
        let latex = latex_document(&d, Some(s));
        for other in Section::ALL {
            let heading = format!(". {}\n", other.title());
            assert_eq!(
                text.contains(&heading),
                other == s,
                "text --only {s}: {other}"
            );
            let section = format!(". {}}}", other.title());
            assert_eq!(
                latex.contains(&section),
                other == s,
                "latex --only {s}: {other}"
            );
        }
        let json = json_document(&d, Some(s));
        let sections: Vec<&String> = json
            .as_object()
            .expect("an object")
            .keys()
            .filter(|k| k.parse::<Section>().is_ok())
            .collect();
        assert_eq!(sections, [s.name()], "json --only {s}");
        let how = json["how"].as_object().expect("a how object");
        assert!(
            how.keys().all(|k| k == s.name()),
            "json --only {s}: how of {:?}",
            how.keys().collect::<Vec<_>>()
        );
    }
}

#[test]
fn the_json_says_how_each_result_was_obtained() {
    for d in all_derivations() {
        let json = json_document(&d, None);
        let how = json["how"].as_object().expect("a how object");
        for section in d.sections() {
            let listed = how.get(section.name).and_then(|v| v.as_array());
            let listed = listed.map_or(0, Vec::len);
            assert_eq!(
                listed,
                section.steps.len(),
                "{}: {}",
                d.model.title,
                section.name
            );
        }
        let kinematics = how["kinematics"].as_array().unwrap();
        assert!(kinematics
            .iter()
            .all(|s| s["how"].as_str().is_some_and(|h| !h.is_empty())));
    }
}

#[test]
fn every_text_document_reads_in_80_columns_without_debug_output() {
    for d in all_derivations() {
        let text = text_document(&d, None);
        for line in text.lines() {
            assert!(
                columns(line) <= 80,
                "{}: {} columns: {line}",
                d.model.title,
                columns(line)
            );
        }
        for junk in [
            "Some(",
            "None",
            "Coord {",
            "UnitVector(",
            "FrameId(",
            "Expr {",
            "[\"",
            "\\u{",
        ] {
            assert!(!text.contains(junk), "{}: {junk} in\n{text}", d.model.title);
        }
    }
}

#[test]
fn every_latex_formula_is_ascii_on_one_line() {
    for d in all_derivations() {
        let latex = latex_document(&d, None);
        assert!(latex.is_ascii(), "{}", d.model.title);
        for f in display_formulas(&latex) {
            assert!(
                !f.contains('\n'),
                "{}: a wrapped formula {f}",
                d.model.title
            );
        }
    }
}

/// Every object with a `source` has the other two notations; a vector
/// has its terms.
fn check_expressions(v: &Value, count: &mut usize) {
    match v {
        Value::Object(map) => {
            if map.contains_key("source") {
                *count += 1;
                for key in ["source", "latex", "text"] {
                    assert!(map.get(key).is_some_and(Value::is_string), "{key} of {v}");
                }
                if let Some(terms) = map.get("terms") {
                    for t in terms.as_array().expect("a list of terms") {
                        assert!(t["unit_vector"].is_string(), "{t}");
                        assert!(t["coefficient"]["source"].is_string(), "{t}");
                    }
                }
            }
            map.values().for_each(|x| check_expressions(x, count));
        }
        Value::Array(items) => items.iter().for_each(|x| check_expressions(x, count)),
        _ => {}
    }
}

#[test]
fn every_json_expression_has_its_three_notations() {
    for d in all_derivations() {
        let json = json_document(&d, None);
        for s in printed_sections(&d) {
            assert!(json.get(s.name()).is_some(), "{}: no {s}", d.model.title);
        }
        let linearization = json.get(Section::Linearization.name());
        assert_eq!(
            linearization.is_some(),
            !d.linearizations.is_empty(),
            "{}: a linearization section without `linearize`, or none with it",
            d.model.title
        );
        let mut count = 0;
        check_expressions(&json, &mut count);
        // A one-coordinate pendulum has some 80, a top 300.
        assert!(count > 50, "{}: {count} expressions", d.model.title);
    }
}

#[test]
fn the_heavy_top_json_has_its_equations_integrals_and_reactions() {
    let json = json_document(&derivation("heavy_top"), None);
    let equations = json["equations"].as_array().expect("the equations");
    assert_eq!(equations.len(), 3);
    assert_eq!(equations[1]["axis"], "u");
    assert_eq!(equations[1]["rhs"]["source"], "m*g*l*sin(theta)");
    assert_eq!(equations[0]["first_integral"], 0);
    let integrals = json["integrals"]["first_integrals"]
        .as_array()
        .expect("integrals");
    assert_eq!(integrals.len(), 3);
    assert!(integrals.iter().all(|i| i["verified"] == true));
    assert_eq!(
        integrals[1]["expression"]["source"],
        "psi'*cos(theta) + phi'"
    );
    let reactions = json["reactions"]["values"].as_array().expect("reactions");
    assert_eq!(reactions.len(), 3);
    assert_eq!(
        json["kinematics"]["center_velocity"]["source"],
        "l*psi'*sin(theta)*u - l*theta'*w"
    );
    let singular = &json["solved"]["singularities"][0];
    assert_eq!(singular["factor"]["text"], "sin θ");
    assert_eq!(singular["zeros"][1]["source"], "pi");
}

/// The screws that the JSON of a section holds, each `{point, resultant,
/// moment}`, with where they are.
fn json_screws<'a>(v: &'a Value, path: &str, out: &mut Vec<(String, &'a Value)>) {
    match v {
        Value::Object(map) => {
            if ["point", "resultant", "moment"]
                .iter()
                .all(|k| map.contains_key(*k))
            {
                out.push((path.to_string(), v));
            }
            for (k, x) in map {
                json_screws(x, &format!("{path}.{k}"), out);
            }
        }
        Value::Array(items) => {
            for (i, x) in items.iter().enumerate() {
                json_screws(x, &format!("{path}[{i}]"), out);
            }
        }
        _ => {}
    }
}

/// Every screw of the derivation prints its moment in the text of its
/// section (wrapped or not; white space aside), and its resultant too
/// unless the exam names it `m v(G)`, `m a(G)` (the kinetic and dynamic
/// screws, in kinetics).
#[test]
fn every_screw_value_is_printed_in_its_text_section() {
    for d in all_derivations() {
        for s in Section::ALL {
            let text = text_document(&d, Some(s));
            let printed = squeeze(&text);
            let json = json_document(&d, Some(s));
            let mut screws = Vec::new();
            json_screws(&json, "", &mut screws);
            let sides: &[&str] = if s == Section::Kinetics {
                &["moment"]
            } else {
                &["resultant", "moment"]
            };
            for (path, screw) in screws {
                for side in sides {
                    let value = screw[*side]["text"].as_str().expect("a text");
                    assert!(
                        printed.contains(&squeeze(value)),
                        "{}, --only {s}: {path}.{side} = {value} is not printed in\n{text}",
                        d.model.title
                    );
                }
            }
        }
    }
}

/// A side of a displayed screw, `⎧ …` or `⎩ …`, and whether the next line
/// continues it.
fn screw_sides(part: &[&str]) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    for (i, line) in part.iter().enumerate() {
        let Some((_, side)) = line.split_once(['⎧', '⎩']) else {
            continue;
        };
        let mut side = side.trim().to_string();
        for next in &part[i + 1..] {
            let t = next.trim_start();
            if !(t.starts_with("+ ") || t.starts_with("\u{2212} ")) {
                break;
            }
            side.push(' ');
            side.push_str(t);
        }
        out.push((i, side));
    }
    out
}

/// A screw's side written by its name alone (`⎩ H(O)`, `⎩ M(O)`, with no
/// value after it) is the left side of a formula displayed above it in the
/// same part: no screw drops a value the document shows nowhere else. The
/// resultants `m v(G)`, `m a(G)` are products, not names.
#[test]
fn no_screw_side_is_a_bare_name_shown_nowhere_above() {
    for d in all_derivations() {
        for s in Section::ALL {
            let text = text_document(&d, Some(s));
            let lines: Vec<&str> = text.lines().collect();
            // Parts: what follows a heading's `---` rule.
            let mut starts: Vec<usize> = lines
                .iter()
                .enumerate()
                .filter(|(_, l)| !l.is_empty() && l.chars().all(|c| c == '-'))
                .map(|(i, _)| i + 1)
                .collect();
            starts.push(lines.len());
            for w in starts.windows(2) {
                let part = &lines[w[0]..w[1]];
                for (i, side) in screw_sides(part) {
                    // A value has a unit vector (hatted) or is 0.
                    let bare = side != "0" && !side.contains([' ', '\u{302}']);
                    if !bare {
                        continue;
                    }
                    let head = format!("  {side} = ");
                    assert!(
                        part[..i].iter().any(|l| l.starts_with(&head)),
                        "{}, --only {s}: the screw side {side} is printed without its value:\n{}",
                        d.model.title,
                        part.join("\n")
                    );
                }
            }
        }
    }
}
