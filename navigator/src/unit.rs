//! Length control without square roots.

use crate::{Scalar, Vec3};

/// One Newton step of `v / |v|`: `v · (3 − |v|²) / 2`.
///
/// For `|v|² = q` the result has squared length `q (3 − q)² / 4`, which is at most 1 for every
/// `q ≥ 0` (equal only at `q = 1`), and it takes a length error `ε` to about `1.5 ε²`. So it
/// both enforces `|result| ≤ 1` (to rounding) and repairs the length error of an approximate
/// `sqrt` backend (micromath's is a few percent). Inputs with `q ≥ 3` (never produced by the
/// navigator) give the zero vector rather than a reversed one.
#[inline]
pub(crate) fn toward_unit<S: Scalar>(v: Vec3<S>) -> Vec3<S> {
    let k = S::from_f32(1.5) - S::from_f32(0.5) * v.norm_sq();
    v.scale(k.max(S::ZERO))
}

/// At most unit length for every input: [`toward_unit`]`(v)` when `|v|² > 1 + 1e-6` or the
/// `sqrt` backend is approximate (then it also repairs short vectors), else `v` itself (always,
/// with `libm`, whose unit vectors are exact to a few ulps: their bits are left untouched).
/// `|result| ≤ 1 + 5e-7`.
#[inline]
pub(crate) fn at_most_unit<S: Scalar>(v: Vec3<S>) -> Vec3<S> {
    if APPROXIMATE_SQRT || v.norm_sq() > S::from_f32(1.0 + 1e-6) {
        toward_unit(v)
    } else {
        v
    }
}

/// `true` when `f32` square roots are approximate (`micromath` without `libm`); `libm`'s are
/// correctly rounded, so normalised vectors need no repair.
const APPROXIMATE_SQRT: bool = !cfg!(feature = "libm");

/// [`toward_unit`] where the `sqrt` backend is approximate; `v` unchanged otherwise.
#[inline]
pub(crate) fn repair<S: Scalar>(v: Vec3<S>) -> Vec3<S> {
    if APPROXIMATE_SQRT { toward_unit(v) } else { v }
}

/// `1/√q` for `q > 0`, never above the exact value where the `sqrt` backend is approximate: one
/// Newton step `y·(3 − q·y²)/2` takes a relative error `ε` to `−ε²(3 + ε)/2 ≤ 0`. With `libm`
/// (correctly rounded root) and in fixed point (error below 2⁻²⁰) the root is used as it is.
#[inline]
pub(crate) fn recip_sqrt_at_most<S: Scalar>(q: S) -> S {
    let y = q.recip_sqrt();
    if APPROXIMATE_SQRT {
        y * (S::from_f32(1.5) - S::from_f32(0.5) * q * y * y)
    } else {
        y
    }
}
