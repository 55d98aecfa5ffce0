// Two independent mistakes are both reported, in one compile; the uses of the frame
// `A` and the point `P`, whose declarations failed with the first, are not.
kane::model! {
    model Pendulum {
        parameters { m, l, g }
        coordinates { q }
        speeds { u }
        rate(q) = u;
        frame A = M.rotate(z, q);
        point P = O - l*A.y;
        particle bob { point: P, mass: m }
        force(O) = -m*gg*N.y;
        small { states: 1 [q, u] }
    }
}

fn main() {}
