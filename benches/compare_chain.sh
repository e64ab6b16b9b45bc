#!/usr/bin/env bash
# eom against SymPy and Pinocchio on the 3-D chain of N links on ball joints
# (`cargo run --release --example chain -- spatial N`, issue 16):
#
#   1. formation: SymPy's KanesMethod + kanes_equations (a whole process,
#      with the import, and the formation alone), N = 1..SYMPY_MAX_N, against
#      `eom derive` of the same model as a whole process, N = 1..EOM_MAX_N;
#   2. right-hand side: eom's generated rhs (rustc -O) against Pinocchio's
#      articulated-body algorithm (pinocchio.aba, RX-RY-RZ joints per link,
#      less the cost of a Python call), N = 1..RHS_MAX_N (eom's column for
#      N <= EOM_MAX_N, the N its derivation is run for).
#
# Every pair is first cross-checked: the accelerations at a random state and
# random parameters agree to 1e-9 relative, or the script stops.
#
#     bash benches/compare_chain.sh
#     SYMPY_MAX_N=3 bash benches/compare_chain.sh     # a shorter run
#
# Progress goes to stderr, the tables to stdout. Needs python3 (with venv),
# rustc, and network access to PyPI the first time; the virtual environment
# lives in the cargo target directory and is reused. Tunable through the
# environment: PYTHON, SYMPY_SPEC, NUMPY_SPEC, PIN_SPEC, SYMPY_MAX_N (5),
# SYMPY_RUNS (1), SYMPY_TIMEOUT (600 s per SymPy run), EOM_MAX_N (3),
# EOM_RUNS (3), EOM_TIMEOUT (600 s per `eom derive`), RHS_MAX_N (10),
# RHS_CALLS (100000 per batch), RHS_BATCHES (11), SEED (random).
# `eom derive` of the chain takes ~2 s at N = 2, ~20 s at N = 3 and many
# minutes at N = 4; SymPy's formation grows about as steeply.
# Not part of `cargo test`: it takes minutes and measures timings.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
target="${CARGO_TARGET_DIR:-$root/target}"
venv="$target/chain-venv"
python="${PYTHON:-python3}"
# Pinned so that quoted numbers can be reproduced; override to try another.
sympy_spec="${SYMPY_SPEC:-sympy==1.14.0}"
numpy_spec="${NUMPY_SPEC:-numpy==2.4.6}"
pin_spec="${PIN_SPEC:-pin==4.1.0}"
sympy_max_n="${SYMPY_MAX_N:-5}"
sympy_runs="${SYMPY_RUNS:-1}"
sympy_timeout="${SYMPY_TIMEOUT:-600}"
eom_max_n="${EOM_MAX_N:-3}"
eom_runs="${EOM_RUNS:-3}"
eom_timeout="${EOM_TIMEOUT:-600}"
rhs_max_n="${RHS_MAX_N:-10}"
rhs_calls="${RHS_CALLS:-100000}"
rhs_batches="${RHS_BATCHES:-11}"
seed="${SEED:-}"

for count in "$sympy_max_n" "$sympy_runs" "$sympy_timeout" "$eom_max_n" "$eom_runs" \
  "$eom_timeout" "$rhs_max_n" "$rhs_calls" "$rhs_batches"; do
  if ! [[ "$count" =~ ^[1-9][0-9]*$ ]]; then
    echo "compare_chain.sh: counts, sizes and timeouts must be whole numbers of at least 1, got '$count'" >&2
    exit 2
  fi
done
if [[ -n "$seed" && ! "$seed" =~ ^[0-9]+$ ]]; then
  echo "compare_chain.sh: SEED must be a whole number, got '$seed'" >&2
  exit 2
fi

log() { printf 'compare_chain.sh: %s\n' "$*" >&2; }

if ! "$venv/bin/python" -c 'import sympy, numpy, pinocchio' 2>/dev/null; then
  log "creating the virtual environment $venv"
  "$python" -m venv "$venv"
  log "installing $sympy_spec $numpy_spec $pin_spec"
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check \
    "$sympy_spec" "$numpy_spec" "$pin_spec" >&2
else
  log "reusing the virtual environment $venv"
fi
venv_python="$venv/bin/python"

log "building eom and the chain example (release)"
CARGO_TARGET_DIR="$target" cargo build --release --quiet -p eom-cli
CARGO_TARGET_DIR="$target" cargo build --release --quiet -p eom-tests --example chain
eom="$target/release/eom"
chain="$target/release/examples/chain"

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# Wall time of one run of "$@" in seconds, or "timeout"; bash's own clock.
wall_time() {
  local start end status=0
  start="$EPOCHREALTIME"
  timeout "$eom_timeout" "$@" >/dev/null || status=$?
  end="$EPOCHREALTIME"
  if ((status == 124)); then
    echo timeout
  elif ((status != 0)); then
    log "FAILED: $* exited with status $status"
    exit 1
  else
    echo "$start $end" | awk '{ printf "%.6f\n", $2 - $1 }'
  fi
}

# "N RUNS BEST MEDIAN" of `eom derive` of chainN.eom, or "N timeout"; on
# success the generated Rust module is left in chainN.rs.
time_eom_derive() {
  local n="$1" model="$work/chain$1.eom" times="$work/eom_times$1" t
  : >"$times"
  for ((k = 1; k <= eom_runs; k++)); do
    log "N = $n: \`eom derive\` run $k/$eom_runs (timeout $eom_timeout s)"
    t="$(wall_time "$eom" derive "$model" --format json)"
    if [[ "$t" == timeout ]]; then
      echo "$n timeout"
      return
    fi
    log "N = $n:   $t s"
    echo "$t" >>"$times"
  done
  timeout "$eom_timeout" "$eom" derive "$model" --format rust >"$work/chain$n.rs"
  sort -g "$times" |
    awk -v n="$n" '{ t[NR] = $1 } END { printf "%d %d %.6f %.6f\n", n, NR, t[1], t[int((NR + 1) / 2)] }'
}

for ((n = 1; n <= eom_max_n; n++)); do
  "$chain" spatial "$n" >"$work/chain$n.eom"
done
: >"$work/eom_derive"
for ((n = 1; n <= eom_max_n; n++)); do
  time_eom_derive "$n" >>"$work/eom_derive"
  if grep -q "^$n timeout" "$work/eom_derive"; then
    log "N = $n: \`eom derive\` timed out after $eom_timeout s; no larger N"
    break
  fi
done

"$venv_python" benches/compare_chain.py \
  --work "$work" \
  --eom-derive "$work/eom_derive" \
  --sympy-max "$sympy_max_n" \
  --sympy-runs "$sympy_runs" \
  --sympy-timeout "$sympy_timeout" \
  --rhs-max "$rhs_max_n" \
  --rhs-calls "$rhs_calls" \
  --rhs-batches "$rhs_batches" \
  ${seed:+--seed "$seed"}
