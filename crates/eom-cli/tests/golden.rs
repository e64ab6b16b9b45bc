//! Golden files: every output of every model in `models/`, byte for byte.
//!
//! `tests/golden/NAME/` holds what the `eom` binary printed for
//! `models/NAME.eom` when the goldens were last blessed:
//!
//! - `derive.txt`, `derive.tex`, `derive.json`, `derive.rs`: `eom derive
//!   models/NAME.eom` with no `--format`, then `--format latex`, `json`,
//!   `rust`;
//! - `basis-FRAME.txt`, `basis-FRAME.json`: `--basis FRAME` (and
//!   `--format json --basis FRAME`) for every frame of the model, the names
//!   after `referential` and `frame` in the model file;
//! - `section-SECTION.txt`: `--only SECTION` for each of the eight
//!   sections, so that a change in one section shows there alone;
//! - `check.txt`: `eom check models/NAME.eom`; every check of every model
//!   must hold (asserted, besides the bytes);
//! - `simulate.csv`, `simulate.json`: `eom simulate models/NAME.eom` with
//!   the default options, then `--format json`; `simulate.svg`: the file
//!   `--plot` writes (plotters' SVG backend, deterministic run to run);
//! - `FILE.exit`, only for a run that exits nonzero or says something on
//!   stderr: its exit code and its stderr (less the progress line, which
//!   depends on the clock); the run's stdout, if any, is still in `FILE`.
//!
//! Systems of bodies are in `models/systems/`, constrained systems in
//! `models/constraints/`, models with `linearize` in `models/stability/`;
//! their goldens in `tests/golden/DIR/` (`golden_in!`), with
//! `section-linearization.txt` besides; for the outputs a system
//! does not have yet, the `.exit` file records the refusal.
//!
//! Each model has its own test (`golden!` below), which runs the binary for
//! every output and compares it with the directory: a differing, missing or
//! extra file fails, naming the file and showing its first differing line.
//! `every_model_has_goldens` fails when `models/` has a model without a
//! golden directory or `golden!` entry, or the other way round, so a new
//! model comes with its goldens. `eom derive` without a model (the embedded
//! heavy top) must print `heavy_top/derive.txt`.
//!
//! The runs are the ones the goldens were made with: from the workspace
//! root, the model named `models/NAME.eom` (outputs and errors may quote
//! the path).
//!
//! To regenerate on purpose:
//!
//! ```sh
//! EOM_BLESS_GOLDEN=1 cargo test -p eom-cli --test golden
//! ```
//!
//! rewrites every directory (the files of a directory are replaced by the
//! current outputs) instead of comparing. Do it only when an issue asks for
//! an output change, and review every diff (`git diff --stat
//! crates/eom-cli/tests/golden`, then each file) before committing: a
//! version-1 model's outputs are meant to stay byte-identical.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// One test per model, named after it; `MODELS` lists them all.
macro_rules! golden {
    ($($model:ident),* $(,)?) => {
        const MODELS: &[&str] = &[$(stringify!($model)),*];
        $(
            #[test]
            fn $model() {
                check_model(stringify!($model));
            }
        )*
    };
}

golden!(
    asymmetric_top,
    cardan_products,
    driven_shaft_rod,
    free_body_zyx,
    heavy_top,
    rotating_shaft_rod,
    spherical_pendulum,
    torque_free_body,
    torsion_pendulum,
    viscous_top,
);

/// One test per model of `models/DIR/`, in a module named DIR; the list
/// names them all (`DIR/NAME`).
macro_rules! golden_in {
    ($dir:ident, $list:ident: $($model:ident),* $(,)?) => {
        const $list: &[&str] = &[$(concat!(stringify!($dir), "/", stringify!($model))),*];
        mod $dir {
            $(
                #[test]
                fn $model() {
                    super::check_model(concat!(stringify!($dir), "/", stringify!($model)));
                }
            )*
        }
    };
}

golden_in!(
    systems,
    SYSTEMS: cart_pendulum,
    double_pendulum,
    elastic_pendulum,
    euler_equations,
    gyroscope_gimbals,
    rod_chain,
    spacecraft_wheel,
    spatial_arm,
    top_on_table,
    triple_pendulum,
    two_link_arm,
    welded_pendulum,
);

golden_in!(
    constraints,
    CONSTRAINTS: chaplygin_sleigh,
    four_bar,
    rolling_ball,
    rolling_cylinder,
    rolling_disc,
    slider_crank,
    tilted_wheel,
);

golden_in!(
    stability,
    STABILITY: double_pendulum,
    heavy_top_precession,
    platform_pendulum,
    rolling_disc_upright,
    sleeping_top,
);

/// The directories of `models/` with models of their own.
const MODEL_DIRS: [&str; 3] = ["systems", "constraints", "stability"];

/// The sections of `--only`.
const SECTIONS: [&str; 8] = [
    "kinematics",
    "kinetics",
    "actions",
    "equations",
    "integrals",
    "reactions",
    "approximations",
    "solved",
];

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn golden_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

fn blessing() -> bool {
    std::env::var_os("EOM_BLESS_GOLDEN").is_some_and(|v| v == "1")
}

/// `eom ARGS` run from the workspace root.
fn eom(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_eom"))
        .args(args)
        .current_dir(workspace_root())
        .output()
        .unwrap_or_else(|e| panic!("eom {}: {e}", args.join(" ")))
}

/// The frames of a model: the names after `referential` and `frame`.
fn frames(source: &str) -> Vec<String> {
    source
        .lines()
        .filter_map(|line| {
            let line = line.split('#').next().unwrap_or("");
            let mut words = line.split_whitespace();
            match words.next() {
                Some("referential" | "frame") => words.next(),
                _ => None,
            }
        })
        .map(|name| name.split('(').next().unwrap_or(name).to_string())
        .filter(|name| !name.is_empty())
        .collect()
}

/// stderr without the progress line (`\r`-started, rewritten in place and
/// blanked at the end, shown only for a run past its first second): what
/// follows the last `\r` of a line is what the terminal shows.
fn stderr_without_progress(stderr: &[u8]) -> String {
    String::from_utf8_lossy(stderr)
        .split_inclusive('\n')
        .map(|line| line.rsplit('\r').next().unwrap_or(line))
        .filter(|line| !line.is_empty())
        .collect()
}

/// Files of a model's golden directory, by name.
type Files = BTreeMap<String, Vec<u8>>;

/// Records a run: its stdout in `file` (if it succeeded or printed
/// something), and `file.exit` if it exited nonzero or wrote to stderr.
fn record(files: &mut Files, file: &str, output: &Output) {
    let stderr = stderr_without_progress(&output.stderr);
    let ok = output.status.success();
    if ok || !output.stdout.is_empty() {
        files.insert(file.to_string(), output.stdout.clone());
    }
    if !ok || !stderr.is_empty() {
        let code = output.status.code().map_or_else(
            || "none (killed by a signal)".to_string(),
            |c| c.to_string(),
        );
        files.insert(
            format!("{file}.exit"),
            format!("exit code: {code}\nstderr:\n{stderr}").into_bytes(),
        );
    }
}

/// Every output of `models/NAME.eom`, as the golden directory holds them.
fn outputs(name: &str) -> Files {
    let model = format!("models/{name}.eom");
    let source = std::fs::read_to_string(workspace_root().join(&model))
        .unwrap_or_else(|e| panic!("{model}: {e}"));
    let mut files = Files::new();
    let derive: [(&str, &[&str]); 4] = [
        ("derive.txt", &[]),
        ("derive.tex", &["--format", "latex"]),
        ("derive.json", &["--format", "json"]),
        ("derive.rs", &["--format", "rust"]),
    ];
    for (file, options) in derive {
        let args = [&["derive", model.as_str()], options].concat();
        record(&mut files, file, &eom(&args));
    }
    for frame in frames(&source) {
        let text = eom(&["derive", &model, "--basis", &frame]);
        record(&mut files, &format!("basis-{frame}.txt"), &text);
        let json = eom(&["derive", &model, "--format", "json", "--basis", &frame]);
        record(&mut files, &format!("basis-{frame}.json"), &json);
    }
    // The linearization section came with version 2: a version-1 model's
    // golden directory keeps its eight.
    let sections = SECTIONS
        .iter()
        .chain(name.contains('/').then_some(&"linearization"));
    for section in sections {
        let only = eom(&["derive", &model, "--only", section]);
        record(&mut files, &format!("section-{section}.txt"), &only);
    }
    record(&mut files, "check.txt", &eom(&["check", &model]));
    record(&mut files, "simulate.csv", &eom(&["simulate", &model]));
    let json = eom(&["simulate", &model, "--format", "json"]);
    record(&mut files, "simulate.json", &json);
    // The plot goes to a file: the path is not in the SVG, only its bytes
    // are kept (the run's stdout is simulate.csv's).
    // A system's name holds a `/` (`systems/NAME`): flattened, so that the
    // file is in the temporary directory itself.
    let file = format!(
        "eom-golden-{}-{}.svg",
        std::process::id(),
        name.replace('/', "-")
    );
    let svg = std::env::temp_dir().join(file);
    let _ = std::fs::remove_file(&svg);
    let plot = eom(&["simulate", &model, "--plot", svg.to_str().unwrap()]);
    if plot.status.success() {
        let bytes = std::fs::read(&svg).unwrap_or_else(|e| panic!("{}: {e}", svg.display()));
        files.insert("simulate.svg".to_string(), bytes);
    } else {
        let mut failed = Files::new();
        record(&mut failed, "simulate.svg", &plot);
        files.extend(failed.into_iter().filter(|(f, _)| f.ends_with(".exit")));
    }
    let _ = std::fs::remove_file(&svg);
    files
}

/// The files of a golden directory (empty if it does not exist).
fn golden_files(dir: &Path) -> Files {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Files::new();
    };
    entries
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            let bytes = std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            (name, bytes)
        })
        .collect()
}

/// A short piece of `line` around character `column`, in backticks, its
/// end of line dropped and its other control characters escaped.
fn excerpt(line: &str, column: usize) -> String {
    const CONTEXT: usize = 60;
    let chars: Vec<char> = line.trim_end_matches('\n').chars().collect();
    let start = column.saturating_sub(CONTEXT);
    let end = (column + CONTEXT).min(chars.len()).max(start);
    let mut s = String::from("`");
    if start > 0 {
        s.push('…');
    }
    for c in &chars[start..end] {
        if c.is_control() {
            s.extend(c.escape_debug());
        } else {
            s.push(*c);
        }
    }
    if end < chars.len() {
        s.push('…');
    }
    s.push('`');
    s
}

/// Where two files first differ: the line number and both versions of it.
fn first_difference(golden: &[u8], actual: &[u8]) -> String {
    let golden = String::from_utf8_lossy(golden);
    let actual = String::from_utf8_lossy(actual);
    let mut g = golden.split_inclusive('\n');
    let mut a = actual.split_inclusive('\n');
    let mut number = 1;
    loop {
        match (g.next(), a.next()) {
            (Some(gl), Some(al)) if gl == al => number += 1,
            (None, None) => return "the files differ only in bytes that are not UTF-8".into(),
            (gl, al) => {
                let column = match (gl, al) {
                    (Some(gl), Some(al)) => gl
                        .chars()
                        .zip(al.chars())
                        .take_while(|(x, y)| x == y)
                        .count(),
                    _ => 0,
                };
                let show =
                    |l: Option<&str>| l.map_or("(end of file)".to_string(), |l| excerpt(l, column));
                let line = |l: Option<&str>| l.map(|l| l.trim_end_matches('\n').to_string());
                let only_newline = if gl.is_some() && line(gl) == line(al) {
                    " (only the end of line differs)"
                } else {
                    ""
                };
                return format!(
                    "first difference at line {number}, column {}{only_newline}:\n      \
                     golden: {}\n      actual: {}",
                    column + 1,
                    show(gl),
                    show(al)
                );
            }
        }
    }
}

fn check_model(name: &str) {
    let dir = golden_root().join(name);
    let actual = outputs(name);
    let checks = String::from_utf8_lossy(&actual["check.txt"]).into_owned();
    assert!(
        checks.ends_with(" 0 failed\n") && !actual.contains_key("check.txt.exit"),
        "models/{name}.eom: a check fails:\n{checks}"
    );
    if blessing() {
        std::fs::create_dir_all(&dir).unwrap();
        for file in golden_files(&dir).keys() {
            std::fs::remove_file(dir.join(file)).unwrap();
        }
        for (file, bytes) in &actual {
            std::fs::write(dir.join(file), bytes).unwrap();
        }
        return;
    }
    let golden = golden_files(&dir);
    let mut problems = Vec::new();
    for (file, bytes) in &actual {
        match golden.get(file) {
            None => problems.push(format!("  {file}: no golden file (the run produced it)")),
            Some(g) if g != bytes => {
                problems.push(format!("  {file}: {}", first_difference(g, bytes)))
            }
            Some(_) => {}
        }
    }
    for file in golden.keys().filter(|f| !actual.contains_key(*f)) {
        problems.push(format!(
            "  {file}: a golden file the runs no longer produce"
        ));
    }
    assert!(
        problems.is_empty(),
        "models/{name}.eom: the outputs differ from tests/golden/{name}/:\n{}\n\
         (an intended output change: EOM_BLESS_GOLDEN=1 cargo test -p eom-cli --test golden, \
         and review every diff)",
        problems.join("\n")
    );
}

#[test]
fn every_model_has_goldens() {
    let stems = |dir: &Path, want_dirs: bool| -> BTreeSet<String> {
        std::fs::read_dir(dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .map(|e| e.unwrap().path())
            .filter(|p| {
                if want_dirs {
                    p.is_dir()
                } else {
                    p.extension().is_some_and(|x| x == "eom")
                }
            })
            .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
            .collect()
    };
    let mut models = stems(&workspace_root().join("models"), false);
    for dir in MODEL_DIRS {
        let found = stems(&workspace_root().join("models").join(dir), false);
        models.extend(found.into_iter().map(|m| format!("{dir}/{m}")));
    }
    let listed: BTreeSet<String> = MODELS
        .iter()
        .chain(SYSTEMS)
        .chain(CONSTRAINTS)
        .chain(STABILITY)
        .map(|m| m.to_string())
        .collect();
    let mut problems = Vec::new();
    for m in models.difference(&listed) {
        problems.push(format!(
            "models/{m}.eom is not in golden!(...): add it, then bless its goldens"
        ));
    }
    for m in listed.difference(&models) {
        problems.push(format!(
            "golden!(...) lists {m}, but models/{m}.eom does not exist"
        ));
    }
    if !blessing() {
        let mut dirs = stems(&golden_root(), true);
        for dir in MODEL_DIRS {
            dirs.remove(dir);
            let found = stems(&golden_root().join(dir), true);
            dirs.extend(found.into_iter().map(|m| format!("{dir}/{m}")));
        }
        for m in models.difference(&dirs) {
            problems.push(format!(
                "models/{m}.eom has no tests/golden/{m}/: bless its goldens \
                 (EOM_BLESS_GOLDEN=1 cargo test -p eom-cli --test golden)"
            ));
        }
        for m in dirs.difference(&models) {
            problems.push(format!(
                "tests/golden/{m}/ has no model models/{m}.eom: remove the directory"
            ));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn the_embedded_model_is_the_heavy_top() {
    let embedded = eom(&["derive"]);
    assert!(
        embedded.status.success(),
        "{}",
        stderr_without_progress(&embedded.stderr)
    );
    let expected = if blessing() {
        eom(&["derive", "models/heavy_top.eom"]).stdout
    } else {
        let path = golden_root().join("heavy_top/derive.txt");
        std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
    };
    assert!(
        embedded.stdout == expected,
        "`eom derive` differs from heavy_top/derive.txt: {}",
        first_difference(&expected, &embedded.stdout)
    );
}
