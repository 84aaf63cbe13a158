//! Which compiled variant of a hot kernel to run: portable, AVX2 or AVX-512,
//! detected once per call from the CPU. The variants are the same code
//! compiled with wider vector units and no `mul_add`, so they give bitwise the
//! same results (each kernel tests this).

/// A compiled variant of a kernel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variant {
    Portable,
    #[cfg(target_arch = "x86_64")]
    Avx2,
    #[cfg(target_arch = "x86_64")]
    Avx512,
}

impl Variant {
    /// The widest variant this CPU runs (the feature test is cached by std).
    #[inline]
    pub fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            use std::arch::is_x86_feature_detected as has;
            if has!("avx512f") && has!("avx2") && has!("fma") {
                return Variant::Avx512;
            }
            if has!("avx2") && has!("fma") {
                return Variant::Avx2;
            }
        }
        Variant::Portable
    }

    /// Every variant this CPU can run, for the tests that compare them.
    pub fn available() -> Vec<Self> {
        let mut v = vec![Variant::Portable];
        #[cfg(target_arch = "x86_64")]
        {
            use std::arch::is_x86_feature_detected as has;
            if has!("avx2") && has!("fma") {
                v.push(Variant::Avx2);
            }
            if has!("avx512f") && has!("avx2") && has!("fma") {
                v.push(Variant::Avx512);
            }
        }
        v
    }
}
