// `^` used as a power.
kane::model! {
    model Pendulum {
        parameters { m, l, g }
        coordinates { q }
        speeds { u }
        rate(q) = u;
        frame A = N.rotate(z, q);
        point G = O - l*A.y;
        body rod { frame: A, center: G, mass: m, inertia: principal(A, m*l^2/12, 0, m*l^2/12) }
        force(G) = -m*g*N.y;
        small { states: 1 [q, u] }
    }
}

fn main() {}
