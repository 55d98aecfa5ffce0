//! A tour of the engine on the paper's contact constraints.
//!
//! Tu (2020) eqs. (24)-(25) are the normal-velocity conditions at the two wheel/rail
//! contacts, affine in the dependent speeds u1 (roll rate) and u6 (vertical speed).
//! The engine solves them symbolically (the paper's eqs. (26)-(30)), then truncates the
//! solution to first order in the states and first order in the conicity (section 2.5),
//! prints it as text and LaTeX, and emits Rust for it.
//!
//! Run: `cargo run --release -p kane-core --example tour`

use kane_core::{Context, Id, Orders, Result};

#[path = "support/contact.rs"]
mod contact;

fn main() -> Result<()> {
    let mut cx = Context::new();
    let contact::Contact {
        psi,
        phi,
        y,
        u1,
        u5,
        u6,
        lambda,
        eq24,
        eq25,
    } = contact::contact_conditions(&mut cx)?;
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
