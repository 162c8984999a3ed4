//! The vector unit picked at run time: a function compiled twice, for every x86-64 and with
//! AVX2 enabled (wider registers and three-operand instructions), the same operations in the
//! same order on both, so that the results agree bit for bit (no fused multiply-add).

/// Calls `$avx2` where the processor has AVX2 (then returning from the caller), else
/// `$generic`, with the same arguments; `$avx2` is `$generic` under
/// `#[target_feature(enable = "avx2")]`.
macro_rules! dispatch {
    ($generic:ident, $avx2:ident, $($arg:expr),*) => {{
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("avx2") {
                // SAFETY: the processor supports AVX2, checked just above.
                return unsafe { $avx2($($arg),*) };
            }
        }
        $generic($($arg),*)
    }};
}

pub(crate) use dispatch;
