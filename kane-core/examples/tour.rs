//! A tour of the engine on the paper's contact constraints.
//!
//! Tu (2020) eqs. (24)-(25) are the normal-velocity conditions at the two wheel/rail
//! contacts, affine in the dependent speeds u1 (roll rate) and u6 (vertical speed).
//! The engine solves them symbolically (the paper's eqs. (26)-(30)), then truncates the
//! solution to first order in the states and first order in the conicity (section 2.5),
//! prints it as text and LaTeX, and emits Rust for it.
//!
//! Run: `cargo run --release -p kane-core --example tour`

use kane_core::{Context, Id, Orders, Result, Role};

fn main() -> Result<()> {
    let mut cx = Context::new();
    let psi = cx.symbol("psi", Role::Coordinate)?;
    let phi = cx.symbol("phi", Role::Coordinate)?;
    let y = cx.symbol("y", Role::Coordinate)?;
    let u1 = cx.symbol("u1", Role::Speed)?;
    let u5 = cx.symbol("u5", Role::Speed)?;
    let u6 = cx.symbol("u6", Role::Speed)?;
    let lambda = cx.symbol("lambda", Role::Parameter)?;
    let (a, r0, v) = (cx.parameter("a")?, cx.parameter("r0")?, cx.parameter("V")?);
    let [psi_e, phi_e, y_e, l] = [psi, phi, y, lambda].map(|s| cx.sym(s));
    let [u1_e, u5_e, u6_e] = [u1, u5, u6].map(|s| cx.sym(s));

    // Contact angles delta_L = delta_R = lambda; Delta_L = Delta_R = 0 (section 2.5).
    // r_L = r0 + y tan(lambda), r_R = r0 - y tan(lambda)   (eq. 21)
    let tl = cx.tan(l);
    let ytl = cx.mul(y_e, tl);
    let r_l = cx.add(r0, ytl);
    let r_r = cx.sub(r0, ytl);
    // w = u5 cos(psi) - V sin(psi)
    let cpsi = cx.cos(psi_e);
    let spsi = cx.sin(psi_e);
    let t1 = cx.mul(u5_e, cpsi);
    let t2 = cx.mul(v, spsi);
    let w = cx.sub(t1, t2);
    let (cl, sl) = (cx.cos(l), cx.sin(l));
    let lp = cx.add(l, phi_e);
    let lm = cx.sub(l, phi_e);
    let (c_lp, s_lp, c_lm, s_lm) = (cx.cos(lp), cx.sin(lp), cx.cos(lm), cx.sin(lm));
    // eq. (24): [a cos(dL) - rL sin(dL)] u1 + cos(dL + phi) u6 - sin(dL + phi) w = 0
    let k_l = {
        let p = cx.mul(a, cl);
        let q = cx.mul(r_l, sl);
        cx.sub(p, q)
    };
    let eq24 = {
        let p = cx.mul(k_l, u1_e);
        let q = cx.mul(c_lp, u6_e);
        let r = cx.mul(s_lp, w);
        let s = cx.add(p, q);
        cx.sub(s, r)
    };
    // eq. (25): -[a cos(dR) - rR sin(dR)] u1 + cos(dR - phi) u6 + sin(dR - phi) w = 0
    let k_r = {
        let p = cx.mul(a, cl);
        let q = cx.mul(r_r, sl);
        cx.sub(p, q)
    };
    let eq25 = {
        let p = cx.mul(k_r, u1_e);
        let q = cx.mul(c_lm, u6_e);
        let r = cx.mul(s_lm, w);
        let s = cx.add(q, r);
        cx.sub(s, p)
    };
    println!("eq. (24): {} = 0", cx.to_text(eq24));
    println!("eq. (25): {} = 0\n", cx.to_text(eq25));

    let sol = cx.solve_affine(&[eq24, eq25], &[u1, u6])?;
    println!(
        "u1, u6 solved exactly (eqs. 26-27): {} + {} DAG nodes",
        cx.dag_size(&[sol[0]]),
        cx.dag_size(&[sol[1]])
    );

    let orders =
        Orders::new()
            .group("states", 1, &[psi, phi, y, u5])
            .group("conicity", 1, &[lambda]);
    let lin: Vec<Id> = cx.truncate_all(&sol, &orders)?;
    println!("\nfirst order in the states and in lambda (compare eq. 40):");
    println!("  u1 = {}", cx.to_text(lin[0]));
    println!("  u6 = {}", cx.to_text(lin[1]));
    println!("  LaTeX: u_1 = {}", cx.to_latex(lin[0]));

    let code = cx.to_rust_source(&lin, &|s| format!("x.{}", cx.name(s)))?;
    println!(
        "\nas Rust ({} ops):\n{}[{}]",
        code.operations,
        code.bindings,
        code.outputs.join(", ")
    );

    // Numerical check against the exact solution at a small state.
    let vals = |s| {
        Some(match cx.name(s) {
            "psi" => 1e-4,
            "phi" => 2e-4,
            "y" => 1e-4,
            "u5" => 3e-4,
            "lambda" => 0.05,
            "a" => 0.7176,
            "r0" => 0.533,
            "V" => 40.0,
            _ => return None,
        })
    };
    let exact = cx.eval(sol[0], &vals)?;
    let approx = cx.eval(lin[0], &vals)?;
    println!("\nu1 at a small state: exact {exact:.6e}, truncated {approx:.6e}");
    Ok(())
}
