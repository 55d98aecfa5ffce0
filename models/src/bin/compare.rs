//! Timings and linear matrices of a library-API model, for the side-by-side
//! comparison with SymPy mechanics (`bench/compare-sympy/`).
//!
//! `compare nlink <n>`: the n-link pendulum on a cart of
//! `kane-core/examples/support/nlink.rs`. Times (median of repeated runs, each from a
//! fresh `Context`) (a) the derivation of the full nonlinear equations (model declared,
//! kinematic stage, `M u' = f`), (b) the linearisation by `Route::Truncation`
//! including that derivation, and (c) one call of `StateMatrix::at`. Prints one JSON
//! object: the timings in ms (state matrix in us per call), node counts, and the
//! linear `M`, `C`, `K` of `M u' + C u + K q = 0` (rows and columns in the order of
//! `speeds` and `coordinates`, `u0..un` and `q0..qn`) and the state matrix `A` of
//! `x' = A x` (state order `state`), at g = 9.81, l = 1.0, m = 0.5, m0 = 2.0.

use kane_core::mechanics::{Linear, Route, StateMatrix};
use kane_core::{Context, Id, Symbol};
use std::hint::black_box;
use std::process::ExitCode;
use std::time::{Duration, Instant};

#[path = "../../../kane-core/examples/support/nlink.rs"]
mod nlink;

/// The fixed parameter values of the comparison.
const PARAMS: [(&str, f64); 4] = [("g", 9.81), ("l", 1.0), ("m", 0.5), ("m0", 2.0)];

/// Repetitions of a timed stage: at least `MIN_REPS`, and on until `MIN_TIME` has
/// passed or `MAX_REPS` runs are done.
const MIN_REPS: usize = 5;
const MAX_REPS: usize = 201;
const MIN_TIME: Duration = Duration::from_millis(500);

fn param(cx: &Context, s: Symbol) -> Option<f64> {
    PARAMS.iter().find(|(n, _)| *n == cx.name(s)).map(|p| p.1)
}

/// Median of `f`'s wall time over repeated runs, in ms, and the number of runs.
fn median_ms<T>(mut f: impl FnMut() -> T) -> (f64, usize) {
    let mut times = Vec::new();
    let start = Instant::now();
    while times.len() < MIN_REPS || (start.elapsed() < MIN_TIME && times.len() < MAX_REPS) {
        let t = Instant::now();
        black_box(f());
        times.push(t.elapsed().as_secs_f64() * 1e3);
    }
    times.sort_by(f64::total_cmp);
    (times[times.len() / 2], times.len())
}

/// Median time per call of `f` in us: batches of calls, each at least 10 ms long.
fn per_call_us<T>(mut f: impl FnMut() -> T) -> (f64, usize) {
    let mut batch = 1usize;
    loop {
        let t = Instant::now();
        for _ in 0..batch {
            black_box(f());
        }
        if t.elapsed() >= Duration::from_millis(10) {
            break;
        }
        batch *= 2;
    }
    let (ms, _) = median_ms(|| {
        for _ in 0..batch {
            black_box(f());
        }
    });
    (ms * 1e3 / batch as f64, batch)
}

/// A number as JSON (non-finite values are not JSON numbers: `null`).
fn num(x: f64) -> String {
    if x.is_finite() {
        format!("{x:?}")
    } else {
        "null".into()
    }
}

fn matrix_json(rows: &[Vec<f64>]) -> String {
    let rows: Vec<String> = rows
        .iter()
        .map(|r| {
            let r: Vec<String> = r.iter().map(|&x| num(x)).collect();
            format!("[{}]", r.join(", "))
        })
        .collect();
    format!("[{}]", rows.join(", "))
}

fn names_json(cx: &Context, syms: &[Symbol]) -> String {
    let v: Vec<String> = syms
        .iter()
        .map(|&s| format!("\"{}\"", cx.name(s)))
        .collect();
    format!("[{}]", v.join(", "))
}

fn evaluate(cx: &Context, m: &[Vec<Id>]) -> Result<Vec<Vec<f64>>, kane_core::Error> {
    let p = |s| param(cx, s);
    m.iter()
        .map(|r| r.iter().map(|&e| cx.eval(e, &p)).collect())
        .collect()
}

fn linear_nodes(cx: &Context, lin: &Linear) -> usize {
    let mut roots: Vec<Id> = lin.mass.iter().flatten().copied().collect();
    roots.extend(lin.damping.iter().flatten());
    roots.extend(lin.stiffness.iter().flatten());
    cx.dag_size(&roots)
}

fn run_nlink(n: usize) -> Result<String, String> {
    let err = |e: kane_core::Error| e.to_string();
    // Untimed run: the results and node counts.
    let mut cx = Context::new();
    let sys = nlink::nlink(&mut cx, n);
    let d = sys.model.derive(&mut cx).map_err(err)?;
    let eqs = d.equations(&mut cx).map_err(err)?;
    let mut roots: Vec<Id> = eqs.mass.iter().flatten().copied().collect();
    roots.extend(&eqs.forcing);
    let nonlinear_nodes = cx.dag_size(&roots);
    let lin = d.linearize(&mut cx, Route::Truncation).map_err(err)?;
    let lin_nodes = linear_nodes(&cx, &lin);
    let (m, c, k) = (
        evaluate(&cx, &lin.mass).map_err(err)?,
        evaluate(&cx, &lin.damping).map_err(err)?,
        evaluate(&cx, &lin.stiffness).map_err(err)?,
    );
    let forms = lin.forms(&mut cx).map_err(err)?;
    let sm = StateMatrix::new(&cx, &forms).map_err(err)?;
    let p = |s| param(&cx, s);
    let a = sm.at(&p).map_err(|e| e.to_string())?;
    let a_rows: Vec<Vec<f64>> = (0..a.nrows())
        .map(|i| (0..a.ncols()).map(|j| a[(i, j)]).collect())
        .collect();
    let mut state = forms.coordinates.clone();
    state.extend(&forms.speeds);

    // Timed runs, each from a fresh context.
    let (derive_ms, derive_reps) = median_ms(|| {
        let mut cx = Context::new();
        let sys = nlink::nlink(&mut cx, n);
        let d = sys.model.derive(&mut cx).unwrap();
        d.equations(&mut cx).unwrap()
    });
    let (linearize_ms, linearize_reps) = median_ms(|| {
        let mut cx = Context::new();
        let sys = nlink::nlink(&mut cx, n);
        let d = sys.model.derive(&mut cx).unwrap();
        d.linearize(&mut cx, Route::Truncation).unwrap()
    });
    let (state_us, state_batch) = per_call_us(|| sm.at(&p).unwrap());

    Ok(format!(
        "{{\"model\": \"nlink\", \"n\": {n}, \
         \"params\": {{\"g\": 9.81, \"l\": 1.0, \"m\": 0.5, \"m0\": 2.0}}, \
         \"derive_ms\": {}, \"derive_reps\": {derive_reps}, \
         \"linearize_ms\": {}, \"linearize_reps\": {linearize_reps}, \
         \"state_matrix_us\": {}, \"state_matrix_batch\": {state_batch}, \
         \"nonlinear_nodes\": {nonlinear_nodes}, \"linear_nodes\": {lin_nodes}, \
         \"context_nodes\": {}, \
         \"speeds\": {}, \"coordinates\": {}, \"M\": {}, \"C\": {}, \"K\": {}, \
         \"state\": {}, \"A\": {}}}",
        num(derive_ms),
        num(linearize_ms),
        num(state_us),
        cx.len(),
        names_json(&cx, &lin.speeds),
        names_json(&cx, &lin.coordinates),
        matrix_json(&m),
        matrix_json(&c),
        matrix_json(&k),
        names_json(&cx, &state),
        matrix_json(&a_rows),
    ))
}

const USAGE: &str = "usage: compare nlink <n>   (n >= 1: links of the pendulum on a cart)";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.as_slice() {
        [model, n] if model == "nlink" => match n.parse::<usize>() {
            Ok(n) if n >= 1 => run_nlink(n),
            _ => Err(format!("bad size `{n}`\n{USAGE}")),
        },
        _ => Err(USAGE.into()),
    };
    match result {
        Ok(json) => {
            println!("{json}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("compare: {e}");
            ExitCode::FAILURE
        }
    }
}
