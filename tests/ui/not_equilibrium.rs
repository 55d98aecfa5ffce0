// A constant horizontal force: the hanging position is not an equilibrium.
kane::model! {
    model Pendulum {
        parameters { m, l, g, F }
        coordinates { q }
        speeds { u }
        rate(q) = u;
        frame A = N.rotate(z, q);
        point P = O - l*A.y;
        particle bob { point: P, mass: m }
        force(P) = -m*g*N.y + F*N.x;
        small { states: 1 [q, u] }
    }
}

fn main() {}
