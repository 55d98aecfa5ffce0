// Two sub-models included without a prefix both declare a mass `m`: they would
// silently become one parameter.
kane::model! {
    model Assembly {
        include crate::parts::Bob;
        include crate::parts::Cart;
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

    kane::model! {
        pub model Cart {
            parameters { m: "kg", k: "N/m" }
            coordinates { x }
            speeds { v }
            rate(x) = v;
            point C = O + x*N.x;
            particle cart { point: C, mass: m }
            force(C) = -k*x*N.x;
            small { states: 1 [x, v] }
        }
    }
}

fn main() {}
