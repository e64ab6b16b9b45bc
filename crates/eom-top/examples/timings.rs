//! In-process timings for `benches/compare_sympy.sh`, as `key value` lines:
//!
//! - `derive_min_ns`, `derive_median_ns`: the heavy top's whole derivation
//!   from text (parse and check, lower, derive), like the
//!   `text to derivation, heavy top` bench of `eom-mech`;
//! - `rhs_min_ns`, `rhs_median_ns`: one call of the generated
//!   `eom_top::heavy_top::rhs`, over `rhs_batches` batches of `rhs_calls`
//!   calls in all.
//!
//! With `--eval m g l A C psi theta phi psi' theta' phi'` it instead prints
//! `rhs` and the six components of the generated right-hand side at that
//! state (shortest round-trip decimals), for the script's cross-check
//! against SymPy.
//!
//! Run with `cargo run --release -p eom-top --example timings`.

use std::hint::black_box;
use std::time::{Duration, Instant};

use eom_top::heavy_top::{rhs, Parameters, Params, INITIAL_STATE, N};

// The allocator of the `eom` binary, so that the in-process time is the
// time of the code `eom derive` runs.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

const HEAVY_TOP: &str = include_str!("../../../models/heavy_top.eom");

/// Derivations run before timing (caches, page faults, allocator warm-up).
const DERIVE_WARMUP: usize = 20;
/// Derivations timed one by one; about 2 ms each.
const DERIVE_RUNS: usize = 300;
/// Batches of `rhs` calls; each batch gives one per-call time.
const RHS_BATCHES: usize = 7;
/// Calls per batch: long enough that the clock's resolution and the loop's
/// start are negligible.
const RHS_CALLS: u32 = 10_000_000;

fn derive_from_text() {
    let checked =
        eom_lang::load("heavy_top.eom", black_box(HEAVY_TOP).as_bytes()).expect("the model checks");
    let model = eom_mech::lower(&checked).expect("the model lowers");
    black_box(eom_mech::derive(&model).expect("the model derives"));
}

fn nanos(d: Duration) -> f64 {
    d.as_secs_f64() * 1e9
}

/// (min, median) of the samples; sorts them.
fn min_median(samples: &mut [f64]) -> (f64, f64) {
    samples.sort_by(f64::total_cmp);
    (samples[0], samples[samples.len() / 2])
}

fn time_derivation() -> (f64, f64) {
    for _ in 0..DERIVE_WARMUP {
        derive_from_text();
    }
    let mut samples: Vec<f64> = (0..DERIVE_RUNS)
        .map(|_| {
            let start = Instant::now();
            derive_from_text();
            nanos(start.elapsed())
        })
        .collect();
    min_median(&mut samples)
}

/// One batch of `RHS_CALLS` calls, in ns per call. The state moves a little
/// at every call (θ and ψ̇ drift, staying far from the singular θ = 0), so
/// the compiler can neither hoist the call out of the loop nor fold it, and
/// every result feeds a sum that is kept alive.
fn rhs_batch(p: &Params) -> f64 {
    let mut state = black_box(INITIAL_STATE);
    let step = black_box(1e-9);
    let mut sum = 0.0;
    let start = Instant::now();
    for _ in 0..RHS_CALLS {
        state[1] += step;
        state[3] += step;
        let d = rhs(black_box(p), 0.0, black_box(&state)).expect("regular state");
        sum += black_box(d)[3];
    }
    let elapsed = start.elapsed();
    black_box(sum);
    nanos(elapsed) / f64::from(RHS_CALLS)
}

fn time_rhs() -> (f64, f64) {
    let p = Params::default();
    rhs_batch(&p); // warm-up
    let mut samples: Vec<f64> = (0..RHS_BATCHES).map(|_| rhs_batch(&p)).collect();
    min_median(&mut samples)
}

/// `--eval`: the generated right-hand side at the given parameters and state.
fn eval(args: &[String]) -> Result<(), String> {
    let numbers = args
        .iter()
        .map(|a| a.parse::<f64>().map_err(|e| format!("{a:?}: {e}")))
        .collect::<Result<Vec<f64>, String>>()?;
    let [m, g, l, a, c, state @ ..] = numbers.as_slice() else {
        return Err("expected m g l A C and 6 state values".into());
    };
    let state: [f64; 2 * N] = state
        .try_into()
        .map_err(|_| "expected m g l A C and 6 state values".to_string())?;
    let p = Params::new(Parameters::from_values([*m, *g, *l, *a, *c]));
    let d = rhs(&p, 0.0, &state).map_err(|e| e.to_string())?;
    let values: Vec<String> = d.iter().map(|x| format!("{x:?}")).collect();
    println!("rhs {}", values.join(" "));
    Ok(())
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().map(String::as_str) == Some("--eval") {
        if let Err(e) = eval(&args[1..]) {
            eprintln!("timings --eval: {e}");
            std::process::exit(2);
        }
        return;
    }
    let (derive_min, derive_median) = time_derivation();
    println!("derive_runs {DERIVE_RUNS}");
    println!("derive_min_ns {derive_min:.0}");
    println!("derive_median_ns {derive_median:.0}");
    let (rhs_min, rhs_median) = time_rhs();
    println!("rhs_batches {RHS_BATCHES}");
    println!("rhs_calls {}", u64::from(RHS_CALLS) * RHS_BATCHES as u64);
    println!("rhs_min_ns {rhs_min:.3}");
    println!("rhs_median_ns {rhs_median:.3}");
}
