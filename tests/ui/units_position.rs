// A point placed by a velocity.
kane::model! {
    model Cart {
        parameters { m: "kg", k: "N/m", V: "m/s" }
        coordinates { q: "m" }
        speeds { u: "m/s" }
        rate(q) = u;
        point P = O + q*N.x + V*N.y;
        particle cart { point: P, mass: m }
        force(P) = -k*q*N.x;
        small { states: 1 [q, u] }
    }
}

fn main() {}
