//! The errata of Tu (2020) eqs. (86)-(93) that the engine found, as data: the term,
//! both forms, why the generated one is right, and the switch that applies it to the
//! transcribed eq. (93), so that its effect on the critical speed is computed, not
//! quoted.

use crate::{CorrectedEq93, Wheelset};

/// One difference between the printed and the generated equations.
#[derive(Clone, Copy, Debug)]
pub struct Erratum {
    /// The term.
    pub term: &'static str,
    /// As printed.
    pub printed: &'static str,
    /// As generated.
    pub generated: &'static str,
    /// Which side is right, and the independent check.
    pub reason: &'static str,
    /// Applies the correction to a transcription of eq. (93).
    pub apply: fn(&mut CorrectedEq93),
}

/// The errata, in the README's order. `models/tests/wheelset.rs` checks that applying
/// all of them turns the printed eq. (93) into the generated matrices.
pub const ERRATA: [Erratum; 2] = [
    Erratum {
        term: "yaw stiffness K[psi][psi]",
        printed: "2 f12 + k_psi",
        generated: "2 f12 + k_psi - a lambda W_A",
        reason: "a yawed coned wheelset on knife-edge rails drops its centre by \
                 (a lambda - r0 lambda^2) psi^2/2 (numerical contact computation in \
                 models/tests/errata.rs), so the axle load gives M_g = a lambda W_A psi \
                 (normal forces by auxiliary speeds); the paper's (103) M_g = 0 uses \
                 u6 = phi u5, which has no yaw part",
        apply: |c| c.yaw_gravity = true,
    },
    Erratum {
        term: "lateral creep damping C[y][y]",
        printed: "2 f11 (1 + lambda r0/a)/V + 2 c_y",
        generated: "2 f11 (1 + 2 lambda r0/a)/V + 2 c_y",
        reason: "the paper's own (76) with (64)-(65) gives -2 f11 (1 + lambda r0/a)^2 u5/V, \
                 whose first-order part has 2 lambda r0/a; the print kept one factor",
        apply: |c| c.lateral_creep_damping = true,
    },
];

/// The printed eq. (93) at `p` with the errata `which` (indices into [`ERRATA`])
/// applied.
pub fn corrected(p: Wheelset, which: &[usize]) -> CorrectedEq93 {
    let mut c = CorrectedEq93 {
        params: p,
        yaw_gravity: false,
        lateral_creep_damping: false,
    };
    for &i in which {
        if let Some(e) = ERRATA.get(i) {
            (e.apply)(&mut c);
        }
    }
    c
}
