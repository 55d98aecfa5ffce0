// A length's rate given by an angular speed.
kane::model! {
    model Cart {
        parameters { m: "kg", k: "N/m" }
        coordinates { q: "m" }
        speeds { u: "rad/s" }
        rate(q) = u;
        point P = O + q*N.x;
        particle cart { point: P, mass: m }
        force(P) = -k*q*N.x;
        small { states: 1 [q, u] }
    }
}

fn main() {}
