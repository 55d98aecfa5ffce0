// A constraint force without `along`.
kane::model! {
    model Pendulum {
        parameters { m, l, g }
        coordinates { q }
        speeds { u }
        rate(q) = u;
        frame A = N.rotate(z, q);
        point P = O - l*A.y;
        particle bob { point: P, mass: m }
        force(P) = -m*g*N.y;
        constraint_force T: A.y at P;
        small { states: 1 [q, u] }
    }
}

fn main() {}
