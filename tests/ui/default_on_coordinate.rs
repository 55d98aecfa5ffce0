// A default value on a coordinate.
kane::model! {
    model Oscillator {
        parameters { m: "kg", k: "N/m" }
        coordinates { q: "m" = 0.1 }
        speeds { u: "m/s" }
        rate(q) = u;
        point P = O + q*N.x;
        particle mass { point: P, mass: m }
        force(P) = -k*q*N.x;
        small { states: 1 [q, u] }
    }
}

fn main() {}
