// Quadratic drag |u| u: abs has a kink at u = 0, the operating point, so the term has
// no linearisation there; `nonlinear_only(..)` would keep it out of the linear equations.
kane::model! {
    model Drag {
        parameters { m, c }
        coordinates { q }
        speeds { u }
        rate(q) = u;
        point P = O + q*N.x;
        vel(P) = u*N.x;
        particle cart { point: P, mass: m }
        force(P) = -c*abs(u)*u*N.x;
        small { states: 1 [q, u] }
    }
}

fn main() {}
