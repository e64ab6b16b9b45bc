#!/usr/bin/env bash
# eom against SymPy's sympy.physics.mechanics on the heavy symmetric top
# (models/heavy_top.eom): the derivation as a whole process and in-process,
# and one call of the right-hand side [q', q''].
#
#     bash benches/compare_sympy.sh
#
# Progress goes to stderr, the table to stdout. Needs python3 (with venv)
# and network access to PyPI the first time; the virtual environment lives
# in the cargo target directory and is reused. Tunable through the
# environment: PYTHON, SYMPY_SPEC, EOM_RUNS, EOM_TIMING_PROCESSES, SYMPY_RUNS,
# SYMPY_REPEATS.
# Not part of `cargo test`: it takes a minute or two and measures timings.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
target="${CARGO_TARGET_DIR:-$root/target}"
venv="$target/sympy-venv"
python="${PYTHON:-python3}"
# Pinned so that quoted numbers can be reproduced; override to try another.
sympy_spec="${SYMPY_SPEC:-sympy==1.14.0}"
eom_runs="${EOM_RUNS:-101}"
sympy_runs="${SYMPY_RUNS:-3}"
sympy_repeats="${SYMPY_REPEATS:-3}"
eom_timing_processes="${EOM_TIMING_PROCESSES:-3}"
for count in "$eom_runs" "$eom_timing_processes" "$sympy_runs" "$sympy_repeats"; do
  if ! [[ "$count" =~ ^[1-9][0-9]*$ ]]; then
    echo "compare_sympy.sh: run counts must be whole numbers of at least 1, got '$count'" >&2
    exit 2
  fi
done

log() { printf 'compare_sympy.sh: %s\n' "$*" >&2; }

if ! "$venv/bin/python" -c 'import sympy' 2>/dev/null; then
  log "creating the virtual environment $venv"
  "$python" -m venv "$venv"
  log "installing $sympy_spec"
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check "$sympy_spec" >&2
else
  log "reusing the virtual environment $venv"
fi
venv_python="$venv/bin/python"

log "building eom and the timings example (release)"
# Two invocations, not one: each is the exact build a user would do, and
# they share the dependencies already compiled.
CARGO_TARGET_DIR="$target" cargo build --release --quiet -p eom-cli
CARGO_TARGET_DIR="$target" cargo build --release --quiet -p eom-top --example timings
eom="$target/release/eom"
timings="$target/release/examples/timings"

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

log "timing eom's derivation and generated rhs in-process, best of $eom_timing_processes processes"
# Several processes, the best of each line: one process in a few lands in a
# slow mode of this virtual machine (the same binary's rhs reads 11 ns or
# 16 ns, run to run), which best-of-batches inside one process cannot see.
for ((i = 0; i < eom_timing_processes; i++)); do
  "$timings" >"$work/eom_timings_$i"
done
cat "$work"/eom_timings_* |
  awk '{ if (!($1 in best) || $2 < best[$1]) best[$1] = $2 } END { for (k in best) print k, best[k] }' \
    >"$work/eom_timings"
echo "processes $eom_timing_processes" >>"$work/eom_timings"

# Wall time of "$@" run $runs times, one line of seconds per run, with
# bash's own clock: no process is started to read it.
wall_times() {
  local runs="$1" out="$2"
  shift 2
  local start end
  : >"$out"
  for ((i = 0; i < runs; i++)); do
    start="$EPOCHREALTIME"
    "$@" >/dev/null
    end="$EPOCHREALTIME"
    echo "$start $end" | awk '{ printf "%.9f\n", $2 - $1 }' >>"$out"
  done
}

# "RUNS MIN MEDIAN" of a file of times.
summary() {
  sort -g "$1" |
    awk '{ t[NR] = $1 } END { printf "%d %.9f %.9f\n", NR, t[1], t[int((NR + 1) / 2)] }'
}

log "timing \`eom derive\` as a whole process, $eom_runs runs"
"$eom" derive >/dev/null # warm the page cache
wall_times "$eom_runs" "$work/eom_process" "$eom" derive
read -r -a eom_process <<<"$(summary "$work/eom_process")"
log "timing \`eom derive --only equations\` as a whole process, $eom_runs runs"
wall_times "$eom_runs" "$work/eom_equations" "$eom" derive --only equations
read -r -a eom_equations <<<"$(summary "$work/eom_equations")"

log "timing \`python compare_sympy.py --derive-only\` as a whole process, $sympy_runs runs"
wall_times "$sympy_runs" "$work/sympy_process" "$venv_python" benches/compare_sympy.py --derive-only
read -r -a sympy_process <<<"$(summary "$work/sympy_process")"

# Peak resident memory in KiB of one run, 0 without GNU time (the row is
# then left out). Measured from a small parent: a child forked from a large
# one (Python with SymPy loaded) reports the parent's size as its own peak.
peak_memory() {
  local out="$work/peak_memory"
  if [[ ! -x /usr/bin/time ]]; then
    echo 0
    return
  fi
  if ! /usr/bin/time -f %M -o "$out" "$@" >/dev/null 2>"$work/peak_memory_stderr"; then
    echo "compare_sympy.sh: FAILED: $* exited with an error:" >&2
    cat "$work/peak_memory_stderr" >&2
    exit 1
  fi
  tail -n 1 "$out"
}
log "measuring the peak memory of one whole process each"
eom_memory="$(peak_memory "$eom" derive)"
sympy_memory="$(peak_memory "$venv_python" benches/compare_sympy.py --derive-only)"

"$venv_python" benches/compare_sympy.py \
  --repeats "$sympy_repeats" \
  --timings-bin "$timings" \
  --eom-timings "$work/eom_timings" \
  --eom-process "${eom_process[@]}" \
  --eom-equations-process "${eom_equations[@]}" \
  --sympy-process "${sympy_process[@]}" \
  --eom-memory "$eom_memory" \
  --sympy-memory "$sympy_memory"
