// A tuple-valued `extern fn` used as one value.
pub mod laws {
    pub fn creep_law(x: f64, y: f64) -> (f64, f64) {
        (x, y)
    }
}

kane::model! {
    model Cart {
        parameters { m, k }
        coordinates { q }
        speeds { u }
        extern fn creep_law(x: f64, y: f64) -> (f64, f64) = crate::laws::creep_law;
        rate(q) = u;
        point P = O + q*N.x;
        vel(P) = u*N.x;
        particle cart { point: P, mass: m }
        force(P) = -k*creep_law(q, u)*N.x;
        small { states: 1 [q, u] }
    }
}

fn main() {}
