// A damping times a displacement added to a stiffness force.
kane::model! {
    model Cart {
        parameters { m: "kg", k: "N/m", c: "N s/m" }
        coordinates { q: "m" }
        speeds { u: "m/s" }
        rate(q) = u;
        point P = O + q*N.x;
        particle cart { point: P, mass: m }
        force(P) = -(k*q + c*q)*N.x;
        small { states: 1 [q, u] }
    }
}

fn main() {}
