// A torque on a point.
kane::model! {
    model Pendulum {
        parameters { m, l, g, c }
        coordinates { q }
        speeds { u }
        rate(q) = u;
        frame A = N.rotate(z, q);
        point P = O - l*A.y;
        particle bob { point: P, mass: m }
        force(P) = -m*g*N.y;
        torque(P) = -c*u*N.z;
        small { states: 1 [q, u] }
    }
}

fn main() {}
