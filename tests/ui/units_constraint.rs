// A constraint equating a velocity with a length.
kane::model! {
    model Roller {
        parameters { m: "kg", r: "m" }
        coordinates { x: "m", th: "rad" }
        speeds { u: "m/s", w: "rad/s" }
        rate(x) = u;
        rate(th) = w;
        point P = O + x*N.x;
        particle cart { point: P, mass: m }
        constraint "rolling": u == r;
        independent { w }
        small { states: 1 [x, th, u, w] }
    }
}

fn main() {}
