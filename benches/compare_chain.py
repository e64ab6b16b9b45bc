"""The Python side of the chain comparison; driven by compare_chain.sh.

The 3-D chain of N links on ball joints of `cargo run --example chain --
spatial N` (benches/chain_models.rs): link i hangs from P_{i-1} (P_0 = O
fixed), turned relative to link i-1 by body-fixed X-Y-Z angles a_i, b_i,
c_i; P_i = P_{i-1} - l*zB_i, its mass center G_i = P_{i-1} - l/2*zB_i, its
central inertia diag(Ixx, Iyy, Izz) on its own frame; gravity g along -z0;
the same symbolic m, l, Ixx, Iyy, Izz, g for every link. The state is
[q, q'] with q = [a1, b1, c1, a2, ...], and the speeds are the angle rates.

    python compare_chain.py --form N [--state FILE]
        form the equations with SymPy's KanesMethod and exit (a child of the
        comparison, timed as a whole process); print the epoch time at which
        the formation ended and the formation's own time, then, with
        --state, the accelerations solved from M and f at that state.

    python compare_chain.py --work DIR --eom-derive FILE ...
        everything else: SymPy's formation (N = 1..--sympy-max, a child per
        run, with a timeout), eom's generated rhs and Pinocchio's aba
        (N = 1..--rhs-max), each cross-checked against eom's accelerations
        at a random state, then the two tables on stdout (progress on stderr).
"""

import argparse
import json
import math
import os
import random
import subprocess
import sys
import time
import timeit

# SymPy is imported here, not inside form(): the formation time is
# Kane's method alone, the whole-process time includes the import.
import sympy as sm
import sympy.physics.mechanics as me

# Agreement required of two accelerations: double-precision evaluations of
# the same dynamics, so only rounding (times M's conditioning) separates them.
TOLERANCE = 1e-9
PARAMETERS = ("m", "l", "Ixx", "Iyy", "Izz", "g")


def log(message):
    print(f"compare_chain.py: {message}", file=sys.stderr, flush=True)


# --- SymPy: the formation (a child process) ---------------------------------


def form(n):
    """The chain with Kane's method; returns (q, u, params, M, f)."""
    names = " ".join(f"a{i} b{i} c{i}" for i in range(1, n + 1))
    q = me.dynamicsymbols(names)
    u = me.dynamicsymbols(" ".join(f"u{k}" for k in range(1, 3 * n + 1)))
    params = sm.symbols(" ".join(PARAMETERS))
    m, l, ixx, iyy, izz, g = params

    ground = me.ReferenceFrame("N0")
    joint = me.Point("P0")
    joint.set_vel(ground, 0)
    parent, bodies, loads = ground, [], []
    for i in range(n):
        a, b, c = q[3 * i : 3 * i + 3]
        # Frames A_i, B_i and i of the model, one rotation each.
        frame_a = me.ReferenceFrame(f"A{i + 1}")
        frame_b = me.ReferenceFrame(f"B{i + 1}")
        link = me.ReferenceFrame(f"L{i + 1}")
        frame_a.orient_axis(parent, parent.x, a)
        frame_b.orient_axis(frame_a, frame_a.y, b)
        link.orient_axis(frame_b, frame_b.z, c)
        center = joint.locatenew(f"G{i + 1}", -l / 2 * link.z)
        center.v2pt_theory(joint, ground, link)
        inertia = (me.inertia(link, ixx, iyy, izz), center)
        bodies.append(me.RigidBody(f"link{i + 1}", center, link, m, inertia))
        loads.append((center, -m * g * ground.z))
        following = joint.locatenew(f"P{i + 1}", -l * link.z)
        following.v2pt_theory(joint, ground, link)
        parent, joint = link, following

    kane = me.KanesMethod(
        ground, q_ind=q, u_ind=u, kd_eqs=[qi.diff() - ui for qi, ui in zip(q, u)]
    )
    kane.kanes_equations(bodies, loads)
    return q, u, params, kane.mass_matrix, kane.forcing


def sympy_accelerations(formed, params, state):
    """M^-1 f at this state, M and f evaluated numerically (numpy solves)."""
    import numpy as np

    q, u, symbols, mass_matrix, forcing = formed
    evaluate = sm.lambdify((q, u, symbols), (mass_matrix, forcing), cse=True)
    n = len(q)
    mass, force = evaluate(state[:n], state[n:], params)
    return list(np.linalg.solve(np.array(mass, float), np.array(force, float).ravel()))


def form_child(n, state_file):
    start = time.perf_counter()
    formed = form(n)
    formation = time.perf_counter() - start
    print(f"formed {time.time():.6f} {formation:.6f}", flush=True)
    if state_file:
        with open(state_file, encoding="utf-8") as f:
            point = json.load(f)
        accelerations = sympy_accelerations(formed, point["params"], point["state"])
        print("accelerations " + " ".join(repr(float(x)) for x in accelerations))


# --- eom: the generated rhs, through a small harness compiled with rustc -----

HARNESS = """\
#[allow(dead_code, unused)]
#[path = "{module}"]
mod chain;

use std::hint::black_box;
use std::time::Instant;

// harness eval PARAMS... STATE...        prints rhs
// harness time CALLS BATCHES PARAMS... STATE...  prints best and median ns
fn main() {{
    let args: Vec<String> = std::env::args().skip(1).collect();
    let timing = args[0] == "time";
    let skip = if timing {{ 3 }} else {{ 1 }};
    let x: Vec<f64> = args[skip..].iter().map(|s| s.parse().unwrap()).collect();
    let values: [f64; 6] = x[..6].try_into().unwrap();
    let state: [f64; 2 * chain::N] = x[6..].try_into().unwrap();
    let p = chain::Params::new(chain::Parameters::from_values(values));
    if !timing {{
        let rhs = chain::rhs(&p, 0.0, &state).expect("singular");
        let text: Vec<String> = rhs.iter().map(|v| format!("{{v:?}}")).collect();
        println!("rhs {{}}", text.join(" "));
        return;
    }}
    let calls: u32 = args[1].parse().unwrap();
    let batches: u32 = args[2].parse().unwrap();
    let mut times = Vec::new();
    for _ in 0..batches {{
        let start = Instant::now();
        for _ in 0..calls {{
            black_box(chain::rhs(black_box(&p), 0.0, black_box(&state)).ok());
        }}
        times.push(start.elapsed().as_secs_f64() * 1e9 / calls as f64);
    }}
    times.sort_by(|a, b| a.partial_cmp(b).unwrap());
    println!("{{}} {{}}", times[0], times[times.len() / 2]);
}}
"""


def build_harness(work, n):
    """Compile the harness around chain{n}.rs; returns its path."""
    module = os.path.join(work, f"chain{n}.rs")
    source = os.path.join(work, f"harness{n}.rs")
    binary = os.path.join(work, f"harness{n}")
    with open(source, "w", encoding="utf-8") as f:
        f.write(HARNESS.format(module=module))
    argv = ["rustc", "-O", "--edition", "2021", "-o", binary, source]
    subprocess.run(argv, check=True)
    return binary


def numbers(values):
    return [repr(float(x)) for x in values]


def eom_accelerations(harness, params, state):
    out = subprocess.run(
        [harness, "eval", *numbers(params), *numbers(state)],
        check=True, capture_output=True, text=True,
    ).stdout.split()
    if out[0] != "rhs" or len(out) != 1 + len(state):
        raise RuntimeError(f"unexpected output of {harness}: {out!r}")
    return [float(v) for v in out[1 + len(state) // 2 :]]


def eom_rhs_time(harness, params, state, calls, batches):
    """Best and median ns per call of the generated rhs."""
    argv = [harness, "time", str(calls), str(batches), *numbers(params), *numbers(state)]
    out = subprocess.run(argv, check=True, capture_output=True, text=True).stdout
    best, median = (float(v) for v in out.split())
    return best, median


# --- Pinocchio: aba on RX-RY-RZ joints per link -------------------------------


def pinocchio_chain(n, params):
    """The chain as a pinocchio Model: per link, revolute joints about X, Y
    and Z (the two first carry no body), the link's inertia on the Z joint,
    whose frame is the link's; the next link's X joint at (0, 0, -l)."""
    import numpy as np
    import pinocchio as pin

    m, l, ixx, iyy, izz, g = params
    model = pin.Model()
    model.gravity.linear = np.array([0.0, 0.0, -g])
    parent, offset = 0, np.zeros(3)
    link = pin.Inertia(m, np.array([0.0, 0.0, -l / 2]), np.diag([ixx, iyy, izz]))
    for i in range(1, n + 1):
        placement = pin.SE3(np.eye(3), offset)
        for axis, joint in (("x", pin.JointModelRX()), ("y", pin.JointModelRY()), ("z", pin.JointModelRZ())):
            parent = model.addJoint(parent, joint, placement, f"{axis}{i}")
            placement = pin.SE3.Identity()
        model.appendBodyToJoint(parent, link, pin.SE3.Identity())
        offset = np.array([0.0, 0.0, -l])
    return model


def pinocchio_accelerations(model, state):
    import numpy as np
    import pinocchio as pin

    n = model.nq
    q, v = np.array(state[:n]), np.array(state[n:])
    return list(pin.aba(model, model.createData(), q, v, np.zeros(n)))


def time_python_call(function, args):
    """Best seconds per call of function(*args), timeit over many calls."""
    timer = timeit.Timer("f(*args)", globals={"f": function, "args": args})
    calls, _ = timer.autorange()
    calls *= 5
    return min(timer.repeat(repeat=5, number=calls)) / calls


def pinocchio_aba_time(model, state):
    """Seconds per aba call less the cost of calling an empty Python function
    with the same arguments, and that overhead."""
    import numpy as np
    import pinocchio as pin

    n = model.nq
    args = (model, model.createData(), np.array(state[:n]), np.array(state[n:]), np.zeros(n))

    def empty(model, data, q, v, tau):
        pass

    overhead = time_python_call(empty, args)
    return time_python_call(pin.aba, args) - overhead, overhead


# --- the cross-checks, at one random point each --------------------------------


def random_point(n, rng):
    """Random parameters and state; b_i stays away from ±pi/2, where the
    X-Y-Z angles lock and M is singular."""
    params = [
        rng.uniform(0.5, 2.0),  # m
        rng.uniform(0.2, 1.0),  # l
        rng.uniform(0.01, 0.1),  # Ixx
        rng.uniform(0.01, 0.1),  # Iyy
        rng.uniform(0.01, 0.1),  # Izz
        rng.uniform(1.0, 20.0),  # g
    ]
    angles = []
    for _ in range(n):
        angles += [rng.uniform(-math.pi, math.pi), rng.uniform(-1.2, 1.2), rng.uniform(-math.pi, math.pi)]
    rates = [rng.uniform(-3.0, 3.0) for _ in range(3 * n)]
    return params, angles + rates


def compare(what, n, theirs, ours):
    """Relative difference of two acceleration vectors; exits if too big."""
    difference = max(abs(a - b) for a, b in zip(theirs, ours))
    relative = difference / max(abs(x) for x in ours)
    if len(theirs) != len(ours) or not relative <= TOLERANCE:
        log(f"  {what}: {theirs}")
        log(f"  eom: {ours}")
        sys.exit(
            f"compare_chain.py: FAILED: {what}'s and eom's accelerations differ at N = {n} "
            f"by {relative:.3e} (relative, > {TOLERANCE:g}); the comparison is void"
        )
    log(f"N = {n}: {what} and eom agree to {relative:.2e} (relative)")
    return relative


# --- the SymPy formation runs ---------------------------------------------------


def sympy_run(n, state_file, timeout):
    """One child: (whole process s, formation s, accelerations or None), or None on timeout."""
    argv = [sys.executable, os.path.abspath(__file__), "--form", str(n)]
    if state_file:
        argv += ["--state", state_file]
    start = time.time()
    try:
        out = subprocess.run(argv, check=True, capture_output=True, text=True, timeout=timeout).stdout
    except subprocess.TimeoutExpired:
        return None
    except subprocess.CalledProcessError as error:
        sys.exit(f"compare_chain.py: FAILED: the SymPy run for N = {n} failed:\n{error.stderr}")
    lines = dict(line.split(" ", 1) for line in out.splitlines())
    ended, formation = (float(v) for v in lines["formed"].split())
    accelerations = [float(v) for v in lines["accelerations"].split()] if "accelerations" in lines else None
    return ended - start, formation, accelerations


def sympy_formation(n, runs, timeout, check):
    """Best whole-process and formation seconds of `runs` children (the
    first also solves at the check's state), or None on a timeout."""
    best = None
    for k in range(runs):
        log(f"N = {n}: SymPy formation, run {k + 1}/{runs} (timeout {timeout:g} s)")
        result = sympy_run(n, check["file"] if k == 0 and check else None, timeout)
        if result is None:
            log(f"N = {n}: SymPy timed out after {timeout:g} s")
            return None
        whole, formation, accelerations = result
        log(f"N = {n}:   whole process {whole:.3f} s, formation {formation:.3f} s")
        if accelerations is not None:
            compare("SymPy", n, accelerations, check["eom"])
        best = (whole, formation) if best is None else (min(best[0], whole), min(best[1], formation))
    return best


def check_point(work, n, rng, harness):
    """A random point, written for the SymPy child, and eom's accelerations there."""
    params, state = random_point(n, rng)
    path = os.path.join(work, f"state{n}.json")
    with open(path, "w", encoding="utf-8") as f:
        json.dump({"params": params, "state": state}, f)
    return {"file": path, "params": params, "state": state, "eom": eom_accelerations(harness, params, state)}


# --- the tables -------------------------------------------------------------------


def read_eom_derive(path):
    """N -> (runs, best s, median s) or 'timeout', from compare_chain.sh."""
    table = {}
    with open(path, encoding="utf-8") as f:
        for line in f:
            n, *rest = line.split()
            table[int(n)] = "timeout" if rest == ["timeout"] else (int(rest[0]), float(rest[1]), float(rest[2]))
    return table


def cell(value, digits=3):
    return value if isinstance(value, str) else f"{value:.{digits}f}"


def ratio(theirs, ours):
    if isinstance(theirs, str) or isinstance(ours, str):
        return "–"
    r = theirs / ours
    return f"{r:,.0f}×" if r >= 100 else f"{r:.1f}×"


def print_table(header, rows):
    widths = [max(len(str(row[k])) for row in [header] + rows) for k in range(len(header))]
    print("| " + " | ".join(h.ljust(w) for h, w in zip(header, widths)) + " |")
    print("|" + "|".join("-" * (w + 1) + ":" for w in widths) + "|")
    for row in rows:
        print("| " + " | ".join(str(c).rjust(w) for c, w in zip(row, widths)) + " |")


def formation_rows(args, eom_derive, harnesses, rng):
    rows = []
    for n in range(1, args.sympy_max + 1):
        eom = eom_derive.get(n, "not run")
        eom_best = eom[1] if isinstance(eom, tuple) else eom
        check = check_point(args.work, n, rng, harnesses[n]) if n in harnesses else None
        if check is None:
            log(f"N = {n}: no eom derivation, SymPy runs unchecked")
        sympy = sympy_formation(n, args.sympy_runs, args.sympy_timeout, check)
        whole, formation = sympy if sympy else ("timeout", "timeout")
        rows.append((n, 3 * n, cell(whole), cell(formation), cell(eom_best), ratio(whole, eom_best)))
    return rows


def rhs_rows(args, harnesses, rng):
    rows = []
    for n in range(1, args.rhs_max + 1):
        params, state = random_point(n, rng)
        model = pinocchio_chain(n, params)
        eom_ns = "–"
        if n in harnesses:
            compare("Pinocchio", n, pinocchio_accelerations(model, state), eom_accelerations(harnesses[n], params, state))
            eom_ns, _ = eom_rhs_time(harnesses[n], params, state, args.rhs_calls, args.rhs_batches)
        else:
            log(f"N = {n}: no eom derivation, Pinocchio unchecked")
        aba, overhead = pinocchio_aba_time(model, state)
        log(f"N = {n}: Pinocchio aba {aba * 1e9:.0f} ns (less {overhead * 1e9:.0f} ns of call), eom rhs {cell(eom_ns, 1)} ns")
        rows.append((n, 3 * n, cell(eom_ns, 1), f"{aba * 1e9:.0f}", f"{overhead * 1e9:.0f}", ratio(aba * 1e9, eom_ns)))
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--form", type=int, help="child: form the chain of this many links")
    parser.add_argument("--state", help="child: a JSON point to solve at")
    parser.add_argument("--work", help="the directory of chainN.rs (eom's generated modules)")
    parser.add_argument("--eom-derive", help="`N runs best median` or `N timeout` lines")
    parser.add_argument("--sympy-max", type=int, default=5)
    parser.add_argument("--sympy-runs", type=int, default=1)
    parser.add_argument("--sympy-timeout", type=float, default=600.0)
    parser.add_argument("--rhs-max", type=int, default=10)
    parser.add_argument("--rhs-calls", type=int, default=100_000)
    parser.add_argument("--rhs-batches", type=int, default=11)
    parser.add_argument("--seed", type=int, default=None)
    args = parser.parse_args()
    if args.form is not None:
        form_child(args.form, args.state)
        return
    if args.work is None or args.eom_derive is None:
        parser.error("--work and --eom-derive are required without --form")

    import numpy
    import pinocchio

    seed = args.seed if args.seed is not None else random.SystemRandom().randrange(2**32)
    rng = random.Random(seed)
    log(f"SymPy {sm.__version__}, Pinocchio {pinocchio.__version__}, numpy {numpy.__version__}, seed {seed}")
    eom_derive = read_eom_derive(args.eom_derive)
    harnesses = {}
    for n in sorted(eom_derive):
        if os.path.exists(os.path.join(args.work, f"chain{n}.rs")):
            log(f"N = {n}: compiling eom's generated rhs (rustc -O)")
            harnesses[n] = build_harness(args.work, n)

    formation = formation_rows(args, eom_derive, harnesses, rng)
    rhs = rhs_rows(args, harnesses, rng)

    python = sys.version.split()[0]
    eom_runs = max((v[0] for v in eom_derive.values() if isinstance(v, tuple)), default=0)
    print(f"3-D chain of N links on ball joints: SymPy {sm.__version__} and Pinocchio "
          f"{pinocchio.__version__} (Python {python}) vs eom, best times")
    print()
    print_table(("N", "speeds", "SymPy process s", "SymPy formation s", "eom derive s", "SymPy / eom"), formation)
    print()
    print_table(("N", "speeds", "eom rhs ns", "Pinocchio aba ns", "Python call ns", "Pinocchio / eom"), rhs)
    print()
    print("\n".join([
        "SymPy process: `python compare_chain.py --form N` from its start to the end of the",
        "  formation (interpreter, import, KanesMethod + kanes_equations; no simplification),",
        f"  best of {args.sympy_runs}, timeout {args.sympy_timeout:g} s; SymPy formation: the same run's",
        "  KanesMethod + kanes_equations alone",
        "eom derive: `eom derive chainN.eom --format json > /dev/null` as a whole process,",
        f"  best of {eom_runs} runs; not run past EOM_MAX_N",
        f"eom rhs: the generated rhs compiled with rustc -O, best of {args.rhs_batches} x {args.rhs_calls} calls",
        "Pinocchio aba: pinocchio.aba (RX, RY, RZ joints per link) timed with timeit in Python,",
        "  less the time of an empty Python function called with the same arguments (shown)",
        f"cross-checks: accelerations at a random state and parameters per N (seed {seed}),",
        f"  SymPy (M, f lambdified, numpy.linalg.solve) and Pinocchio against eom, limit {TOLERANCE:g} relative",
    ]))


if __name__ == "__main__":
    main()
