//! The generated functions allocate nothing per call: matrices and vectors are
//! fixed-size nalgebra values on the stack. Counted with a counting global allocator
//! (`allocation-counter`, which installs itself in this test binary only).

use kane::SVector;
use models::{Bogie, Wheelset};

#[test]
fn generated_functions_do_not_allocate() {
    let w = Wheelset::paper();
    let x = SVector::<f64, 8>::from_column_slice(&[0.0, 1e-3, 0.0, 2e-3, 1e-3, 0.0, 0.01, -0.02]);
    let s = SVector::<f64, 4>::new(1e-3, 2e-3, 0.01, -0.02);
    // The counter is live: a vector allocates.
    let probe = allocation_counter::measure(|| {
        std::hint::black_box(vec![1u8; 16]);
    });
    assert!(probe.count_total >= 1, "{probe:?}");
    // Warm up once (lazy statics of the standard library, if any).
    let _ = w.state_matrix(40.0);
    let info = allocation_counter::measure(|| {
        for v in [20.0, 40.0, 60.0] {
            let a = w.state_matrix(v).unwrap();
            let m = w.mass_matrix(v).unwrap();
            let c = w.damping_matrix(v).unwrap();
            let k = w.stiffness_matrix(v).unwrap();
            let dx = w.linear_rhs(v, &s).unwrap();
            let nl = w.rhs(v, 0.5, &x).unwrap();
            let j = w.jacobian(v, 0.5, &x).unwrap();
            std::hint::black_box((a, m, c, k, dx, nl, j));
        }
    });
    assert_eq!(info.count_total, 0, "{info:?}");
    // The bogie's twelve states and closed-form state matrix too.
    let b = Bogie::paper();
    let _ = b.state_matrix(40.0);
    let xb = SVector::<f64, 20>::from_fn(|i, _| 1e-3 * (i as f64).sin());
    let _ = b.rhs(40.0, 0.0, &xb);
    let info = allocation_counter::measure(|| {
        for v in [20.0, 40.0] {
            let a = b.state_matrix(v).unwrap();
            let k = b.stiffness_matrix(v).unwrap();
            let nl = b.rhs(v, 0.0, &xb).unwrap();
            std::hint::black_box((a, k, nl));
        }
    });
    assert_eq!(info.count_total, 0, "{info:?}");
}
