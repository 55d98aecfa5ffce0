// A prefixed name of the sub-model that this model already declares.
kane::model! {
    model SprungBob {
        parameters { k: "N m/rad", left_m: "kg" }
        include crate::parts::Bob as left { g, l };
        torque(left_A) = -k*left_q*N.z;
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
