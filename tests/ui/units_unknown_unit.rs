// A unit that is not SI.
kane::model! {
    model Cart {
        parameters { m: "kg", k: "kN/m" }
        coordinates { q: "m" }
        speeds { u: "m/s" }
        rate(q) = u;
        point P = O + q*N.x;
        particle cart { point: P, mass: m }
        force(P) = -k*q*N.x;
        small { states: 1 [q, u] }
    }
}

fn main() {}
