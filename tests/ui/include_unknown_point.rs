// Attaching a sub-model at a point this model does not declare.
kane::model! {
    model CartBob {
        parameters { m0: "kg" }
        coordinates { x }
        speeds { v }
        rate(x) = v;
        point Cart = O + x*N.x;
        particle cart { point: Cart, mass: m0 }
        include crate::parts::Bob as p { g, l } at N, Crt;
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
