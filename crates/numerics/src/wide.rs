//! The processor's vector width, chosen at run time: a few hot loops (the tangent product
//! by diagonals, Dormand–Prince's stage combinations) run in a copy compiled for 256-bit
//! vectors (AVX2) where the processor has them. Each copy performs the same additions and
//! multiplications in the same order (the compiler fuses no multiply–add and reorders no
//! sum), so the results are the same bits on every machine.

/// Which copy of a hot loop runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Wide {
    /// Compiled for AVX2 (256-bit vectors: four doubles).
    Avx2,
    /// The portable build (on x86-64, SSE2: two doubles).
    Portable,
}

impl Wide {
    /// What this processor has (the check is cached by the standard library).
    #[inline]
    pub(crate) fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            return Self::Avx2;
        }
        Self::Portable
    }
}
