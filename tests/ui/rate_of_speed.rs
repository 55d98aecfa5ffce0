// `rate(..)` of a speed.
kane::model! {
    model Pendulum {
        parameters { m, l, g }
        coordinates { q }
        speeds { u }
        rate(u) = q;
        frame A = N.rotate(z, q);
        point P = O - l*A.y;
        particle bob { point: P, mass: m }
        force(P) = -m*g*N.y;
        small { states: 1 [q, u] }
    }
}

fn main() {}
