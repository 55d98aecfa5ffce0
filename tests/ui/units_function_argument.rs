// The sine of a length.
kane::model! {
    model Pendulum {
        parameters { m: "kg", l: "m", g: "m/s^2" }
        coordinates { q: "rad" }
        speeds { u: "rad/s" }
        rate(q) = u;
        frame A = N.rotate(z, q);
        point P = O - l*A.y;
        particle bob { point: P, mass: m }
        force(P) = -m*g*sin(l)*N.y;
        small { states: 1 [q, u] }
    }
}

fn main() {}
