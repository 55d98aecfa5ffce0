//! A fixed, platform-independent 128-bit hash for structural identity of expressions.
//!
//! `std`'s hashers are seeded per process or may change between releases; expression
//! order and identity must be the same on every run and machine, so this module owns
//! its own small mixing function.

/// Incremental structural hasher with two independent 64-bit lanes.
#[derive(Clone, Copy)]
pub(crate) struct StructHasher {
    a: u64,
    b: u64,
}

const K1: u64 = 0x9E37_79B9_7F4A_7C15;
const K2: u64 = 0xC2B2_AE3D_27D4_EB4F;

fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl StructHasher {
    /// A hasher started from a tag that distinguishes node kinds.
    pub(crate) fn new(tag: u64) -> Self {
        StructHasher {
            a: mix(tag ^ K1),
            b: mix(tag.wrapping_add(K2)),
        }
    }

    /// Feed one word.
    pub(crate) fn word(&mut self, w: u64) {
        self.a = mix(self.a.rotate_left(23) ^ w.wrapping_mul(K1));
        self.b = mix(self.b.rotate_left(41).wrapping_add(w ^ K2));
    }

    /// Feed a 128-bit value (a child's hash).
    pub(crate) fn word128(&mut self, w: u128) {
        self.word(w as u64);
        self.word((w >> 64) as u64);
    }

    /// Feed bytes.
    pub(crate) fn bytes(&mut self, bytes: &[u8]) {
        self.word(bytes.len() as u64);
        for chunk in bytes.chunks(8) {
            let mut buf = [0u8; 8];
            buf[..chunk.len()].copy_from_slice(chunk);
            self.word(u64::from_le_bytes(buf));
        }
    }

    /// The final 128-bit value.
    pub(crate) fn finish128(&self) -> u128 {
        ((mix(self.a ^ self.b.rotate_left(17)) as u128) << 64) | mix(self.b ^ K1) as u128
    }
}
