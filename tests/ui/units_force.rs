// A force written as a mass.
kane::model! {
    model Cart {
        parameters { m: "kg", k: "N/m" }
        coordinates { q: "m" }
        speeds { u: "m/s" }
        rate(q) = u;
        point P = O + q*N.x;
        particle cart { point: P, mass: m }
        force(P) = -m*N.y;
        small { states: 1 [q, u] }
    }
}

fn main() {}
