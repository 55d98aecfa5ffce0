// A frame named like a parameter.
kane::model! {
    model Pendulum {
        parameters { m, l, g }
        coordinates { q }
        speeds { u }
        rate(q) = u;
        frame m = N.rotate(z, q);
        point P = O - l*m.y;
        particle bob { point: P, mass: m }
        force(P) = -m*g*N.y;
        small { states: 1 [q, u] }
    }
}

fn main() {}
