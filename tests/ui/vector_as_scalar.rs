// A vector where a scalar is needed (the mass).
kane::model! {
    model Pendulum {
        parameters { m, l, g }
        coordinates { q }
        speeds { u }
        rate(q) = u;
        frame A = N.rotate(z, q);
        point P = O - l*A.y;
        particle bob { point: P, mass: m*A.y }
        force(P) = -m*g*N.y;
        small { states: 1 [q, u] }
    }
}

fn main() {}
