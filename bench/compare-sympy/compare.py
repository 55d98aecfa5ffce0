#!/usr/bin/env python3
"""The n-link pendulum on a cart, side by side: SymPy mechanics against kane.

For each size n, the same model is derived with ``sympy.physics.mechanics.KanesMethod``
(in a child process with a time limit) and with kane (``cargo run --release -p models
--bin compare -- nlink <n>``). The linear matrices M, C, K of ``M u' + C u + K q = 0``
and the state matrix are compared entry by entry at fixed parameter values; any
difference beyond the tolerance is a failure (non-zero exit). Then one table of
timings is printed and written as CSV. See README.md for the conventions.
"""

import argparse
import csv
import json
import math
import os
import platform
import statistics
import subprocess
import sys
import time

# Parameter values of the comparison, exactly as the kane binary uses them.
PARAMS = (("g", "9.81"), ("l", "1.0"), ("m", "0.5"), ("m0", "2.0"))
DEFAULT_SIZES = "1,2,3,4,5,6,8,10"
# Relative tolerance on each entry; entries near zero are compared against the
# largest entry of their matrix times ZERO_FLOOR instead.
RTOL = 1e-9
ZERO_FLOOR = 1e-12

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))


# ---------------------------------------------------------------- the SymPy model


def nlink_model(n):
    """Declare the n-link pendulum on a cart exactly as kane-core's nlink.rs.

    Cart P0 at q0 n1 (mass m0, no applied force); link k (k = 1..n) in frame L_k,
    turned from N about n3 by the absolute angle q_k; its particle (mass m) at
    P_k = P_(k-1) - l L_k.y; gravity -m g n2 on each link particle; u_k = q_k'.
    """
    import sympy as sm
    import sympy.physics.mechanics as me

    q = me.dynamicsymbols(f"q0:{n + 1}")
    u = me.dynamicsymbols(f"u0:{n + 1}")
    g, l, m, m0 = sm.symbols("g l m m0")
    frame_n = me.ReferenceFrame("N")
    origin = me.Point("O")
    origin.set_vel(frame_n, 0)
    cart = origin.locatenew("P0", q[0] * frame_n.x)
    cart.set_vel(frame_n, cart.pos_from(origin).dt(frame_n))
    particles = [me.Particle("cart", cart, m0)]
    loads = []
    prev = cart
    for k in range(1, n + 1):
        link = me.ReferenceFrame(f"L{k}")
        link.orient_axis(frame_n, frame_n.z, q[k])
        point = prev.locatenew(f"P{k}", -l * link.y)
        point.v2pt_theory(prev, frame_n, link)
        particles.append(me.Particle(f"bob{k}", point, m))
        loads.append((point, -m * g * frame_n.y))
        prev = point
    kdes = [qk.diff(me.dynamicsymbols._t) - uk for qk, uk in zip(q, u)]
    return {
        "frame": frame_n,
        "q": q,
        "u": u,
        "params": (g, l, m, m0),
        "kdes": kdes,
        "particles": particles,
        "loads": loads,
    }


def derive(n):
    """Model declared, KanesMethod built, kanes_equations; M and f read."""
    import sympy.physics.mechanics as me

    model = nlink_model(n)
    kane = me.KanesMethod(
        model["frame"], q_ind=model["q"], u_ind=model["u"], kd_eqs=model["kdes"]
    )
    kane.kanes_equations(model["particles"], model["loads"])
    _ = (kane.mass_matrix, kane.forcing)
    return model, kane


def operating_point(model):
    """q = u = q' = u' = 0."""
    import sympy.physics.mechanics as me

    t = me.dynamicsymbols._t
    point = {}
    for s in list(model["q"]) + list(model["u"]):
        point[s] = 0
        point[s.diff(t)] = 0
    return point


def linearize(model, kane):
    """M x' = A x (x = [q; u]) at the operating point, M/A form, no simplification."""
    m_full, a_full, _, _ = kane.linearize(
        op_point=operating_point(model), A_and_B=False, simplify=False
    )
    return m_full, a_full


def exact_params(model):
    import sympy as sm

    return {s: sm.Rational(v) for s, (_, v) in zip(model["params"], PARAMS)}


def to_floats(matrix, values):
    return [[float(e.xreplace(values)) for e in matrix.row(i)] for i in range(matrix.rows)]


def second_order(m_full, a_full, n_q, values):
    """Convert SymPy's M x' = A x to kane's M u' + C u + K q = 0.

    The rows 0..n_q of SymPy's form are the kinematic equations q' = u (checked:
    M_qq = I, A_qq = 0, A_qu = I, and the dynamic rows have no q' term). The rows
    n_q.. are Fr + Fr* = 0 linearised (``Linearizer``: M_uud is the Jacobian of Fr*
    by u', A = -(Fr + Fr*) Jacobian by x), M_uud u' = A_uq q + A_uu u, while kane's
    rows are -(Fr + Fr*): so M = -M_uud, C = A_uu, K = A_uq (one sign per row,
    the same state matrix).
    """
    mf = to_floats(m_full, values)
    af = to_floats(a_full, values)
    size = len(mf)
    for i in range(size):
        for j in range(size):
            if i < n_q:
                expect_m = 1.0 if i == j else 0.0
                expect_a = 1.0 if j == i + n_q else 0.0
                if mf[i][j] != expect_m or af[i][j] != expect_a:
                    raise ValueError(f"SymPy kinematic row {i} is not q' = u: {mf[i]}, {af[i]}")
            elif j < n_q and mf[i][j] != 0.0:
                raise ValueError(f"SymPy dynamic row {i} has a q' term: {mf[i]}")
    mass = [[-x for x in row[n_q:]] for row in mf[n_q:]]
    damping = [row[n_q:] for row in af[n_q:]]
    stiffness = [row[:n_q] for row in af[n_q:]]
    return mass, damping, stiffness


def state_matrix_function(model, m_full, a_full):
    """lambdify M and A over the parameters; one call gives A_state = M^-1 A (NumPy)."""
    import numpy as np
    import sympy as sm

    matrices = sm.lambdify(model["params"], [m_full, a_full], modules="numpy")

    def state_matrix(g, l, m, m0):
        mv, av = matrices(g, l, m, m0)
        return np.linalg.solve(mv, av)

    return state_matrix


# ---------------------------------------------------------------- timing


def per_call_us(fn, min_batches=5, min_seconds=0.5):
    """Median time per call in us over batches of calls, each at least 10 ms."""
    batch = 1
    while True:
        t0 = time.perf_counter()
        for _ in range(batch):
            fn()
        if time.perf_counter() - t0 >= 0.01:
            break
        batch *= 2
    times = []
    start = time.perf_counter()
    while len(times) < min_batches or time.perf_counter() - start < min_seconds:
        t0 = time.perf_counter()
        for _ in range(batch):
            fn()
        times.append((time.perf_counter() - t0) / batch * 1e6)
    return statistics.median(times), batch


def timed_pipeline(n):
    """One repetition from a cleared SymPy cache: (derive s, linearize s, results)."""
    from sympy.core.cache import clear_cache

    clear_cache()
    t0 = time.perf_counter()
    model, kane = derive(n)
    t1 = time.perf_counter()
    m_full, a_full = linearize(model, kane)
    t2 = time.perf_counter()
    return t1 - t0, t2 - t1, (model, m_full, a_full)


def sympy_worker(n, max_reps, budget):
    """Time SymPy on size n and return the timings and matrices (runs in a child)."""
    import numpy as np
    import sympy.physics.mechanics  # noqa: F401  (imported before any timing)

    start = time.perf_counter()
    derive_s, linear_s = [], []
    results = None
    while True:
        d, lin, results = timed_pipeline(n)
        derive_s.append(d)
        linear_s.append(d + lin)
        spent = time.perf_counter() - start
        # Another repetition only while it fits in half the budget.
        if len(derive_s) >= max_reps or spent + 1.2 * (d + lin) > budget / 2:
            break
    model, m_full, a_full = results
    values = exact_params(model)
    mass, damping, stiffness = second_order(m_full, a_full, n + 1, values)
    t0 = time.perf_counter()
    state_matrix = state_matrix_function(model, m_full, a_full)
    lambdify_s = time.perf_counter() - t0
    args = tuple(float(v) for _, v in PARAMS)
    per_call, batch = per_call_us(lambda: state_matrix(*args))
    a_state = np.asarray(state_matrix(*args), dtype=float).tolist()
    return {
        "n": n,
        "reps": len(derive_s),
        "derive_ms": statistics.median(derive_s) * 1e3,
        "linearize_ms": statistics.median(linear_s) * 1e3,
        "lambdify_build_ms": lambdify_s * 1e3,
        "state_matrix_us": per_call,
        "state_matrix_batch": batch,
        "state": [str(s).replace("(t)", "") for s in list(model["q"]) + list(model["u"])],
        "M": mass,
        "C": damping,
        "K": stiffness,
        "A": a_state,
    }


# ---------------------------------------------------------------- the parent


def run_sympy(n, max_reps, timeout):
    """The SymPy side of size n in a child process; None if it exceeds `timeout` s."""
    cmd = [
        sys.executable,
        os.path.abspath(__file__),
        "--sympy-worker",
        str(n),
        "--max-reps",
        str(max_reps),
        "--budget-per-size",
        str(timeout),
    ]
    try:
        out = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, check=False)
    except subprocess.TimeoutExpired:
        return None
    if out.returncode != 0:
        raise RuntimeError(f"SymPy worker for n = {n} failed:\n{out.stderr}")
    return json.loads(out.stdout)


def run_kane(n):
    """The kane side of size n: the compare binary's JSON."""
    cmd = ["cargo", "run", "--quiet", "--release", "-p", "models", "--bin", "compare",
           "--", "nlink", str(n)]
    out = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, check=False)
    if out.returncode != 0:
        raise RuntimeError(f"kane compare for n = {n} failed:\n{out.stderr}")
    return json.loads(out.stdout)


def build_kane():
    """Build the compare binary first, so no build time falls into a measurement."""
    cmd = ["cargo", "build", "--release", "-p", "models", "--bin", "compare"]
    if subprocess.run(cmd, cwd=REPO, check=False).returncode != 0:
        raise RuntimeError("cargo build of the compare binary failed")


def close(a, b, floor):
    return abs(a - b) <= max(RTOL * max(abs(a), abs(b)), floor)


def compare_matrix(name, ours, theirs, rows, cols):
    """Differences of one matrix as messages naming the entry and both values."""
    if len(ours) != len(theirs) or any(len(r) != len(s) for r, s in zip(ours, theirs)):
        return [f"{name}: shapes differ (kane {len(ours)} rows, SymPy {len(theirs)} rows)"]
    scale = max([abs(x) for r in ours + theirs for x in r] + [0.0])
    floor = ZERO_FLOOR * scale
    bad = []
    for i, (ro, rt) in enumerate(zip(ours, theirs)):
        for j, (a, b) in enumerate(zip(ro, rt)):
            if a is None or not close(a, b, floor):
                bad.append(
                    f"{name}[{i}][{j}] (row {rows[i]}, column {cols[j]}): "
                    f"kane {a!r}, SymPy {b!r}"
                )
    return bad


def drop_state(matrix, state, name):
    """Remove one state's row and column (SymPy keeps the cyclic q0; kane does not)."""
    k = state.index(name)
    return [[x for j, x in enumerate(r) if j != k] for i, r in enumerate(matrix) if i != k]


def compare_results(kane, sym):
    n = kane["n"]
    speeds, coords = kane["speeds"], kane["coordinates"]
    expect_speeds = [f"u{k}" for k in range(n + 1)]
    expect_coords = [f"q{k}" for k in range(n + 1)]
    if speeds != expect_speeds or coords != expect_coords:
        return [f"kane order {speeds} / {coords} is not u0..u{n} / q0..q{n}"]
    bad = []
    bad += compare_matrix("M", kane["M"], sym["M"], speeds, speeds)
    bad += compare_matrix("C", kane["C"], sym["C"], speeds, speeds)
    bad += compare_matrix("K", kane["K"], sym["K"], speeds, coords)
    # The state matrices: kane leaves out the cyclic cart coordinate q0.
    sym_a, sym_state = sym["A"], sym["state"]
    for s in sym_state:
        if s not in kane["state"]:
            sym_a = drop_state(sym_a, sym_state, s)
            sym_state = [x for x in sym_state if x != s]
    if sym_state != kane["state"]:
        return bad + [f"state orders differ: kane {kane['state']}, SymPy {sym_state}"]
    bad += compare_matrix("A", kane["A"], sym_a, sym_state, sym_state)
    return bad


def ratio(a, b):
    return a / b if b > 0 else math.nan


def table_row(kane, sym):
    return {
        "n": kane["n"],
        "sympy_derive_ms": sym["derive_ms"],
        "sympy_linearize_ms": sym["linearize_ms"],
        "kane_derive_ms": kane["derive_ms"],
        "kane_linearize_ms": kane["linearize_ms"],
        "derive_ratio": ratio(sym["derive_ms"], kane["derive_ms"]),
        "linearize_ratio": ratio(sym["linearize_ms"], kane["linearize_ms"]),
        "sympy_lambdify_us": sym["state_matrix_us"],
        "kane_state_matrix_us": kane["state_matrix_us"],
        "state_matrix_ratio": ratio(sym["state_matrix_us"], kane["state_matrix_us"]),
        "sympy_reps": sym["reps"],
        "sympy_lambdify_build_ms": sym["lambdify_build_ms"],
        "kane_nonlinear_nodes": kane["nonlinear_nodes"],
        "kane_linear_nodes": kane["linear_nodes"],
        "status": "measured",
    }


COLUMNS = (
    ("n", "n", "{}"),
    ("sympy_derive_ms", "SymPy derive ms", "{:.1f}"),
    ("sympy_linearize_ms", "SymPy linearise ms", "{:.1f}"),
    ("kane_derive_ms", "kane derive ms", "{:.3f}"),
    ("kane_linearize_ms", "kane linearise ms", "{:.3f}"),
    ("derive_ratio", "derive ratio", "{:.0f}"),
    ("linearize_ratio", "linearise ratio", "{:.0f}"),
    ("sympy_lambdify_us", "SymPy lambdify us/call", "{:.1f}"),
    ("kane_state_matrix_us", "kane StateMatrix::at us/call", "{:.2f}"),
    ("state_matrix_ratio", "ratio", "{:.1f}"),
)


def markdown_table(rows):
    lines = ["| " + " | ".join(h for _, h, _ in COLUMNS) + " |"]
    lines.append("| " + " | ".join("---" for _ in COLUMNS) + " |")
    for r in rows:
        lines.append("| " + " | ".join(f.format(r[k]) for k, _, f in COLUMNS) + " |")
    return "\n".join(lines)


def write_csv(path, rows, skipped):
    fields = list(table_row_keys())
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in rows:
            w.writerow(r)
        for n, why in skipped:
            w.writerow({"n": n, "status": f"skipped: {why}"})


def table_row_keys():
    return (
        "n", "sympy_derive_ms", "sympy_linearize_ms", "kane_derive_ms", "kane_linearize_ms",
        "derive_ratio", "linearize_ratio", "sympy_lambdify_us", "kane_state_matrix_us",
        "state_matrix_ratio", "sympy_reps", "sympy_lambdify_build_ms",
        "kane_nonlinear_nodes", "kane_linear_nodes", "status",
    )


def load_average():
    try:
        with open("/proc/loadavg") as f:
            return " ".join(f.read().split()[:3])
    except OSError:
        return "unknown"


def machine_description(load_before, seconds):
    import numpy
    import sympy

    uname = subprocess.run(["uname", "-a"], capture_output=True, text=True).stdout.strip()
    return [
        f"date: {time.strftime('%Y-%m-%d %H:%M:%S %Z')} (run took {seconds:.0f} s)",
        f"load average (1, 5, 15 min): {load_before} before, {load_average()} after",
        f"uname -a: {uname}",
        f"nproc: {os.cpu_count()}",
        f"python: {platform.python_version()}",
        f"sympy: {sympy.__version__}, numpy: {numpy.__version__}",
    ]


def measure(sizes, args):
    """Measure every size in order within the budgets: (rows, skipped)."""
    rows, skipped = [], []
    start = time.perf_counter()
    for i, n in enumerate(sizes):
        left = args.total_budget - (time.perf_counter() - start)
        timeout = min(args.budget_per_size, left)
        if timeout < 1:
            skipped += [(k, "not attempted (total budget used up)") for k in sizes[i:]]
            break
        kane = run_kane(n)
        print(f"n = {n}: kane done; SymPy (limit {timeout:.0f} s) ...", file=sys.stderr, flush=True)
        sym = run_sympy(n, args.max_reps, timeout)
        if sym is None:
            skipped.append((n, f"SymPy exceeded the time limit of {timeout:.0f} s"))
            skipped += [(k, f"not attempted (n = {n} exceeded its limit)") for k in sizes[i + 1:]]
            break
        bad = compare_results(kane, sym)
        if bad:
            print(f"MISMATCH at n = {n} (tolerance {RTOL:g} relative):", file=sys.stderr)
            for b in bad:
                print("  " + b, file=sys.stderr)
            sys.exit(1)
        print(f"n = {n}: matrices agree ({sym['reps']} SymPy repetitions)",
              file=sys.stderr, flush=True)
        rows.append(table_row(kane, sym))
    return rows, skipped


def parse_sizes(text):
    sizes = [int(s) for s in text.split(",") if s.strip()]
    if not sizes or any(n < 1 for n in sizes) or sizes != sorted(set(sizes)):
        raise argparse.ArgumentTypeError(f"sizes must be ascending positive integers: {text}")
    return sizes


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--sizes", type=parse_sizes, default=parse_sizes(DEFAULT_SIZES),
                   help=f"comma-separated ascending sizes n (default {DEFAULT_SIZES})")
    p.add_argument("--budget-per-size", type=float, default=120.0,
                   help="seconds allowed for the SymPy side of one size; repetitions "
                        "stop at half of it (default 120)")
    p.add_argument("--total-budget", type=float, default=900.0,
                   help="seconds allowed for the whole run (default 900)")
    p.add_argument("--max-reps", type=int, default=9,
                   help="SymPy repetitions per size at most (default 9)")
    p.add_argument("--csv", default=os.path.join(HERE, "results.csv"),
                   help="where to write the table as CSV")
    p.add_argument("--sympy-worker", type=int, help=argparse.SUPPRESS)
    return p.parse_args(argv)


def main(argv):
    args = parse_args(argv)
    if args.sympy_worker is not None:
        print(json.dumps(sympy_worker(args.sympy_worker, args.max_reps, args.budget_per_size)))
        return 0
    load_before = load_average()
    start = time.perf_counter()
    try:
        build_kane()
        rows, skipped = measure(args.sizes, args)
    except (RuntimeError, OSError, json.JSONDecodeError) as e:
        print(f"compare.py: {e}", file=sys.stderr)
        return 1
    write_csv(args.csv, rows, skipped)
    print("\n".join(machine_description(load_before, time.perf_counter() - start)))
    print(f"tolerance: {RTOL:g} relative (M, C, K, A agree at every measured n)")
    if skipped:
        measured = ", ".join(str(r["n"]) for r in rows) or "none"
        print(f"\nINCOMPLETE: measured n = {measured} only; skipped:")
        for n, why in skipped:
            print(f"  n = {n}: {why}")
    print()
    print(markdown_table(rows))
    if skipped:
        print(f"\nINCOMPLETE table: sizes {', '.join(str(n) for n, _ in skipped)} not measured.")
    print(f"\nCSV: {args.csv}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
