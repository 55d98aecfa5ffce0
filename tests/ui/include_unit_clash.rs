// A shared parameter whose unit differs between this model and the sub-model.
kane::model! {
    model SprungBob {
        parameters { k: "N m/rad", m: "N" }
        include crate::parts::Bob as p { m, l, g };
        torque(p_A) = -k*p_q*N.z;
    }
}

mod parts {
    kane::model! {
        pub model Bob {
            parameters { m: "kg", l: "m", g: "m/s^2" }
            coordinates { q }
            speeds { u }
            rate(q) = u;
            frame A = N.rotate(z, q);
            point P = O - l*A.y;
            particle bob { point: P, mass: m }
            force(P) = -m*g*N.y;
            small { states: 1 [q, u] }
        }
    }
}

fn main() {}
