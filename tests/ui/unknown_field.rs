// A body field that does not exist (`centre` for `center`).
kane::model! {
    model Pendulum {
        parameters { m, l, g, I }
        coordinates { q }
        speeds { u }
        rate(q) = u;
        frame A = N.rotate(z, q);
        point G = O - l*A.y;
        body rod { frame: A, centre: G, mass: m, inertia: principal(A, I, I, I) }
        force(G) = -m*g*N.y;
        small { states: 1 [q, u] }
    }
}

fn main() {}
