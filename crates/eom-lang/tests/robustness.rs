//! Bad input never panics: random bytes, random sequences of the language's
//! own tokens, mutations of the reference model, and the limits.
//!
//! `EOM_FUZZ_CASES=N` raises the number of random cases (the long fuzz run).

use eom_lang::limits::MAX_NESTING;
use eom_lang::{load, parse, ErrorCode};
use proptest::prelude::*;

fn vocabulary() -> Vec<&'static str> {
    eom_lang::KEYWORDS
        .iter()
        .chain(OTHER_TOKENS)
        .chain(VERSION_2_TOKENS)
        .copied()
        .collect()
}

const HEAVY_TOP: &str = include_str!("../../../models/heavy_top.eom");

/// Names, marks and near misses; with the language's own keywords
/// (`eom_lang::KEYWORDS`) they make the token sequences.
const OTHER_TOKENS: &[&str] = &[
    "and", "psi", "theta", "phi", "psi'", "theta''", "phi'_0", "theta_0", "t", "pi", "m", "g", "l",
    "A", "C", "N", "F_u", "u", "v", "w", "x0", "y0", "z0", "z1", "O", "G", "0", "1", "2", "a", "b",
    "sin", "cos", "tan", "sqrt", "dot", "cross", "omega", "alpha", "H", "D", "p", "T", "V", "12",
    "0.5", "1.2e-3", "4e-4", "0.0", "1e99999", "+", "-", "*", "/", "^", "(", ")", "[", "]", "{",
    "}", ",", "=", "'", "\"top\"", "\"", "#", "# note\n", "\n", "\n\n", " ", "\t", "\r\n", "kg",
    "m/s^2", "[kg*m^2]", "[N]", "[m]", "[1]", "[rad]", "_", "é", "\u{0}",
];

/// Words and lines of systems of bodies.
const VERSION_2_TOKENS: &[&str] = &[
    ";",
    "r",
    "kane",
    "lagrange",
    "newton-euler",
    "w1",
    "w1'",
    "bob",
    "x [m]",
    "H(O; 1)",
    "T(all)",
    "v(G, 1)",
    "r(G, O)",
    "\nbody 1 {\n",
    "\nparticle bob mass m at G\n",
    "\nspeeds w1 = psi', w2 = theta', w3 = phi'\n",
    "\njoint revolute at O between 0 and 1 about z0 reaction N*z0\n",
    "\nequations of 1, all moment at O on z0\n",
];

fn cases(default: u32) -> u32 {
    std::env::var("EOM_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn config(default: u32) -> ProptestConfig {
    ProptestConfig {
        cases: cases(default),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

fn tokens() -> impl Strategy<Value = String> {
    let words = vocabulary();
    prop::collection::vec((0..words.len(), prop::bool::ANY), 0..80).prop_map(move |picks| {
        let mut text = String::new();
        for (index, spaced) in picks {
            text.push_str(words[index]);
            if spaced {
                text.push(' ');
            }
        }
        text
    })
}

/// The reference model with a few token-sized edits.
fn mutated_model() -> impl Strategy<Value = String> {
    mutated(HEAVY_TOP)
}

/// A model of every version-2 statement (the fuzzing seed).
const SYSTEMS: &str = include_str!("../../../fuzz/seeds/systems.eom");

/// `model` with a few token-sized edits.
fn mutated(model: &'static str) -> impl Strategy<Value = String> {
    let words = vocabulary();
    prop::collection::vec((0..model.len(), 0..words.len(), 0usize..4), 1..6).prop_map(
        move |edits| {
            let mut text = model.to_string();
            for (at, token, removed) in edits {
                let mut at = at.min(text.len());
                while !text.is_char_boundary(at) {
                    at -= 1;
                }
                let mut end = (at + removed).min(text.len());
                while !text.is_char_boundary(end) {
                    end += 1;
                }
                text.replace_range(at..end, words[token]);
            }
            text
        },
    )
}

/// Every error has a code, a message, and a position inside the text.
fn assert_well_formed(source: &[u8]) {
    if let Err(errors) = load("fuzz.eom", source) {
        assert!(!errors.is_empty());
        for error in errors.items() {
            assert!(error.line >= 1 && error.column >= 1);
            assert!(error.span.start <= source.len(), "{error:?}");
            assert!(!error.message.is_empty());
            let _ = error.render();
        }
    }
}

proptest! {
    #![proptest_config(config(512))]

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        assert_well_formed(&bytes);
    }

    #[test]
    fn random_token_sequences_never_panic(text in tokens()) {
        assert_well_formed(text.as_bytes());
    }

    #[test]
    fn mutated_models_never_panic(text in mutated_model()) {
        assert_well_formed(text.as_bytes());
    }

    #[test]
    fn mutated_systems_never_panic(text in mutated(SYSTEMS)) {
        assert_well_formed(text.as_bytes());
    }
}

fn first_code(source: &str) -> ErrorCode {
    match parse(source.as_bytes()) {
        Ok(_) => panic!("should be rejected"),
        Err(errors) => errors.items()[0].code,
    }
}

#[test]
fn one_hundred_thousand_parentheses_are_a_nesting_error() {
    let source = format!("check x = {}", "(".repeat(100_000));
    assert_eq!(first_code(&source), ErrorCode::NestingTooDeep);
    let closed = format!("check x = {}x{}", "(".repeat(100_000), ")".repeat(100_000));
    assert_eq!(first_code(&closed), ErrorCode::NestingTooDeep);
}

#[test]
fn long_runs_of_signs_and_powers_are_nesting_errors() {
    assert_eq!(
        first_code(&format!("check x = {}x", "-".repeat(100_000))),
        ErrorCode::NestingTooDeep
    );
    assert_eq!(
        first_code(&format!("check x = {}x", "- ".repeat(100_000))),
        ErrorCode::NestingTooDeep
    );
    let tower = format!("check x = x{}", "^x".repeat(100_000));
    assert_eq!(first_code(&tower), ErrorCode::NestingTooDeep);
}

#[test]
fn nesting_up_to_the_limit_is_accepted() {
    // The referential line keeps this a complete model; the check line is
    // the deep one (a statement outside any block).
    let depth = MAX_NESTING;
    let deep = format!("{}pi{}", "(".repeat(depth), ")".repeat(depth));
    let model = HEAVY_TOP.replace(
        "approximate H(O) = C*phi'*z1",
        &format!("check integral {deep}"),
    );
    let parsed = parse(model.as_bytes());
    assert!(
        parsed.is_ok(),
        "{}",
        parsed.err().map(|e| e.render()).unwrap_or_default()
    );
    let tower = format!("check integral pi{}", "^1".repeat(depth));
    let model = HEAVY_TOP.replace("approximate H(O) = C*phi'*z1", &tower);
    assert!(load("m", model.as_bytes()).is_ok());
    let too_deep = format!("check integral pi{}", "^1".repeat(depth + 1));
    let model = HEAVY_TOP.replace("approximate H(O) = C*phi'*z1", &too_deep);
    assert_eq!(first_code(&model), ErrorCode::NestingTooDeep);
}

#[test]
fn long_flat_expressions_are_not_nesting() {
    let terms = vec!["m*l"; 100_000].join(" + ");
    let model = HEAVY_TOP.replace(
        "approximate H(O) = C*phi'*z1",
        &format!("check integral {terms}"),
    );
    let model = load("m", model.as_bytes()).expect("a long flat sum checks");
    assert_eq!(model.checks.len(), 1);
}

#[test]
fn twenty_megabytes_is_the_size_error() {
    let big = "# padding\n".repeat(2 * 1024 * 1024);
    assert!(big.len() >= 20_000_000);
    assert_eq!(first_code(&big), ErrorCode::InputTooLarge);
}

#[test]
fn invalid_utf8_reports_the_byte_offset() {
    let mut bytes = HEAVY_TOP.as_bytes().to_vec();
    bytes.insert(100, 0xC3); // a lead byte without its continuation
    bytes.insert(101, b'(');
    let errors = parse(&bytes).unwrap_err();
    let error = &errors.items()[0];
    assert_eq!(error.code, ErrorCode::NotUtf8);
    assert_eq!(error.span.start, 100);
    assert!(error.message.contains("offset 100"));
}

#[test]
fn just_below_the_size_limit_is_read() {
    let mut text = HEAVY_TOP.to_string();
    let padding = eom_lang::limits::MAX_INPUT_BYTES - text.len();
    text.push_str(&" ".repeat(padding));
    assert!(load("m", text.as_bytes()).is_ok());
}

#[test]
fn large_models_stay_fast() {
    // A chain of many frames, and many errors that each want a hint.
    let frames = 10_000;
    let mut text = String::from("referential f0 (e0, k0, z)\ncoordinates q\nparameters m\n");
    for i in 1..=frames {
        text.push_str(&format!(
            "frame f{i} (e{i}, k{i}, z) = rotate f{} by q about z\n",
            i - 1
        ));
    }
    text.push_str(&format!("point O fixed in f0\nbody f{frames} {{\n mass m\n center G = O\n inertia at G in f{frames} = diag(m, m, m)\n}}\n"));
    let started = std::time::Instant::now();
    let model = load("chain", text.as_bytes()).expect("a long chain checks");
    assert_eq!(model.frames.len(), frames + 1);
    let broken: String = (0..frames)
        .map(|i| format!("check integral unknown{i}\n"))
        .collect();
    let errors = load("chain", format!("{text}{broken}").as_bytes()).unwrap_err();
    assert_eq!(errors.len(), frames);
    assert!(
        started.elapsed().as_secs() < 30,
        "took {:?}",
        started.elapsed()
    );
}
