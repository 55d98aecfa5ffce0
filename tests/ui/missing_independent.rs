// A constraint without saying which speeds stay independent.
kane::model! {
    model Slider {
        parameters { m, k }
        coordinates { x, y }
        speeds { u1, u2 }
        rate(x) = u1;
        rate(y) = u2;
        point P = O + x*N.x + y*N.y;
        particle p { point: P, mass: m }
        force(P) = -k*x*N.x - k*y*N.y;
        constraint "a": u1 == u2;
        small { states: 1 [x, y, u1, u2] }
    }
}

fn main() {}
