//! Construction-time trigonometry through the selected math backend. The step itself never
//! calls these: angles become precomputed rotations (cosine, sine pairs).

/// `(cos a, sin a)`.
#[cfg(feature = "libm")]
pub(crate) fn cos_sin(a: f32) -> (f32, f32) {
    (libm::cosf(a), libm::sinf(a))
}

/// `(cos a, sin a)`; trait paths so that a linked `std` cannot substitute its own functions.
#[cfg(all(feature = "micromath", not(feature = "libm")))]
pub(crate) fn cos_sin(a: f32) -> (f32, f32) {
    (micromath::F32Ext::cos(a), micromath::F32Ext::sin(a))
}
