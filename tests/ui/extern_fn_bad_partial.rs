// `d(..)` names an argument the function does not have.
kane::model! {
    model Cart {
        parameters { m, k }
        coordinates { q }
        speeds { u }
        extern fn soft(x) = crate::soft where d(y) = crate::soft_dx;
        rate(q) = u;
        point P = O + q*N.x;
        vel(P) = u*N.x;
        particle cart { point: P, mass: m }
        small { states: 1 [q, u] }
    }
}

fn main() {}
