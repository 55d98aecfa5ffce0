// A symbol in an expression that is not declared (a typo for `g`).
kane::model! {
    model Pendulum {
        parameters { m, l, g }
        coordinates { q }
        speeds { u }
        rate(q) = u;
        frame A = N.rotate(z, q);
        point P = O - l*A.y;
        particle bob { point: P, mass: m }
        force(P) = -m*gg*N.y;
        small { states: 1 [q, u] }
    }
}

fn main() {}
