//! A two-axle wagon: two Tu (2020) wheelsets on their rails under one rigid body
//! that moves laterally and yaws, each wheelset held by a primary suspension (lateral
//! and yaw springs and dampers) to the body. It is the bogie frame of
//! [`BogieFrame`](crate::bogie::BogieFrame) with a wagon's body in place of the frame
//! (included, not copied), and no secondary suspension.
//!
//! With a heavy body on soft primary springs it has a window of instability at
//! walking pace, well below its hunting speed: the case that a sampled search of the
//! critical speed steps over (see [`Wagon::freight`] and `models/tests/wagon.rs`).

kane::model! {
    /// A two-axle wagon: [`BogieFrame`](crate::bogie::BogieFrame) whose "frame" is the
    /// wagon body (mass `m_f`, yaw inertia `I_f`, axles at `+-l`).
    pub model Wagon {
        include crate::bogie::BogieFrame;
    }
}

impl Wagon {
    /// A loaded two-axle wagon on the paper's wheelsets: body 20 t, yaw inertia
    /// 4.8e5 kg m^2, axles 2.7 m either side of the centre, soft primary springs
    /// (lateral 3e4 N/m and 5e3 N s/m per side, yaw 1.5e5 N m/rad and 2.5e3 N m s/rad).
    /// It is unstable between about 3.6 and 4.5 m/s, stable again up to its hunting
    /// speed of about 32.9 m/s.
    pub fn freight() -> Self {
        let w = crate::Wheelset::paper();
        crate::with_wheelset!(Wagon, w, {
            k_y: 3.0e4,
            c_y: 5.0e3,
            k_psi: 1.5e5,
            c_psi: 2.5e3,
            m_f: 20000.0,
            I_f: 4.8e5,
            l: 2.7,
        })
    }
}
