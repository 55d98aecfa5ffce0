// A rotation about an axis that is not a unit vector of the parent.
kane::model! {
    model Pendulum {
        parameters { m, l, g }
        coordinates { q }
        speeds { u }
        rate(q) = u;
        frame A = N.rotate(w, q);
        point P = O - l*A.y;
        particle bob { point: P, mass: m }
        force(P) = -m*g*N.y;
        small { states: 1 [q, u] }
    }
}

fn main() {}
