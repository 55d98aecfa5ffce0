//! The Whipple bicycle of the benchmark of Meijaard, Papadopoulos, Ruina and Schwab
//! (2007), "Linearized dynamics equations for the balance and steer of a bicycle: a
//! benchmark and review", declared with `kane::model!`.
//!
//! Four rigid bodies: the rear wheel R, the rear frame B (with the rider), the front
//! frame H (fork and handlebar) and the front wheel F, on knife-edge wheels that roll
//! without slipping on level ground. The axes are the benchmark's: x forward, y to
//! the right, z down; roll is positive leaning right, steer positive steering right.
//!
//! Coordinates (Moore 2012's convention): the rear contact point `q1, q2`, yaw `q3`,
//! roll `q4`, pitch of the rear frame `q5` (measured absolutely: it is `lam`, the
//! steer axis tilt, when upright, so the model linearises about `operating { q5 = lam
//! }`), rear wheel rotation `q6`, steer `q7`, front wheel rotation `q8`; every speed
//! is a coordinate rate. Constraints: no slip of the rear and front contact points (two
//! each), the front contact on the ground (holonomic: pitch follows roll and steer),
//! and a steady rear wheel rate `u6 = -V/rR` (forward speed `V`). The independent
//! speeds are the roll and steer rates.
//!
//! The geometry and the mass centres are given by the benchmark's parameters (its
//! Table 1, [`Bicycle::benchmark`]); the inertias of the frames are given in frames
//! fixed in them that are aligned with the benchmark's global axes when the bicycle
//! is upright (`C0`, `E0`), so the benchmark's tensors enter as printed.
//!
//! The linear equations are the benchmark's `M q'' + V C1 q' + (g K0 + V^2 K2) q = 0`
//! with `q = [q4, q7]` (roll, steer); `models/tests/bicycle.rs` checks them, the
//! eigenvalues of its Table 2 and the weave and capsize speeds.

kane::model! {
    /// The Whipple bicycle of the Meijaard et al. (2007) benchmark.
    pub model Bicycle {
        parameters {
            /// Wheelbase.
            w: "m",
            /// Trail.
            c: "m",
            /// Steer axis tilt (pi/2 minus the head angle).
            lam: "rad",
            /// Gravity.
            g: "m/s^2",
            /// Rear wheel radius.
            rR: "m",
            /// Rear wheel mass.
            mR: "kg",
            /// Rear wheel moment of inertia about a diameter.
            IRxx: "kg m^2",
            /// Rear wheel moment of inertia about its axle.
            IRyy: "kg m^2",
            /// Rear frame mass centre, forward of the rear contact.
            xB: "m",
            /// Rear frame mass centre, below the rear contact (negative: above).
            zB: "m",
            /// Rear frame mass.
            mB: "kg",
            /// Rear frame inertia, xx.
            IBxx: "kg m^2",
            /// Rear frame inertia, yy.
            IByy: "kg m^2",
            /// Rear frame inertia, zz.
            IBzz: "kg m^2",
            /// Rear frame inertia, xz (the tensor's entry).
            IBxz: "kg m^2",
            /// Front frame mass centre, forward of the rear contact.
            xH: "m",
            /// Front frame mass centre, below the rear contact.
            zH: "m",
            /// Front frame mass.
            mH: "kg",
            /// Front frame inertia, xx.
            IHxx: "kg m^2",
            /// Front frame inertia, yy.
            IHyy: "kg m^2",
            /// Front frame inertia, zz.
            IHzz: "kg m^2",
            /// Front frame inertia, xz (the tensor's entry).
            IHxz: "kg m^2",
            /// Front wheel radius.
            rF: "m",
            /// Front wheel mass.
            mF: "kg",
            /// Front wheel moment of inertia about a diameter.
            IFxx: "kg m^2",
            /// Front wheel moment of inertia about its axle.
            IFyy: "kg m^2",
        }
        /// Forward speed.
        speed V: "m/s";
        coordinates { q1: "m", q2: "m", q3: "rad", q4: "rad", q5: "rad", q6: "rad", q7: "rad", q8: "rad" }
        speeds { u1: "m/s", u2: "m/s", u3: "rad/s", u4: "rad/s", u5: "rad/s", u6: "rad/s", u7: "rad/s", u8: "rad/s" }
        rate(q1) = u1;
        rate(q2) = u2;
        rate(q3) = u3;
        rate(q4) = u4;
        rate(q5) = u5;
        rate(q6) = u6;
        rate(q7) = u7;
        rate(q8) = u8;
        // Yaw, roll, pitch of the rear frame; the wheels and the steer.
        frame A = N.rotate(z, q3);
        frame B = A.rotate(x, q4);
        frame C = B.rotate(y, q5);
        frame D = C.rotate(y, q6);
        frame E = C.rotate(z, q7);
        frame F = E.rotate(y, q8);
        // Frames fixed in the rear and front frames, aligned with the benchmark's axes
        // when upright (C is pitched by lam there).
        frame C0 = C.rotate(y, -lam);
        frame E0 = E.rotate(y, -lam);
        // The geometry of Moore (2012) from the benchmark's: the rear wheel centre's
        // offset from the steer axis, the offset along it, the fork offset.
        let d1 = cos(lam)*(c + w - rR*tan(lam));
        let d3 = -cos(lam)*(c - rF*tan(lam));
        let d2 = (rR + d1*sin(lam) - rF + d3*sin(lam))/cos(lam);
        point DO = O + q1*N.x + q2*N.y - rR*B.z;
        point DN on D = DO + rR*B.z;
        point CO = DO + xB*C0.x + (zB + rR)*C0.z;
        point CE = DO + d1*C.x;
        point FO = CE + d2*C.z + d3*E.x;
        point EO = CE + (xH - d1*cos(lam))*E0.x + (zH + rR + d1*sin(lam))*E0.z;
        // The front wheel's point in contact: from its centre towards the ground, in the
        // wheel's plane.
        let down = cross(cross(E.y, A.z), E.y);
        point FN on F = FO + rF*down/mag(down);
        constraint "rear no slip, forward": dot(vel(DN), A.x) == 0;
        constraint "rear no slip, sideways": dot(vel(DN), A.y) == 0;
        constraint "front no slip, forward": dot(vel(FN), A.x) == 0;
        constraint "front no slip, sideways": dot(vel(FN), A.y) == 0;
        holonomic "front wheel on the ground": dot(FN - DN, A.z) == 0;
        constraint "steady forward speed": u6 == -V/rR;
        independent { u4, u7 }
        body rear_wheel { frame: D, center: DO, mass: mR, inertia: principal(C, IRxx, IRyy, IRxx) }
        body rear_frame { frame: C, center: CO, mass: mB, inertia: inertia(C0, IBxx, IByy, IBzz, 0, 0, IBxz) }
        body front_frame { frame: E, center: EO, mass: mH, inertia: inertia(E0, IHxx, IHyy, IHzz, 0, 0, IHxz) }
        body front_wheel { frame: F, center: FO, mass: mF, inertia: principal(E, IFxx, IFyy, IFxx) }
        force(DO) = mR*g*N.z;
        force(CO) = mB*g*N.z;
        force(EO) = mH*g*N.z;
        force(FO) = mF*g*N.z;
        small { states: 1 [q3, q4, q5, q7, u4, u7] }
        operating { q5 = lam }
    }
}

impl Bicycle {
    /// The benchmark's parameters (its Table 1, exact).
    pub fn benchmark() -> Self {
        Bicycle {
            w: 1.02,
            c: 0.08,
            lam: std::f64::consts::PI / 10.0,
            g: 9.81,
            rR: 0.3,
            mR: 2.0,
            IRxx: 0.0603,
            IRyy: 0.12,
            xB: 0.3,
            zB: -0.9,
            mB: 85.0,
            IBxx: 9.2,
            IByy: 11.0,
            IBzz: 2.8,
            IBxz: 2.4,
            xH: 0.9,
            zH: -0.7,
            mH: 4.0,
            IHxx: 0.05892,
            IHyy: 0.06,
            IHzz: 0.00708,
            IHxz: -0.00756,
            rF: 0.35,
            mF: 3.0,
            IFxx: 0.1405,
            IFyy: 0.28,
        }
    }
}
