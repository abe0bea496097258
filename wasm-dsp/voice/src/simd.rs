//! Four-lane f32 vectors for the hot loops (resampler, front end, network).
//!
//! One portable type with three back ends chosen at compile time: wasm `simd128` (the worklet
//! module), x86-64 SSE (baseline on every x86-64 CPU: the native trainer and `voice-bench`), and a
//! plain `[f32; 4]` elsewhere. The kernels are written once against this type, so the wasm build
//! and the native build run the same lane-structured code: the same operations in the same order,
//! hence bit-identical results (no fused multiply-add on any back end) and a fair speed
//! comparison. The crate is built at opt-level "s", where LLVM does not auto-vectorise, so the
//! lanes have to be explicit.

#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
use core::arch::wasm32::*;
#[cfg(target_arch = "x86_64")]
use core::arch::x86_64::*;

/// Four f32 lanes.
#[derive(Clone, Copy)]
pub struct F32x4(
    #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))] v128,
    #[cfg(target_arch = "x86_64")] __m128,
    #[cfg(not(any(
        all(target_arch = "wasm32", target_feature = "simd128"),
        target_arch = "x86_64"
    )))]
    [f32; 4],
);

#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
impl F32x4 {
    /// All lanes `x`.
    #[inline(always)]
    pub fn splat(x: f32) -> Self {
        F32x4(f32x4_splat(x))
    }
    /// Lanes `s[i..i + 4]` (panics if out of range).
    #[inline(always)]
    pub fn load(s: &[f32], i: usize) -> Self {
        let c = &s[i..i + 4];
        // SAFETY: `c` holds 4 floats; v128_load has no alignment requirement.
        F32x4(unsafe { v128_load(c.as_ptr() as *const v128) })
    }
    /// Lanes `s[i..i + 4]` without a bounds check, for inner loops whose bounds prove the range.
    ///
    /// # Safety
    /// `i + 4 <= s.len()`.
    #[inline(always)]
    pub unsafe fn load_unchecked(s: &[f32], i: usize) -> Self {
        debug_assert!(i + 4 <= s.len());
        F32x4(v128_load(s.as_ptr().add(i) as *const v128))
    }
    /// Writes the lanes to `s[i..i + 4]` (panics if out of range).
    #[inline(always)]
    pub fn store(self, s: &mut [f32], i: usize) {
        let c = &mut s[i..i + 4];
        // SAFETY: `c` holds 4 floats; v128_store has no alignment requirement.
        unsafe { v128_store(c.as_mut_ptr() as *mut v128, self.0) }
    }
    /// Lane-wise sum.
    #[inline(always)]
    pub fn add(self, o: Self) -> Self {
        F32x4(f32x4_add(self.0, o.0))
    }
    /// Lane-wise difference.
    #[inline(always)]
    pub fn sub(self, o: Self) -> Self {
        F32x4(f32x4_sub(self.0, o.0))
    }
    /// Lane-wise product.
    #[inline(always)]
    pub fn mul(self, o: Self) -> Self {
        F32x4(f32x4_mul(self.0, o.0))
    }
    /// Lanes that are NaN or infinite become 0.
    #[inline(always)]
    pub fn finite_or_zero(self) -> Self {
        let m = f32x4_lt(f32x4_abs(self.0), f32x4_splat(f32::INFINITY));
        F32x4(v128_and(self.0, m))
    }
    /// The lanes as an array.
    #[inline(always)]
    pub fn to_array(self) -> [f32; 4] {
        [
            f32x4_extract_lane::<0>(self.0),
            f32x4_extract_lane::<1>(self.0),
            f32x4_extract_lane::<2>(self.0),
            f32x4_extract_lane::<3>(self.0),
        ]
    }
    /// Lane `p` of the result is `(v[p][0] + v[p][1]) + (v[p][2] + v[p][3])`: four horizontal
    /// sums at once, each in the order of [`F32x4::sum`].
    #[inline(always)]
    pub fn sums4(a: Self, b: Self, c: Self, d: Self) -> Self {
        let t0 = i32x4_shuffle::<0, 4, 1, 5>(a.0, b.0);
        let t1 = i32x4_shuffle::<2, 6, 3, 7>(a.0, b.0);
        let t2 = i32x4_shuffle::<0, 4, 1, 5>(c.0, d.0);
        let t3 = i32x4_shuffle::<2, 6, 3, 7>(c.0, d.0);
        let l0 = i32x4_shuffle::<0, 1, 4, 5>(t0, t2);
        let l1 = i32x4_shuffle::<2, 3, 6, 7>(t0, t2);
        let l2 = i32x4_shuffle::<0, 1, 4, 5>(t1, t3);
        let l3 = i32x4_shuffle::<2, 3, 6, 7>(t1, t3);
        F32x4(f32x4_add(f32x4_add(l0, l1), f32x4_add(l2, l3)))
    }
}

#[cfg(target_arch = "x86_64")]
impl F32x4 {
    /// All lanes `x`.
    #[inline(always)]
    pub fn splat(x: f32) -> Self {
        // SAFETY: SSE is part of the x86-64 baseline.
        F32x4(unsafe { _mm_set1_ps(x) })
    }
    /// Lanes `s[i..i + 4]` (panics if out of range).
    #[inline(always)]
    pub fn load(s: &[f32], i: usize) -> Self {
        let c = &s[i..i + 4];
        // SAFETY: `c` holds 4 floats; _mm_loadu_ps has no alignment requirement.
        F32x4(unsafe { _mm_loadu_ps(c.as_ptr()) })
    }
    /// Lanes `s[i..i + 4]` without a bounds check, for inner loops whose bounds prove the range.
    ///
    /// # Safety
    /// `i + 4 <= s.len()`.
    #[inline(always)]
    pub unsafe fn load_unchecked(s: &[f32], i: usize) -> Self {
        debug_assert!(i + 4 <= s.len());
        F32x4(_mm_loadu_ps(s.as_ptr().add(i)))
    }
    /// Writes the lanes to `s[i..i + 4]` (panics if out of range).
    #[inline(always)]
    pub fn store(self, s: &mut [f32], i: usize) {
        let c = &mut s[i..i + 4];
        // SAFETY: `c` holds 4 floats; _mm_storeu_ps has no alignment requirement.
        unsafe { _mm_storeu_ps(c.as_mut_ptr(), self.0) }
    }
    /// Lane-wise sum.
    #[inline(always)]
    pub fn add(self, o: Self) -> Self {
        // SAFETY: SSE baseline.
        F32x4(unsafe { _mm_add_ps(self.0, o.0) })
    }
    /// Lane-wise difference.
    #[inline(always)]
    pub fn sub(self, o: Self) -> Self {
        // SAFETY: SSE baseline.
        F32x4(unsafe { _mm_sub_ps(self.0, o.0) })
    }
    /// Lane-wise product.
    #[inline(always)]
    pub fn mul(self, o: Self) -> Self {
        // SAFETY: SSE baseline.
        F32x4(unsafe { _mm_mul_ps(self.0, o.0) })
    }
    /// Lanes that are NaN or infinite become 0.
    #[inline(always)]
    pub fn finite_or_zero(self) -> Self {
        // SAFETY: SSE baseline.
        unsafe {
            let abs = _mm_andnot_ps(_mm_set1_ps(-0.0), self.0);
            let m = _mm_cmplt_ps(abs, _mm_set1_ps(f32::INFINITY));
            F32x4(_mm_and_ps(self.0, m))
        }
    }
    /// The lanes as an array.
    #[inline(always)]
    pub fn to_array(self) -> [f32; 4] {
        let mut a = [0.0f32; 4];
        // SAFETY: `a` holds 4 floats.
        unsafe { _mm_storeu_ps(a.as_mut_ptr(), self.0) };
        a
    }
    /// Lane `p` of the result is `(v[p][0] + v[p][1]) + (v[p][2] + v[p][3])`: four horizontal
    /// sums at once, each in the order of [`F32x4::sum`].
    #[inline(always)]
    pub fn sums4(a: Self, b: Self, c: Self, d: Self) -> Self {
        // SAFETY: SSE baseline.
        unsafe {
            let t0 = _mm_unpacklo_ps(a.0, b.0); // a0 b0 a1 b1
            let t1 = _mm_unpackhi_ps(a.0, b.0); // a2 b2 a3 b3
            let t2 = _mm_unpacklo_ps(c.0, d.0); // c0 d0 c1 d1
            let t3 = _mm_unpackhi_ps(c.0, d.0); // c2 d2 c3 d3
            let l0 = _mm_movelh_ps(t0, t2); // a0 b0 c0 d0
            let l1 = _mm_movehl_ps(t2, t0); // a1 b1 c1 d1
            let l2 = _mm_movelh_ps(t1, t3); // a2 b2 c2 d2
            let l3 = _mm_movehl_ps(t3, t1); // a3 b3 c3 d3
            F32x4(_mm_add_ps(_mm_add_ps(l0, l1), _mm_add_ps(l2, l3)))
        }
    }
}

#[cfg(not(any(
    all(target_arch = "wasm32", target_feature = "simd128"),
    target_arch = "x86_64"
)))]
impl F32x4 {
    /// All lanes `x`.
    #[inline(always)]
    pub fn splat(x: f32) -> Self {
        F32x4([x; 4])
    }
    /// Lanes `s[i..i + 4]` (panics if out of range).
    #[inline(always)]
    pub fn load(s: &[f32], i: usize) -> Self {
        F32x4([s[i], s[i + 1], s[i + 2], s[i + 3]])
    }
    /// Lanes `s[i..i + 4]` without a bounds check, for inner loops whose bounds prove the range.
    ///
    /// # Safety
    /// `i + 4 <= s.len()`.
    #[inline(always)]
    pub unsafe fn load_unchecked(s: &[f32], i: usize) -> Self {
        debug_assert!(i + 4 <= s.len());
        let p = s.as_ptr().add(i);
        F32x4([*p, *p.add(1), *p.add(2), *p.add(3)])
    }
    /// Writes the lanes to `s[i..i + 4]` (panics if out of range).
    #[inline(always)]
    pub fn store(self, s: &mut [f32], i: usize) {
        s[i..i + 4].copy_from_slice(&self.0);
    }
    /// Lane-wise sum.
    #[inline(always)]
    pub fn add(self, o: Self) -> Self {
        F32x4(core::array::from_fn(|k| self.0[k] + o.0[k]))
    }
    /// Lane-wise difference.
    #[inline(always)]
    pub fn sub(self, o: Self) -> Self {
        F32x4(core::array::from_fn(|k| self.0[k] - o.0[k]))
    }
    /// Lane-wise product.
    #[inline(always)]
    pub fn mul(self, o: Self) -> Self {
        F32x4(core::array::from_fn(|k| self.0[k] * o.0[k]))
    }
    /// Lanes that are NaN or infinite become 0.
    #[inline(always)]
    pub fn finite_or_zero(self) -> Self {
        F32x4(self.0.map(|x| if x.is_finite() { x } else { 0.0 }))
    }
    /// The lanes as an array.
    #[inline(always)]
    pub fn to_array(self) -> [f32; 4] {
        self.0
    }
    /// Lane `p` of the result is `(v[p][0] + v[p][1]) + (v[p][2] + v[p][3])`.
    #[inline(always)]
    pub fn sums4(a: Self, b: Self, c: Self, d: Self) -> Self {
        F32x4([a.sum(), b.sum(), c.sum(), d.sum()])
    }
}

impl F32x4 {
    /// All lanes zero.
    #[inline(always)]
    pub fn zero() -> Self {
        Self::splat(0.0)
    }
    /// `self + a * b`, lane-wise (a separate multiply and add, never fused).
    #[inline(always)]
    pub fn mul_add(self, a: Self, b: Self) -> Self {
        self.add(a.mul(b))
    }
    /// Horizontal sum in a fixed order: `(l0 + l1) + (l2 + l3)`.
    #[inline(always)]
    pub fn sum(self) -> f32 {
        let l = self.to_array();
        (l[0] + l[1]) + (l[2] + l[3])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lanes_and_sums() {
        let a = F32x4::load(&[1.0, 2.0, 3.0, 4.0, 5.0], 1);
        assert_eq!(a.to_array(), [2.0, 3.0, 4.0, 5.0]);
        let b = F32x4::splat(0.5);
        assert_eq!(a.mul_add(a, b).to_array(), [3.0, 4.5, 6.0, 7.5]);
        assert_eq!(a.sub(b).to_array(), [1.5, 2.5, 3.5, 4.5]);
        assert_eq!(a.sum(), 14.0);
        let v = |x: f32| F32x4::load(&[x, 10.0 * x, 100.0 * x, 1000.0 * x], 0);
        let s = F32x4::sums4(v(1.0), v(2.0), v(3.0), v(4.0)).to_array();
        assert_eq!(s, [1111.0, 2222.0, 3333.0, 4444.0]);
        let mut out = [0.0f32; 6];
        a.store(&mut out, 2);
        assert_eq!(out, [0.0, 0.0, 2.0, 3.0, 4.0, 5.0]);
        let z = F32x4::load(&[f32::NAN, -f32::INFINITY, -2.0, f32::INFINITY], 0);
        assert_eq!(z.finite_or_zero().to_array(), [0.0, 0.0, -2.0, 0.0]);
    }
}
