//! A two-axle wagon of one's own: a body on two wheelsets of the `models` crate, with a
//! command line (`cargo run -- critical-speed --hi 60`, `cargo run -- root-locus`).

kane::model! {
    /// A two-axle wagon: a rigid body on two wheelsets, a primary suspension at each
    /// axle, no bogies.
    pub model MyWagon {
        include models::wheelset::WheelsetOnRails as front {
            a, r0, lambda, m, I1, I2, f11, f12, f22, f33, W_A, mu, k_f, delta_f
        };
        include models::wheelset::WheelsetOnRails as rear {
            a, r0, lambda, m, I1, I2, f11, f12, f22, f33, W_A, mu, k_f, delta_f
        };
        parameters {
            /// Lateral primary stiffness, each side of each axle.
            k_y: "N/m",
            /// Lateral primary damping, each side of each axle.
            c_y: "N s/m",
            /// Yaw primary stiffness of each axle.
            k_psi: "N m/rad",
            /// Yaw primary damping of each axle.
            c_psi: "N m s/rad",
            /// Body mass.
            m_b: "kg",
            /// Body yaw moment of inertia.
            I_b: "kg m^2",
            /// Half the wheelbase.
            l: "m",
        }
        time t;
        coordinates { y_b: "m", psi_b: "rad" }
        speeds { v_b: "m/s", w_b: "rad/s" }
        rate(y_b) = v_b;
        rate(psi_b) = w_b;
        frame B = N.rotate(z, psi_b);
        point G_b = O + V*t*N.x + y_b*N.y;
        point S_front on B = G_b + l*B.x;
        point S_rear on B = G_b - l*B.x;
        body car { frame: B, center: G_b, mass: m_b, inertia: principal(B, 0, 0, I_b) }
        let lat_front = 2*k_y*(front_y - y_b - l*psi_b) + 2*c_y*(front_u5 - v_b - l*w_b);
        let lat_rear = 2*k_y*(rear_y - y_b + l*psi_b) + 2*c_y*(rear_u5 - v_b + l*w_b);
        force(front_G) = -lat_front*N.y;
        force(S_front) = lat_front*N.y;
        force(rear_G) = -lat_rear*N.y;
        force(S_rear) = lat_rear*N.y;
        let yaw_front = k_psi*(front_psi - psi_b) + c_psi*(front_u3 - w_b);
        let yaw_rear = k_psi*(rear_psi - psi_b) + c_psi*(rear_u3 - w_b);
        torque(front_D) = -yaw_front*N.z;
        torque(rear_D) = -yaw_rear*N.z;
        torque(B) = (yaw_front + yaw_rear)*N.z;
        independent { v_b, w_b }
        small { states: 1 [y_b, psi_b, v_b, w_b] }
    }
}

impl MyWagon {
    /// A loaded wagon on the paper's wheelsets.
    pub fn loaded() -> Self {
        models::with_wheelset!(MyWagon, models::Wheelset::paper(), {
            k_y: 3.0e4,
            c_y: 5.0e3,
            k_psi: 1.5e5,
            c_psi: 2.5e3,
            m_b: 20000.0,
            I_b: 4.8e5,
            l: 2.7,
        })
    }
}

fn main() -> std::process::ExitCode {
    kane::cli::run(MyWagon::loaded())
}
