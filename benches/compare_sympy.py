"""SymPy's side of the eom/SymPy comparison; driven by compare_sympy.sh.

The heavy symmetric top of models/heavy_top.eom, derived the way a
sympy.physics.mechanics user would: Euler angles psi (about z0), theta
(about the nodal axis u), phi (about the symmetry axis), the generalized
speeds are the angle rates, Kane's method, then trigsimp of the mass matrix
and the forcing.

    python compare_sympy.py --derive-only
        derive once and exit: the script times this whole process, so it
        includes the interpreter's start and the import of SymPy.

    python compare_sympy.py --timings-bin BIN --eom-timings FILE ...
        time the derivation in-process, lambdify the right-hand side, check
        it against eom's generated rhs (BIN --eval), time it per call, and
        print the comparison table on stdout (progress on stderr).
"""

import argparse
import math
import random
import subprocess
import sys
import time
import timeit

import sympy as sm
import sympy.physics.mechanics as me
from sympy.core.cache import clear_cache

# The model's `values` (m, g, l, A, C), the defaults of eom's `Params`.
MODEL_VALUES = (0.5, 9.81, 0.04, 1.2e-3, 4e-4)
# The model's `initial` state [psi, theta, phi, psi', theta', phi'].
INITIAL_STATE = (0.0, 0.5, 0.0, 0.0, 0.0, 150.0)
# Agreement required of the two right-hand sides: both are double-precision
# evaluations of the same exact formulas, so only rounding may separate them.
TOLERANCE = 1e-9


def log(message):
    print(f"compare_sympy.py: {message}", file=sys.stderr, flush=True)


def derive():
    """The heavy top with Kane's method; returns (symbols, M, forcing)."""
    psi, theta, phi = me.dynamicsymbols("psi theta phi")
    u1, u2, u3 = me.dynamicsymbols("u1 u2 u3")
    m, g, l, A, C = sm.symbols("m g l A C", positive=True)

    # Frames 0, a, b, 1 of the model: each rotation's axis is shared by the
    # parent and the child, as in `rotate PARENT by ANGLE about AXIS`.
    frame_0 = me.ReferenceFrame("N")
    frame_a = me.ReferenceFrame("a")
    frame_b = me.ReferenceFrame("b")
    frame_1 = me.ReferenceFrame("f1")
    frame_a.orient_axis(frame_0, frame_0.z, psi)
    frame_b.orient_axis(frame_a, frame_a.x, theta)
    frame_1.orient_axis(frame_b, frame_b.z, phi)

    fixed_point = me.Point("O")
    fixed_point.set_vel(frame_0, 0)
    center = fixed_point.locatenew("G", l * frame_1.z)
    center.v2pt_theory(fixed_point, frame_0, frame_1)

    # The inertia is given at O, not at G, exactly as the model states it;
    # RigidBody moves it to G itself (parallel axes).
    top = me.RigidBody(
        "top", center, frame_1, m, (me.inertia(frame_1, A, A, C), fixed_point)
    )
    gravity = (center, -m * g * frame_0.z)

    # The spherical joint's reaction does no virtual work, so Kane's method
    # needs no term for it (eom solves for it separately).
    kane = me.KanesMethod(
        frame_0,
        q_ind=[psi, theta, phi],
        u_ind=[u1, u2, u3],
        kd_eqs=[psi.diff() - u1, theta.diff() - u2, phi.diff() - u3],
    )
    kane.kanes_equations([top], [gravity])
    mass_matrix = sm.trigsimp(kane.mass_matrix)
    forcing = sm.trigsimp(kane.forcing)
    symbols = ((psi, theta, phi), (u1, u2, u3), (m, g, l, A, C))
    return symbols, mass_matrix, forcing


def time_derivation(repeats):
    """Best wall time of `repeats` derivations, in seconds, and the last result."""
    best = math.inf
    result = None
    for k in range(repeats):
        # SymPy memoizes much of its arithmetic process-wide; without this a
        # repeat would reuse the previous run's work, which a user's single
        # derivation never gets.
        clear_cache()
        start = time.perf_counter()
        result = derive()
        elapsed = time.perf_counter() - start
        log(f"derivation {k + 1}/{repeats}: {elapsed:.3f} s")
        best = min(best, elapsed)
    return best, result


def build_rhs(symbols, mass_matrix, forcing):
    """state, params -> [q', q''] as a plain Python function.

    The kinematic differential equations are q' = u, so the right-hand side
    is [u, M^-1 f]; the accelerations are solved symbolically once, as users
    do before lambdify. The math module (not numpy) and cse=True are SymPy's
    fastest choices for one state at a time: numpy's per-call overhead on
    scalars is larger, and cse shares subexpressions as eom's code does.
    """
    q, u, params = symbols
    accelerations = mass_matrix.LUsolve(forcing)
    rhs = list(u) + list(accelerations)
    fastest = sm.lambdify((q + u, params), rhs, modules="math", cse=True)
    # What `lambdify(args, expr)` gives by default (numpy, no cse), as most
    # tutorials call it.
    default = sm.lambdify((q + u, params), rhs)
    return fastest, default


def eom_rhs(timings_bin, params, state):
    """eom's generated rhs at this point, from the timings example's --eval."""
    argv = [timings_bin, "--eval", *(repr(x) for x in params + state)]
    out = subprocess.run(argv, check=True, capture_output=True, text=True).stdout
    key, *values = out.split()
    if key != "rhs" or len(values) != 6:
        raise RuntimeError(f"unexpected output of {argv}: {out!r}")
    return [float(v) for v in values]


def cross_check(rhs, timings_bin, seed):
    """Max relative difference of the two rhs at a random point; exits if too big.

    The parameters are random too, so that a wrong inertia or lever arm
    cannot hide behind the model's particular values. theta stays away from
    0 and pi, where the mass matrix is singular.
    """
    rng = random.Random(seed)
    params = (
        rng.uniform(0.1, 2.0),  # m
        rng.uniform(1.0, 20.0),  # g
        rng.uniform(0.01, 0.5),  # l
        rng.uniform(1e-4, 1e-2),  # A
        rng.uniform(1e-4, 1e-2),  # C
    )
    state = (
        rng.uniform(-math.pi, math.pi),
        rng.uniform(0.3, math.pi - 0.3),
        rng.uniform(-math.pi, math.pi),
        rng.uniform(-10.0, 10.0),
        rng.uniform(-10.0, 10.0),
        rng.uniform(-200.0, 200.0),
    )
    ours = rhs(state, params)
    theirs = eom_rhs(timings_bin, params, state)
    scale = max(abs(x) for x in theirs)
    difference = max(abs(a - b) for a, b in zip(ours, theirs))
    relative = difference / scale
    log(f"cross-check (seed {seed}): params {params}")
    log(f"  state        {list(state)}")
    log(f"  SymPy rhs    {ours}")
    log(f"  eom rhs      {theirs}")
    if not relative <= TOLERANCE:
        sys.exit(
            f"compare_sympy.py: FAILED: SymPy's and eom's right-hand sides differ "
            f"by {relative:.3e} (relative, > {TOLERANCE:g}); the comparison is void"
        )
    return difference, relative


def time_rhs_call(rhs):
    """Best per-call time of the lambdified rhs, in seconds.

    The state is fixed: CPython does not hoist or fold a call, so varying it
    would only add the cost of building the arguments.
    """
    timer = timeit.Timer(
        "rhs(state, params)",
        globals={"rhs": rhs, "state": INITIAL_STATE, "params": MODEL_VALUES},
    )
    calls, _ = timer.autorange()  # enough calls for 0.2 s
    calls *= 5
    best = min(timer.repeat(repeat=5, number=calls)) / calls
    return best, calls * 5


def read_key_values(path):
    with open(path, encoding="utf-8") as f:
        return {k: float(v) for k, v in (line.split() for line in f if line.strip())}


def show(seconds):
    """A time with a unit that keeps 3-4 significant digits readable."""
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("µs", 1e-6), ("ns", 1e-9)):
        if seconds >= scale:
            return f"{seconds / scale:.4g} {unit}"
    return f"{seconds / 1e-9:.3g} ns"


def show_bytes(n):
    """A size in MiB or KiB, 3-4 significant digits."""
    return f"{n / 2**20:.4g} MiB" if n >= 2**20 else f"{n / 2**10:.4g} KiB"


def ratio(r):
    """Whole numbers for large ratios, one decimal for small ones."""
    return f"{r:,.0f}" if r >= 100 else f"{r:.1f}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--derive-only", action="store_true")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--timings-bin", help="the eom-top `timings` example")
    parser.add_argument("--eom-timings", help="its `key value` output")
    # Whole-process wall times measured by compare_sympy.sh, in seconds.
    runs_min_median = {"nargs": 3, "type": float, "metavar": ("RUNS", "MIN", "MEDIAN")}
    parser.add_argument("--eom-process", **runs_min_median)
    parser.add_argument("--eom-equations-process", **runs_min_median)
    parser.add_argument("--sympy-process", **runs_min_median)
    # Peak resident memory of one whole process each, in KiB (GNU time's %M),
    # measured by compare_sympy.sh; 0 when it could not measure it.
    parser.add_argument("--eom-memory", type=float, default=0.0)
    parser.add_argument("--sympy-memory", type=float, default=0.0)
    parser.add_argument("--seed", type=int, default=None)
    args = parser.parse_args()

    if args.derive_only:
        derive()
        return
    required = (
        "timings_bin",
        "eom_timings",
        "eom_process",
        "eom_equations_process",
        "sympy_process",
    )
    for name in required:
        if getattr(args, name) is None:
            parser.error(f"--{name.replace('_', '-')} is required without --derive-only")

    log(f"SymPy {sm.__version__}, Python {sys.version.split()[0]}")
    log(f"timing the derivation in-process, best of {args.repeats} (slow)")
    sympy_derive, (symbols, mass_matrix, forcing) = time_derivation(args.repeats)

    start = time.perf_counter()
    rhs, default_rhs = build_rhs(symbols, mass_matrix, forcing)
    sympy_solve = time.perf_counter() - start

    seed = args.seed if args.seed is not None else random.SystemRandom().randrange(2**32)
    difference, relative = cross_check(rhs, args.timings_bin, seed)
    log(f"  max |difference| {difference:.3e}, relative {relative:.3e}: agree")

    log("timing the lambdified rhs per call")
    sympy_rhs, sympy_calls = time_rhs_call(rhs)
    default_difference = max(
        abs(a - b) for a, b in zip(rhs(INITIAL_STATE, MODEL_VALUES), default_rhs(INITIAL_STATE, MODEL_VALUES))
    )
    if not default_difference <= TOLERANCE * max(abs(x) for x in rhs(INITIAL_STATE, MODEL_VALUES)):
        sys.exit("compare_sympy.py: FAILED: the two lambdified right-hand sides differ")
    sympy_default_rhs, _ = time_rhs_call(default_rhs)

    eom = read_key_values(args.eom_timings)
    eom_runs, eom_process, eom_process_median = args.eom_process
    sympy_runs, sympy_process, sympy_process_median = args.sympy_process
    _, eom_equations, eom_equations_median = args.eom_equations_process
    eom_rhs_call = eom["rhs_min_ns"] * 1e-9
    rows = [
        ("derive, whole process", sympy_process, eom_process),
        ("… eom printing the equations", sympy_process, eom_equations),
        ("derive, in-process", sympy_derive, eom["derive_min_ns"] * 1e-9),
        ("rhs, per call", sympy_rhs, eom_rhs_call),
        ("… lambdify's default", sympy_default_rhs, eom_rhs_call),
    ]
    python = sys.version.split()[0]
    print(f"heavy symmetric top: SymPy {sm.__version__} (Python {python}) vs eom, best times")
    print()
    width = max(len(name) for name, _, _ in rows)
    print(f"| {'':<{width}} | {'SymPy':>10} | {'eom':>10} | {'SymPy / eom':>11} |")
    print(f"|{'-' * (width + 2)}|{'-' * 11}:|{'-' * 11}:|{'-' * 12}:|")
    for name, theirs, ours in rows:
        cells = f"{show(theirs):>10} | {show(ours):>10} | {ratio(theirs / ours):>10}×"
        print(f"| {name:<{width}} | {cells} |")
    if args.eom_memory > 0 and args.sympy_memory > 0:
        theirs, ours = args.sympy_memory * 1024, args.eom_memory * 1024
        memory = f"{show_bytes(theirs):>10} | {show_bytes(ours):>10} | {ratio(theirs / ours):>10}×"
        print(f"| {'peak memory, whole process':<{width}} | {memory} |")
    batches = eom["rhs_batches"]
    notes = [
        "derive, whole process: `python compare_sympy.py --derive-only` (import, Kane,",
        f"  trigsimp of M and f), best of {sympy_runs:.0f}"
        f" (median {show(sympy_process_median)});",
        "  `eom derive > /dev/null` (the whole derivation and its text),",
        f"  best of {eom_runs:.0f} (median {show(eom_process_median)});",
        "  `eom derive --only equations` (everything derived, the equations printed:",
        f"  what SymPy's run produces), median {show(eom_equations_median)}",
        f"derive, in-process: SymPy best of {args.repeats}, cache cleared before each;",
        f"  eom parse + lower + derive, best of {eom['derive_runs']:.0f}"
        f" in each of {eom.get('processes', 1):.0f} processes"
        f" (best median {show(eom['derive_median_ns'] * 1e-9)})",
        "rhs, per call: SymPy lambdify(modules='math', cse=True) of [u, M^-1 f],",
        f"  best of 5 x {sympy_calls // 5} calls; lambdify's default: lambdify(args, rhs)",
        "  (numpy, no cse);",
        f"  eom's generated rhs, best of {batches:.0f} x {eom['rhs_calls'] / batches:.0f} calls"
        f" in each of {eom.get('processes', 1):.0f} processes"
        f" (median {show(eom['rhs_median_ns'] * 1e-9)})",
        "peak memory: the maximum resident set of one `compare_sympy.py --derive-only`",
        "  and of one `eom derive` (GNU time's %M; not shown without /usr/bin/time)",
        f"SymPy LUsolve + lambdify, not in the table: {show(sympy_solve)}",
        f"cross-check at a random state and parameters (seed {seed}):",
        f"  max |difference| {difference:.2e}, relative {relative:.2e} (limit {TOLERANCE:g})",
    ]
    print()
    print("\n".join(notes))


if __name__ == "__main__":
    main()
