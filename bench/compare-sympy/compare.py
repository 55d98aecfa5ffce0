#!/usr/bin/env python3
"""The n-link pendulum on a cart and the Tu (2020) wheelset, side by side: SymPy
mechanics against kane.

For each size n, the n-link pendulum is derived with
``sympy.physics.mechanics.KanesMethod`` (in a child process with a time limit) and
with kane (``cargo run --release -p models --bin compare -- nlink <n>``); the wheelset
likewise (``... compare -- wheelset``), with the same constraints, forces and contact
geometry, and SymPy's exact linearisation truncated to kane's first order in the
conicity. The linear matrices and the state matrix are compared entry by entry at
fixed parameter values; any difference beyond the tolerance is a failure (non-zero
exit, before any table). Then the timings are printed as tables and written as CSV.
See README.md for the conventions.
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
# The wheelset's parameters: Tu (2020) section 5 (Ahmadian and Yang 1998), b = 1 m,
# k_psi = 2 b^2 k_x, c_psi = 2 b^2 c_x (eq. (70)), and the forward speed V of the
# comparison, exactly as the kane binary uses them (checked against its JSON).
WHEELSET_PARAMS = (
    ("a", "0.7176"), ("r0", "0.533"), ("lambda", "0.05"), ("m", "1800.0"),
    ("f11", "6728000.0"), ("f22", "1000.0"), ("f12", "1200.0"), ("f33", "6728000.0"),
    ("I1", "625.7"), ("I2", "133.92"), ("k_x", "86700.0"), ("c_x", "21000.0"),
    ("k_y", "86700.0"), ("c_y", "21000.0"), ("k_psi", "173400.0"), ("c_psi", "42000.0"),
    ("W_A", "38492.4"), ("V", "30.0"),
)
DEFAULT_MODELS = "wheelset,nlink"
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


# ---------------------------------------------------------------- the SymPy wheelset


def wheelset_model():
    """Declare the Tu (2020) wheelset exactly as kane-core's examples/support/wheelset.rs
    (``Contact::Tangency``) and models/src/wheelset.rs.

    Frames A = N turned about n3 by psi, B = A about a1 by phi, D = B about b2 by spin;
    speeds by eqs. (5) and (10): w_D = u1 b1 + u2 b2 + u3 b3, v_G = u4 n1 + u5 n2 + u6 n3
    (the kinematic equations are u_k minus the same components of the angular velocity
    from the orientation, and u4..u6 = x', y', z'). Contact: frames CL, CR turned from B
    about b2 by theta with sin(theta_L) = -tan(lambda) tan(psi), sin(theta_R) =
    tan(lambda) tan(psi) (the knife-edge rail tangent to the yawed cone), l = CL turned
    about its first axis by lambda, r = CR by -lambda; r_L = r0 + y tan(lambda), r_R =
    r0 - y tan(lambda); P = G + a b2 - r_L CL3 and Q = G - a b2 - r_R CR3, points of D.
    Constraints (13) u4 = V, (15) spin' = V/r0 (spin' = u2 - u3 tan(phi) by the
    kinematic equations), (22) v_P . l3 = 0, (23) v_Q . r3 = 0; independent u3, u5.
    Kalker creep forces and moments from creepages divided by V, suspension to a frame
    moving at V, axle load -W_A n3, body of inertia diag(I1, I2, I1) in B.
    """
    import sympy as sm
    import sympy.physics.mechanics as me

    t = me.dynamicsymbols._t
    q = me.dynamicsymbols("x y z psi phi spin")
    x, y, z, psi, phi, spin = q
    u = me.dynamicsymbols("u1:7")
    u1, u2, u3, u4, u5, u6 = u
    names = [name for name, _ in WHEELSET_PARAMS]
    p = dict(zip(names, sm.symbols(names)))
    a, r0, lam, v = p["a"], p["r0"], p["lambda"], p["V"]

    frame_n = me.ReferenceFrame("N")
    frame_a = frame_n.orientnew("A", "Axis", (psi, frame_n.z))
    frame_b = frame_a.orientnew("B", "Axis", (phi, frame_a.x))
    frame_d = frame_b.orientnew("D", "Axis", (spin, frame_b.y))
    w_q = frame_d.ang_vel_in(frame_n)
    kdes = [u1 - w_q.dot(frame_b.x), u2 - w_q.dot(frame_b.y), u3 - w_q.dot(frame_b.z),
            u4 - x.diff(t), u5 - y.diff(t), u6 - z.diff(t)]
    frame_d.set_ang_vel(frame_n, u1 * frame_b.x + u2 * frame_b.y + u3 * frame_b.z)
    origin = me.Point("O")
    origin.set_vel(frame_n, 0)
    centre = origin.locatenew("G", x * frame_n.x + y * frame_n.y + z * frame_n.z)
    centre.set_vel(frame_n, u4 * frame_n.x + u5 * frame_n.y + u6 * frame_n.z)

    # Contact frames and points (Table 2, eqs. (18), (21)), Delta_L = Delta_R = 0.
    sin_l = -sm.tan(lam) * sm.tan(psi)
    sin_r = sm.tan(lam) * sm.tan(psi)
    round_l = frame_b.orientnew("CL", "Axis", (sm.asin(sin_l), frame_b.y))
    round_r = frame_b.orientnew("CR", "Axis", (sm.asin(sin_r), frame_b.y))
    frame_l = round_l.orientnew("l", "Axis", (lam, round_l.x))
    frame_r = round_r.orientnew("r", "Axis", (-lam, round_r.x))
    r_l = r0 + y * sm.tan(lam)
    r_r = r0 - y * sm.tan(lam)
    pp = centre.locatenew("P", a * frame_b.y - r_l * round_l.z)
    qq = centre.locatenew("Q", -a * frame_b.y - r_r * round_r.z)
    pp.v2pt_theory(centre, frame_n, frame_d)
    qq.v2pt_theory(centre, frame_n, frame_d)
    v_p, v_q = pp.vel(frame_n), qq.vel(frame_n)

    # Constraints (13), (15), (22), (23).
    constraints = [u4 - v, u2 - u3 * sm.tan(phi) - v / r0,
                   v_p.dot(frame_l.z), v_q.dot(frame_r.z)]

    # Creepages (51)-(53), (56)-(58) and Kalker's linear creep forces (54)-(55), (59)-(60).
    w = frame_d.ang_vel_in(frame_n)
    loads = []
    for point, vel, e in ((pp, v_p, frame_l), (qq, v_q, frame_r)):
        xi_1 = vel.dot(e.x) / v
        xi_2 = vel.dot(e.y) / v
        xi_sp = w.dot(e.z) / v
        loads.append((point, -p["f33"] * xi_1 * e.x - (p["f11"] * xi_2 + p["f12"] * xi_sp) * e.y))
        loads.append((frame_d, (p["f12"] * xi_2 - p["f22"] * xi_sp) * e.z))
    # Suspension (68)-(70) relative to a frame moving at V, axle load (71).
    loads.append((centre,
                  -(2 * p["k_x"] * (x - v * t) + 2 * p["c_x"] * (u4 - v)) * frame_n.x
                  - (2 * p["k_y"] * y + 2 * p["c_y"] * u5) * frame_n.y
                  - p["W_A"] * frame_n.z))
    loads.append((frame_d, -(p["k_psi"] * psi + p["c_psi"] * u3) * frame_n.z))
    inertia = me.inertia(frame_b, p["I1"], p["I2"], p["I1"])
    body = me.RigidBody("wheelset", centre, frame_d, p["m"], (inertia, centre))
    return {
        "frame": frame_n,
        "q": list(q),
        "u": list(u),
        "u_ind": [u3, u5],
        "u_dep": [u1, u2, u4, u6],
        "params": tuple(p[name] for name in names),
        "kdes": kdes,
        "constraints": constraints,
        "bodies": [body],
        "loads": loads,
    }


def wheelset_derive():
    """Model declared, KanesMethod (u3, u5 independent) built, kanes_equations; M, f read."""
    import sympy.physics.mechanics as me

    model = wheelset_model()
    kane = me.KanesMethod(
        model["frame"], q_ind=model["q"], u_ind=model["u_ind"], kd_eqs=model["kdes"],
        u_dependent=model["u_dep"], velocity_constraints=model["constraints"],
    )
    kane.kanes_equations(model["bodies"], model["loads"])
    _ = (kane.mass_matrix, kane.forcing)
    return model, kane


def wheelset_operating_point(model):
    """Coordinates 0 (x = V t at t = 0), u4 = x' = V, u2 = spin' = V/r0, other speeds
    and rates 0, u' = 0."""
    import sympy.physics.mechanics as me

    t = me.dynamicsymbols._t
    p = dict(zip([name for name, _ in WHEELSET_PARAMS], model["params"]))
    v, r0 = p["V"], p["r0"]
    rates = {"x": v, "spin": v / r0}
    speeds = {"u2": v / r0, "u4": v}
    point = {t: 0}
    for s in model["q"]:
        point[s] = 0
        point[s.diff(t)] = rates.get(plain(s), 0)
    for s in model["u"]:
        point[s] = speeds.get(plain(s), 0)
        point[s.diff(t)] = 0
    return point


def wheelset_linearize(model, kane):
    """M [q'; u'] = A [q; u3, u5] at the operating point, no simplification."""
    m_full, a_full, _, _ = kane.linearize(
        op_point=wheelset_operating_point(model), A_and_B=False, simplify=False
    )
    return m_full, a_full


def plain(s):
    """The name of a dynamic symbol without ``(t)``."""
    return str(s).replace("(t)", "")


# Dual numbers X0 + eps X1 (eps^2 = 0), eps standing for lambda: first-order Taylor
# coefficients in lambda carried exactly through products and solves.


def dual_of(matrix, values, lam):
    """Entries at the parameters: (value at lambda = 0, d/dlambda at lambda = 0)."""
    import numpy as np
    import sympy as sm

    x0 = np.zeros((matrix.rows, matrix.cols))
    x1 = np.zeros((matrix.rows, matrix.cols))
    for i in range(matrix.rows):
        for j in range(matrix.cols):
            e = matrix[i, j].xreplace(values)
            if e == 0:
                continue
            x0[i, j] = float(e.xreplace({lam: 0}))
            x1[i, j] = float(sm.diff(e, lam).xreplace({lam: 0}))
    return x0, x1


def dual_mul(a, b):
    return a[0] @ b[0], a[0] @ b[1] + a[1] @ b[0]


def dual_add(a, b):
    return a[0] + b[0], a[1] + b[1]


def dual_sub(a, b):
    return a[0] - b[0], a[1] - b[1]


def dual_solve(a, b):
    """a^-1 b: x0 = a0^-1 b0, x1 = a0^-1 (b1 - a1 x0)."""
    import numpy as np

    x0 = np.linalg.solve(a[0], b[0])
    return x0, np.linalg.solve(a[0], b[1] - a[1] @ x0)


def dual_take(a, rows, cols):
    import numpy as np

    return a[0][np.ix_(rows, cols)], a[1][np.ix_(rows, cols)]


def wheelset_linear(model, m_full, a_full):
    """SymPy's linearisation reduced to kane's forms and truncated like kane's.

    SymPy's ``M [q'; u'] = A x`` (x = [x, y, z, psi, phi, spin, u3, u5], u' in the
    order u3, u5, u1, u2, u4, u6) has 6 kinematic rows, 4 rows of the differentiated
    velocity constraints and 2 dynamic rows (Fr + Fr* of u3, u5, with the dependent
    u' in them). The first 10 rows are solved for q' and the dependent u', which are
    substituted into the dynamic rows: Mi u_i' = Ai x, the linearised Fr + Fr* of u3,
    u5 with the dependent speeds and accelerations eliminated, exact in lambda. kane's
    rows are -(Fr + Fr*) truncated at first order in lambda, so M = -Mi, C = Ai (speed
    columns), K = Ai (coordinate columns), each entry truncated to e(0) + lambda e'(0)
    (the elimination done in dual numbers, so the truncation is that of the eliminated
    rows). Returns the matrices (floats) and the exact-in-lambda state matrix.
    """
    import numpy as np
    import sympy as sm

    names = [name for name, _ in WHEELSET_PARAMS]
    p = dict(zip(names, model["params"]))
    lam = p["lambda"]
    exact = {p[name]: sm.Rational(value) for name, value in WHEELSET_PARAMS}
    values = {s: x for s, x in exact.items() if s != lam}
    lam_v = float(exact[lam])
    a_v = float(exact[p["a"]])
    n_q, n_i, n_u = len(model["q"]), len(model["u_ind"]), len(model["u"])
    n_c = n_u - n_i
    if m_full.shape != (n_q + n_u, n_q + n_u) or a_full.shape != (n_q + n_u, n_q + n_i):
        raise ValueError(f"SymPy's linearisation has shapes M {m_full.shape}, "
                         f"A {a_full.shape}, not the kinematic, constraint and dynamic "
                         f"rows over [q'; u'] and [q; u3, u5]")
    mm = dual_of(m_full, values, lam)
    aa = dual_of(a_full, values, lam)
    cons_rows = list(range(n_q + n_c))
    dyn_rows = list(range(n_q + n_c, n_q + n_u))
    ind_cols = list(range(n_q, n_q + n_i))
    solved_cols = list(range(n_q)) + list(range(n_q + n_i, n_q + n_u))
    all_x = list(range(n_q + n_i))
    e = dual_take(mm, cons_rows, solved_cols)
    w_x = dual_solve(e, dual_take(aa, cons_rows, all_x))
    f = dual_take(mm, cons_rows, ind_cols)
    w_u = dual_solve(e, (-f[0], -f[1]))
    md_w = dual_take(mm, dyn_rows, solved_cols)
    mi = dual_add(dual_take(mm, dyn_rows, ind_cols), dual_mul(md_w, w_u))
    ai = dual_sub(dual_take(aa, dyn_rows, all_x), dual_mul(md_w, w_x))

    def trunc(d):
        return d[0] + lam_v * d[1]

    mi_t, ai_t = trunc(mi), trunc(ai)
    # The kinematic rows: q' = Wx x (+ Wu u_i', which must vanish).
    rates = trunc((w_x[0][:n_q], w_x[1][:n_q]))
    rates_accel = trunc((w_u[0][:n_q], w_u[1][:n_q]))
    # The exact-in-lambda state matrix, as SymPy's A_and_B=True would give it.
    exact_m = np.array(to_floats(m_full, exact), dtype=float)
    exact_a = np.array(to_floats(a_full, exact), dtype=float)
    state_exact = np.linalg.solve(exact_m, exact_a)[: n_q + n_i]
    return {
        "coordinates": [plain(s) for s in model["q"]],
        "speeds": [plain(s) for s in model["u_ind"]],
        "M": (-mi_t).tolist(),
        "C": ai_t[:, n_q:].tolist(),
        "K": ai_t[:, :n_q].tolist(),
        "rates": rates.tolist(),
        "rates_accel": rates_accel.tolist(),
        "lambda_over_a": lam_v / a_v,
        "state_exact": state_exact.tolist(),
    }


def wheelset_state_matrix_function(model, m_full, a_full):
    """lambdify M and A over the parameters; one call gives SymPy's state matrix of
    x = [q; u3, u5]: the q' and u3', u5' rows of M^-1 A (NumPy)."""
    import numpy as np
    import sympy as sm

    matrices = sm.lambdify(model["params"], [m_full, a_full], modules="numpy")
    n_x = len(model["q"]) + len(model["u_ind"])

    def state_matrix(*args):
        mv, av = matrices(*args)
        return np.linalg.solve(mv, av)[:n_x]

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


def timed_pipeline(derive_fn, linearize_fn):
    """One repetition from a cleared SymPy cache: (derive s, linearize s, results)."""
    from sympy.core.cache import clear_cache

    clear_cache()
    t0 = time.perf_counter()
    model, kane = derive_fn()
    t1 = time.perf_counter()
    m_full, a_full = linearize_fn(model, kane)
    t2 = time.perf_counter()
    return t1 - t0, t2 - t1, (model, m_full, a_full)


def timed_repetitions(derive_fn, linearize_fn, max_reps, budget):
    """Repetitions while they fit in half the budget: the median derive and linearise
    times in ms (linearise including its derivation), the count, the last results."""
    import sympy.physics.mechanics  # noqa: F401  (imported before any timing)

    start = time.perf_counter()
    derive_s, linear_s = [], []
    while True:
        d, lin, results = timed_pipeline(derive_fn, linearize_fn)
        derive_s.append(d)
        linear_s.append(d + lin)
        spent = time.perf_counter() - start
        # Another repetition only while it fits in half the budget.
        if len(derive_s) >= max_reps or spent + 1.2 * (d + lin) > budget / 2:
            break
    timings = {
        "reps": len(derive_s),
        "derive_ms": statistics.median(derive_s) * 1e3,
        "linearize_ms": statistics.median(linear_s) * 1e3,
    }
    return timings, results


def sympy_worker(n, max_reps, budget):
    """Time SymPy on size n and return the timings and matrices (runs in a child)."""
    import numpy as np

    timings, (model, m_full, a_full) = timed_repetitions(
        lambda: derive(n), linearize, max_reps, budget
    )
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
        **timings,
        "lambdify_build_ms": lambdify_s * 1e3,
        "state_matrix_us": per_call,
        "state_matrix_batch": batch,
        "state": [plain(s) for s in list(model["q"]) + list(model["u"])],
        "M": mass,
        "C": damping,
        "K": stiffness,
        "A": a_state,
    }


def wheelset_worker(max_reps, budget):
    """Time SymPy on the wheelset and return the timings and reduced matrices."""
    import numpy as np

    timings, (model, m_full, a_full) = timed_repetitions(
        wheelset_derive, wheelset_linearize, max_reps, budget
    )
    linear = wheelset_linear(model, m_full, a_full)
    t0 = time.perf_counter()
    state_matrix = wheelset_state_matrix_function(model, m_full, a_full)
    lambdify_s = time.perf_counter() - t0
    args = tuple(float(v) for _, v in WHEELSET_PARAMS)
    per_call, batch = per_call_us(lambda: state_matrix(*args))
    lambdified = np.asarray(state_matrix(*args), dtype=float)
    # The lambdified function must give the state matrix computed from the exact
    # substitution (a check of the timed function, not of the comparison).
    exact = np.asarray(linear["state_exact"])
    worst = float(np.max(np.abs(lambdified - exact)) / max(np.max(np.abs(exact)), 1e-300))
    if worst > 1e-9:
        raise ValueError(f"lambdified wheelset state matrix differs from the exact one by {worst:g}")
    return {
        "model": "wheelset",
        **timings,
        "lambdify_build_ms": lambdify_s * 1e3,
        "state_matrix_us": per_call,
        "state_matrix_batch": batch,
        "sympy_state": linear["coordinates"] + linear["speeds"],
        **linear,
    }


# ---------------------------------------------------------------- the parent


def run_sympy(worker, max_reps, timeout):
    """The SymPy side (`worker`: a size n, or "wheelset") in a child process; None if
    it exceeds `timeout` s."""
    cmd = [
        sys.executable,
        os.path.abspath(__file__),
        "--sympy-worker",
        str(worker),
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
        raise RuntimeError(f"SymPy worker for {label(worker)} failed:\n{out.stderr}")
    return json.loads(out.stdout)


def label(worker):
    return "the wheelset" if worker == "wheelset" else f"n = {worker}"


def run_kane(worker):
    """The kane side (a size n, or "wheelset"): the compare binary's JSON."""
    args = ["wheelset"] if worker == "wheelset" else ["nlink", str(worker)]
    cmd = ["cargo", "run", "--quiet", "--release", "-p", "models", "--bin", "compare",
           "--"] + args
    out = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, check=False)
    if out.returncode != 0:
        raise RuntimeError(f"kane compare for {label(worker)} failed:\n{out.stderr}")
    return json.loads(out.stdout)


def build_kane():
    """Build the compare binary first, so no build time falls into a measurement."""
    cmd = ["cargo", "build", "--release", "-p", "models", "--bin", "compare"]
    if subprocess.run(cmd, cwd=REPO, check=False).returncode != 0:
        raise RuntimeError("cargo build of the compare binary failed")


def close(a, b, floor):
    return abs(a - b) <= max(RTOL * max(abs(a), abs(b)), floor)


# The largest difference seen by compare_matrix, relative to the larger of the two
# entries (or, for entries within the zero floor, to the matrix's largest entry).
LARGEST = {"difference": 0.0}


def compare_matrix(name, ours, theirs, rows, cols):
    """Differences of one matrix as messages naming the entry and both values."""
    if len(ours) != len(theirs) or any(len(r) != len(s) for r, s in zip(ours, theirs)):
        return [f"{name}: shapes differ (kane {len(ours)} rows, SymPy {len(theirs)} rows)"]
    scale = max([abs(x) for r in ours + theirs for x in r if x is not None] + [0.0])
    floor = ZERO_FLOOR * scale
    bad = []
    for i, (ro, rt) in enumerate(zip(ours, theirs)):
        for j, (a, b) in enumerate(zip(ro, rt)):
            if a is not None and a != b:
                big = max(abs(a), abs(b))
                rel = abs(a - b) / (big if big > floor else scale)
                LARGEST["difference"] = max(LARGEST["difference"], rel)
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


def columns(matrix, names, wanted):
    return [[row[names.index(c)] for c in wanted] for row in matrix]


def wheelset_forms(sym, integrated):
    """SymPy's truncated linear matrices mapped onto kane's reduced state.

    kane integrates phi' = (lambda/a) y' to phi = (lambda/a) y (`integrated`) and
    eliminates roll: K's y column gains (lambda/a) times its phi column. SymPy keeps phi
    (with x, z, spin, which kane finds not small, or cyclic). The same substitution on
    SymPy's side, after checking that SymPy's truncated phi' row is (lambda/a) times
    its y' row (so phi - (lambda/a) y is constant to first order: the mapping is
    exact at the order compared), and that x, z, spin enter nothing. Returns
    (problems, K over y, psi, T and R of y, psi).
    """
    coords, speeds = sym["coordinates"], sym["speeds"]
    x_names = coords + speeds
    k_over = sym["lambda_over_a"]
    bad = []
    if integrated != ["phi = lambda*y/a"]:
        bad.append(f"kane integrated {integrated}, expected ['phi = lambda*y/a'] (eq. (89))")
    rates = sym["rates"]
    iy, iphi = coords.index("y"), coords.index("phi")
    for j, name in enumerate(x_names):
        expect = k_over * rates[iy][j]
        if abs(rates[iphi][j] - expect) > ZERO_FLOOR:
            bad.append(
                f"SymPy's truncated phi' row, column {name}: {rates[iphi][j]!r}, not "
                f"(lambda/a) times the y' row ({expect!r}): roll does not integrate"
            )
    for i, row in enumerate(sym["rates_accel"]):
        if any(abs(v) > ZERO_FLOOR for v in row):
            bad.append(f"SymPy's {coords[i]}' depends on u3', u5': {row}")
    k_scale = max(abs(v) for row in sym["K"] for v in row)
    for gone in ("x", "z", "spin"):
        j = coords.index(gone)
        for i, row in enumerate(sym["K"]):
            if abs(row[j]) > ZERO_FLOOR * k_scale:
                bad.append(f"SymPy K (row {speeds[i]}, column {gone}): {row[j]!r}, "
                           f"but {gone} is in no equation of kane's")
        for i, row in enumerate(rates):
            if coords[i] in ("y", "psi") and abs(row[j]) > ZERO_FLOOR:
                bad.append(f"SymPy's {coords[i]}' involves {gone}: {row[j]!r}")

    def onto_state(row):
        """A row over x_names to the state coordinates y, psi (phi = (lambda/a) y)."""
        return [row[iy] + k_over * row[iphi], row[coords.index("psi")]]

    k_form = [onto_state(row) for row in sym["K"]]
    t_form = [[rates[coords.index(c)][len(coords) + j] for j in range(len(speeds))]
              for c in ("y", "psi")]
    r_form = [onto_state(rates[coords.index(c)]) for c in ("y", "psi")]
    return bad, k_form, t_form, r_form


def wheelset_state(m, c, k, t, r):
    """A = [[R, T], [-M^-1 K, -M^-1 C]] (the first-order form of kane's StateMatrix)."""
    import numpy as np

    m, c, k = np.asarray(m), np.asarray(c), np.asarray(k)
    top = np.hstack([np.asarray(r), np.asarray(t)])
    bottom = -np.linalg.solve(m, np.hstack([k, c]))
    return np.vstack([top, bottom])


def compare_wheelset(kane, sym):
    """Every linear matrix of kane's wheelset against SymPy's, truncated like kane's."""
    bad = []
    params = {name: float(v) for name, v in WHEELSET_PARAMS}
    if kane["params"] != params:
        return [f"kane's parameters {kane['params']} are not compare.py's {params}"]
    expect = {
        "speeds": ["u3", "u5"],
        "coordinates": ["y", "psi", "phi"],
        "form_coordinates": ["y", "psi"],
        "state": ["y", "psi", "u3", "u5"],
        "macro_state": ["y", "psi", "u3", "u5"],
    }
    for key, value in expect.items():
        if kane[key] != value:
            bad.append(f"kane {key} {kane[key]}, expected {value}")
    if sym["speeds"] != kane["speeds"]:
        bad.append(f"speeds differ: kane {kane['speeds']}, SymPy {sym['speeds']}")
    if bad:
        return bad
    speeds, coords = kane["speeds"], kane["coordinates"]
    sym_k = columns(sym["K"], sym["coordinates"], coords)
    bad += compare_matrix("M", kane["M"], sym["M"], speeds, speeds)
    bad += compare_matrix("C", kane["C"], sym["C"], speeds, speeds)
    bad += compare_matrix("K", kane["K"], sym_k, speeds, coords)
    problems, k_form, t_form, r_form = wheelset_forms(sym, kane["integrated"])
    bad += problems
    state_q = kane["form_coordinates"]
    bad += compare_matrix("form_K", kane["form_K"], k_form, speeds, state_q)
    # The second-order form: the coordinate whose rate each speed is (psi' = u3, y' = u5).
    so = kane["second_order"]
    scale, order = [], []
    for j in range(len(speeds)):
        rows = [i for i, row in enumerate(t_form) if row[j] != 0.0]
        if len(rows) != 1:
            return bad + [f"SymPy: no single coordinate has the rate {speeds[j]}: T = {t_form}"]
        order.append(state_q[rows[0]])
        scale.append(t_form[rows[0]][j])
    if so["coordinates"] != order:
        bad.append(f"second-order coordinates: kane {so['coordinates']}, SymPy {order}")
    else:
        m2 = [[x / s for x, s in zip(row, scale)] for row in sym["M"]]
        c2 = [[x / s for x, s in zip(row, scale)] for row in sym["C"]]
        k2 = columns(k_form, state_q, order)
        bad += compare_matrix("second_order.M", so["M"], m2, speeds, order)
        bad += compare_matrix("second_order.C", so["C"], c2, speeds, order)
        bad += compare_matrix("second_order.K", so["K"], k2, speeds, order)
    a_sym = wheelset_state(sym["M"], sym["C"], k_form, t_form, r_form).tolist()
    state = kane["state"]
    bad += compare_matrix("A (StateMatrix::at)", kane["A"], a_sym, state, state)
    bad += compare_matrix("A (generated Wheelset::state_matrix)", kane["A_macro"], a_sym,
                          state, state)
    return bad


def exact_lambda_difference(kane, sym):
    """How far SymPy's exact-in-lambda state matrix (not truncated) is from kane's, on
    the common states with phi = (lambda/a) y: largest difference / largest entry."""
    names = sym["sympy_state"]
    k_over = sym["lambda_over_a"]
    iy, iphi = names.index("y"), names.index("phi")
    rows = [names.index(s) for s in kane["state"]]
    exact = sym["state_exact"]
    worst = 0.0
    scale = max(abs(v) for row in kane["A"] for v in row)
    for i, r in enumerate(rows):
        for j, s in enumerate(kane["state"]):
            v = exact[r][names.index(s)]
            if s == "y":
                v = exact[r][iy] + k_over * exact[r][iphi]
            worst = max(worst, abs(v - kane["A"][i][j]))
    return worst / scale


def ratio(a, b):
    return a / b if b > 0 else math.nan


def table_row(kane, sym):
    return {
        "model": "nlink",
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


def wheelset_row(kane, sym):
    row = table_row(dict(kane, n=""), sym)
    row["model"] = "wheelset"
    row["kane_generated_us"] = kane["macro_state_matrix_us"]
    row["generated_ratio"] = ratio(sym["state_matrix_us"], kane["macro_state_matrix_us"])
    row["exact_lambda_difference"] = exact_lambda_difference(kane, sym)
    return row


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

WHEELSET_COLUMNS = (
    ("model", "model", "{}"),
    ("sympy_derive_ms", "SymPy derive ms", "{:.1f}"),
    ("sympy_linearize_ms", "SymPy linearise ms", "{:.1f}"),
    ("kane_derive_ms", "kane derive ms", "{:.3f}"),
    ("kane_linearize_ms", "kane linearise ms", "{:.3f}"),
    ("derive_ratio", "derive ratio", "{:.0f}"),
    ("linearize_ratio", "linearise ratio", "{:.0f}"),
    ("sympy_lambdify_us", "SymPy lambdify us/call", "{:.1f}"),
    ("kane_state_matrix_us", "kane StateMatrix::at us/call", "{:.2f}"),
    ("state_matrix_ratio", "ratio", "{:.0f}"),
    ("kane_generated_us", "kane generated state_matrix us/call", "{:.4f}"),
    ("generated_ratio", "ratio", "{:.0f}"),
)


def markdown_table(rows, cols=COLUMNS):
    lines = ["| " + " | ".join(h for _, h, _ in cols) + " |"]
    lines.append("| " + " | ".join("---" for _ in cols) + " |")
    for r in rows:
        lines.append("| " + " | ".join(f.format(r[k]) for k, _, f in cols) + " |")
    return "\n".join(lines)


CSV_FIELDS = (
    "model", "n", "sympy_derive_ms", "sympy_linearize_ms", "kane_derive_ms",
    "kane_linearize_ms", "derive_ratio", "linearize_ratio", "sympy_lambdify_us",
    "kane_state_matrix_us", "state_matrix_ratio", "kane_generated_us", "generated_ratio",
    "sympy_reps", "sympy_lambdify_build_ms", "kane_nonlinear_nodes", "kane_linear_nodes",
    "largest_difference", "exact_lambda_difference", "status",
)


def write_csv(path, rows, skipped):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=CSV_FIELDS, restval="")
        w.writeheader()
        for r in rows:
            w.writerow(r)
        for worker, why in skipped:
            model, n = ("wheelset", "") if worker == "wheelset" else ("nlink", worker)
            w.writerow({"model": model, "n": n, "status": f"skipped: {why}"})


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


class Mismatch(Exception):
    """The two systems' equations differ."""


def measure(workers, args):
    """Measure every worker ("wheelset", then the sizes) in order within the budgets:
    (rows, skipped). Raises Mismatch on any disagreement."""
    rows, skipped = [], []
    start = time.perf_counter()
    for i, worker in enumerate(workers):
        left = args.total_budget - (time.perf_counter() - start)
        timeout = min(args.budget_per_size, left)
        if timeout < 1:
            skipped += [(w, "not attempted (total budget used up)") for w in workers[i:]]
            break
        kane = run_kane(worker)
        print(f"{label(worker)}: kane done; SymPy (limit {timeout:.0f} s) ...",
              file=sys.stderr, flush=True)
        sym = run_sympy(worker, args.max_reps, timeout)
        if sym is None:
            skipped.append((worker, f"SymPy exceeded the time limit of {timeout:.0f} s"))
            if worker != "wheelset":
                skipped += [(w, f"not attempted (n = {worker} exceeded its limit)")
                            for w in workers[i + 1:]]
                break
            continue
        LARGEST["difference"] = 0.0
        if worker == "wheelset":
            bad = compare_wheelset(kane, sym)
        else:
            bad = compare_results(kane, sym)
        if bad:
            lines = [f"MISMATCH for {label(worker)} (tolerance {RTOL:g} relative):"]
            raise Mismatch("\n".join(lines + ["  " + b for b in bad]))
        print(f"{label(worker)}: matrices agree ({sym['reps']} SymPy repetitions)",
              file=sys.stderr, flush=True)
        row = wheelset_row(kane, sym) if worker == "wheelset" else table_row(kane, sym)
        row["largest_difference"] = LARGEST["difference"]
        rows.append(row)
    return rows, skipped


def parse_sizes(text):
    sizes = [int(s) for s in text.split(",") if s.strip()]
    if any(n < 1 for n in sizes) or sizes != sorted(set(sizes)):
        raise argparse.ArgumentTypeError(f"sizes must be ascending positive integers: {text}")
    return sizes


def parse_models(text):
    models = [s.strip() for s in text.split(",") if s.strip()]
    if not models or any(m not in ("nlink", "wheelset") for m in models):
        raise argparse.ArgumentTypeError(f"models are nlink and/or wheelset: {text}")
    return models


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--models", type=parse_models, default=parse_models(DEFAULT_MODELS),
                   help=f"comma-separated models to compare (default {DEFAULT_MODELS})")
    p.add_argument("--sizes", type=parse_sizes, default=parse_sizes(DEFAULT_SIZES),
                   help=f"comma-separated ascending sizes n of the n-link pendulum "
                        f"(default {DEFAULT_SIZES})")
    p.add_argument("--budget-per-size", type=float, default=120.0,
                   help="seconds allowed for the SymPy side of one size, or of the "
                        "wheelset; repetitions stop at half of it (default 120)")
    p.add_argument("--total-budget", type=float, default=900.0,
                   help="seconds allowed for the whole run (default 900)")
    p.add_argument("--max-reps", type=int, default=9,
                   help="SymPy repetitions per size at most (default 9)")
    p.add_argument("--csv", default=os.path.join(HERE, "results.csv"),
                   help="where to write the tables as CSV")
    p.add_argument("--sympy-worker", help=argparse.SUPPRESS)
    return p.parse_args(argv)


def main(argv):
    args = parse_args(argv)
    if args.sympy_worker is not None:
        if args.sympy_worker == "wheelset":
            result = wheelset_worker(args.max_reps, args.budget_per_size)
        else:
            result = sympy_worker(int(args.sympy_worker), args.max_reps, args.budget_per_size)
        print(json.dumps(result))
        return 0
    workers = (["wheelset"] if "wheelset" in args.models else []) + (
        args.sizes if "nlink" in args.models else [])
    if not workers:
        print("compare.py: nothing to measure (no wheelset and no sizes)", file=sys.stderr)
        return 2
    load_before = load_average()
    start = time.perf_counter()
    try:
        build_kane()
        rows, skipped = measure(workers, args)
    except Mismatch as e:
        print(f"compare.py: {e}", file=sys.stderr)
        print("compare.py: the two systems' equations disagree: no table.", file=sys.stderr)
        return 1
    except (RuntimeError, OSError, json.JSONDecodeError) as e:
        print(f"compare.py: {e}", file=sys.stderr)
        return 1
    write_csv(args.csv, rows, skipped)
    nlink_rows = [r for r in rows if r["model"] == "nlink"]
    wheel_rows = [r for r in rows if r["model"] == "wheelset"]
    print("\n".join(machine_description(load_before, time.perf_counter() - start)))
    agreed = []
    if nlink_rows:
        worst = max(r["largest_difference"] for r in nlink_rows)
        agreed.append(f"n-link: M, C, K, A agree at every measured n, largest relative "
                      f"difference {worst:.1e}")
    if wheel_rows:
        agreed.append(f"wheelset: M, C, K, form_K, second-order M, C, K and both A agree "
                      f"with SymPy's truncated at first order in lambda, largest relative "
                      f"difference {wheel_rows[0]['largest_difference']:.1e}")
    print(f"tolerance: {RTOL:g} relative")
    for line in agreed or ["nothing measured"]:
        print(f"  {line}")
    if skipped:
        measured = ", ".join(label(r["n"] if r["model"] == "nlink" else "wheelset")
                             for r in rows)
        print(f"\nINCOMPLETE: {'measured ' + measured + ' only' if rows else 'nothing measured'};"
              f" skipped:")
        for worker, why in skipped:
            print(f"  {label(worker)}: {why}")
    if wheel_rows:
        print()
        print("Wheelset (Tu 2020, tangency contact, section 5 parameters, V = 30 m/s):")
        print(f"SymPy's untruncated (exact in lambda) state matrix differs from kane's by "
              f"{wheel_rows[0]['exact_lambda_difference']:.2e} of its largest entry "
              f"(the O(lambda^2) terms kane drops; not part of the check)")
        print()
        print(markdown_table(wheel_rows, WHEELSET_COLUMNS))
    if nlink_rows:
        print()
        print("n-link pendulum on a cart:")
        print()
        print(markdown_table(nlink_rows))
    if skipped:
        print(f"\nINCOMPLETE tables: {', '.join(label(w) for w, _ in skipped)} not measured.")
    print(f"\nCSV: {args.csv}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
