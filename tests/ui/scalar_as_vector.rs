// A scalar where a vector is needed (an angular velocity).
kane::model! {
    model Pendulum {
        parameters { m, l, g }
        coordinates { q }
        speeds { u }
        frame A = N.rotate(z, q);
        ang_vel(A) = u;
        point P = O - l*A.y;
        particle bob { point: P, mass: m }
        force(P) = -m*g*N.y;
        small { states: 1 [q, u] }
    }
}

fn main() {}
