// The kink of `abs` written in a `let` that a force uses: the error is on the call.
kane::model! {
    model Drag {
        parameters { m, c }
        coordinates { q }
        speeds { u }
        rate(q) = u;
        point P = O + q*N.x;
        vel(P) = u*N.x;
        particle cart { point: P, mass: m }
        let drag = c*abs(u)*u;
        force(P) = -drag*N.x;
        small { states: 1 [q, u] }
    }
}

fn main() {}
