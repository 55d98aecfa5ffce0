// A dead band of negative width, known when the model is compiled.
kane::model! {
    model Stop {
        parameters { m, k }
        coordinates { q }
        speeds { u }
        rate(q) = u;
        point P = O + q*N.x;
        vel(P) = u*N.x;
        particle cart { point: P, mass: m }
        force(P) = -k*deadzone(q, -0.01)*N.x;
        small { states: 1 [q, u] }
    }
}

fn main() {}
