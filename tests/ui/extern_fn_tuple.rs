// An `extern fn` returns one f64: a creep law with several outputs is one function each.
kane::model! {
    model Cart {
        parameters { m, k }
        coordinates { q }
        speeds { u }
        extern fn creep_law(x: f64, y: f64) -> (f64, f64);
        rate(q) = u;
        point P = O + q*N.x;
        vel(P) = u*N.x;
        particle cart { point: P, mass: m }
        small { states: 1 [q, u] }
    }
}

fn main() {}
