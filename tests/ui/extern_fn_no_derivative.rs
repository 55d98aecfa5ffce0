// The spring law is a function of the state, so linearising it needs its derivative,
// which the declaration does not give.
pub fn soft(x: f64) -> f64 {
    x / (1.0 + x * x).sqrt()
}

kane::model! {
    model Cart {
        parameters { m, k }
        coordinates { q }
        speeds { u }
        extern fn soft(x) = crate::soft;
        rate(q) = u;
        point P = O + q*N.x;
        vel(P) = u*N.x;
        particle cart { point: P, mass: m }
        force(P) = -k*soft(q)*N.x;
        small { states: 1 [q, u] }
    }
}

fn main() {}
