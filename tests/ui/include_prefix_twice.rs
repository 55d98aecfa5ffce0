// The same prefix for two includes: the second copy's names would be the first's.
kane::model! {
    model TwoBobs {
        include crate::parts::Bob as left { g, l };
        include crate::parts::Bob as left { g, l };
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
