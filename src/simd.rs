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

/// Defines `fn NAME(variant: Variant, ARGS) -> RET`, which runs the
/// `#[inline(always)]` function `BODY` on `ARGS` as compiled for `variant`:
/// portable, or with AVX2 (and AVX-512) enabled, the one match over the
/// variants that every hot kernel uses. The generic parameters are given
/// twice, declared and as passed on:
///
/// ```text
/// variants! {
///     fn advance_band[K: FaceKernel<f64>, const BLEND: bool][K, BLEND](kernel: &K, ...) -> FaceStats
///         = advance_band_body
/// }
/// ```
///
/// The caller passes a variant that [`Variant::detect`] gave on this CPU (or
/// one of [`Variant::available`]), which is what makes the calls sound.
macro_rules! variants {
    (
        $(#[$attr:meta])*
        fn $name:ident[$($declared:tt)*][$($passed:tt)*]($($arg:ident: $ty:ty),* $(,)?) -> $ret:ty
            = $body:ident
    ) => {
        $(#[$attr])*
        #[allow(clippy::too_many_arguments)]
        fn $name<$($declared)*>(variant: $crate::simd::Variant, $($arg: $ty),*) -> $ret {
            /// # Safety
            /// The CPU must support AVX-512F, AVX2 and FMA.
            #[cfg(target_arch = "x86_64")]
            #[target_feature(enable = "avx512f,avx2,fma")]
            #[allow(clippy::too_many_arguments)]
            unsafe fn avx512<$($declared)*>($($arg: $ty),*) -> $ret {
                $body::<$($passed)*>($($arg),*)
            }
            /// # Safety
            /// The CPU must support AVX2 and FMA.
            #[cfg(target_arch = "x86_64")]
            #[target_feature(enable = "avx2,fma")]
            #[allow(clippy::too_many_arguments)]
            unsafe fn avx2<$($declared)*>($($arg: $ty),*) -> $ret {
                $body::<$($passed)*>($($arg),*)
            }
            match variant {
                $crate::simd::Variant::Portable => $body::<$($passed)*>($($arg),*),
                // SAFETY: the variant was detected on this CPU (or forced by a test that checked it).
                #[cfg(target_arch = "x86_64")]
                $crate::simd::Variant::Avx2 => unsafe { avx2::<$($passed)*>($($arg),*) },
                // SAFETY: as above.
                #[cfg(target_arch = "x86_64")]
                $crate::simd::Variant::Avx512 => unsafe { avx512::<$($passed)*>($($arg),*) },
            }
        }
    };
}

pub(crate) use variants;
