// Default values on some parameters but not all.
kane::model! {
    model Oscillator {
        parameters { m: "kg" = 2.5, k: "N/m" }
        coordinates { q: "m" }
        speeds { u: "m/s" }
        rate(q) = u;
        point P = O + q*N.x;
        particle mass { point: P, mass: m }
        force(P) = -k*q*N.x;
        small { states: 1 [q, u] }
    }
}

fn main() {}
