// A fragment's statements use names of the including model: here the point `P` is
// declared after the include that uses it.
kane::model! {
    /// A push at the including model's point `P`.
    pub fragment Push {
        force(P) = F*N.x;
    }
}

kane::model! {
    model Cart {
        parameters { m, F }
        coordinates { q }
        speeds { u }
        rate(q) = u;
        include crate::Push;
        point P = O + q*N.x;
        vel(P) = u*N.x;
        particle cart { point: P, mass: m }
        small { states: 1 [q, u] }
    }
}

fn main() {}
