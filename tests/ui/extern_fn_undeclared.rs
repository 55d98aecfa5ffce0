// A function of the user's own, called without an `extern fn` declaration.
kane::model! {
    model Cart {
        parameters { m, k }
        coordinates { q }
        speeds { u }
        rate(q) = u;
        point P = O + q*N.x;
        vel(P) = u*N.x;
        particle cart { point: P, mass: m }
        force(P) = -k*polach(q)*N.x;
        small { states: 1 [q, u] }
    }
}

fn main() {}
