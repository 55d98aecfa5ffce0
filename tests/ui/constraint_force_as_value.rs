// A constraint force's magnitude used in an expression.
kane::model! {
    model Pendulum {
        parameters { m, l, g }
        coordinates { q }
        speeds { u }
        rate(q) = u;
        frame A = N.rotate(z, q);
        point P = O - l*A.y;
        particle bob { point: P, mass: m }
        constraint_force T: along A.y at P;
        force(P) = -m*g*N.y + T*A.x;
        small { states: 1 [q, u] }
    }
}

fn main() {}
