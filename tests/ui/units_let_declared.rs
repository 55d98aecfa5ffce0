// A `let` declared dimensionless whose value is a length.
kane::model! {
    model Cart {
        parameters { m: "kg", k: "N/m", l: "m" }
        coordinates { q: "m" }
        speeds { u: "m/s" }
        rate(q) = u;
        let strain: "1" = q;
        point P = O + q*N.x;
        particle cart { point: P, mass: m }
        force(P) = -k*l*strain*N.x;
        small { states: 1 [q, u] }
    }
}

fn main() {}
