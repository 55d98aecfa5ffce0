// `second_order` asked for, but the lateral position `y` is driven by the heading
// (`y' = V*psi`) and stays in the state without a speed of its own.
kane::model! {
    model Towed {
        parameters { I, k, c }
        speed V;
        coordinates { psi, y }
        speeds { u }
        rate(psi) = u;
        rate(y) = V*psi;
        frame A = N.rotate(z, psi);
        body trailer { frame: A, center: O, mass: 1, inertia: principal(A, I, I, I) }
        torque(A) = -(k*y + c*psi)*N.z;
        small { states: 1 [psi, y, u] }
        emit { second_order }
    }
}

fn main() {}
