//! Elementary functions written with basic IEEE operations only, so that native training and the
//! wasm runtime compute bit-identical results (and no libm is linked into the worklet module).

use crate::simd::F32x4;

/// Natural logarithm for `x > 0` (returns -1e30 for `x <= 0`); absolute error below 2e-7.
#[inline(never)]
pub fn ln(x: f64) -> f64 {
    if !(x > 0.0) {
        return -1.0e30;
    }
    if x == f64::INFINITY {
        return x;
    }
    let bits = x.to_bits();
    let mut exp = ((bits >> 52) & 0x7ff) as i64;
    let mut mant_bits = bits & 0x000f_ffff_ffff_ffff;
    if exp == 0 {
        // Subnormal: normalise by scaling by 2^54.
        let y = x * 18014398509481984.0;
        let b = y.to_bits();
        exp = ((b >> 52) & 0x7ff) as i64 - 54;
        mant_bits = b & 0x000f_ffff_ffff_ffff;
    }
    let mut e = exp - 1023;
    let mut m = f64::from_bits(mant_bits | 0x3ff0_0000_0000_0000); // [1, 2)
    if m > core::f64::consts::SQRT_2 {
        m *= 0.5;
        e += 1;
    }
    let s = (m - 1.0) / (m + 1.0);
    let s2 = s * s;
    let mut poly = 1.0 / 15.0;
    poly = poly * s2 + 1.0 / 13.0;
    poly = poly * s2 + 1.0 / 11.0;
    poly = poly * s2 + 1.0 / 9.0;
    poly = poly * s2 + 1.0 / 7.0;
    poly = poly * s2 + 1.0 / 5.0;
    poly = poly * s2 + 1.0 / 3.0;
    poly = poly * s2 + 1.0;
    2.0 * s * poly + (e as f64) * core::f64::consts::LN_2
}

/// 10*log10(x), for levels in dB.
pub fn db10(x: f64) -> f64 {
    ln(x) * (10.0 / core::f64::consts::LN_10)
}

/// Square root (correctly rounded on every target, so native and wasm agree bit for bit).
#[inline]
pub fn sqrt(x: f64) -> f64 {
    #[cfg(target_arch = "wasm32")]
    {
        use core::arch::wasm32::*;
        f64x2_extract_lane::<0>(f64x2_sqrt(f64x2_splat(x)))
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        x.sqrt()
    }
}

/// Square root in f32 (correctly rounded).
#[inline]
pub fn sqrtf(x: f32) -> f32 {
    #[cfg(target_arch = "wasm32")]
    {
        use core::arch::wasm32::*;
        f32x4_extract_lane::<0>(f32x4_sqrt(f32x4_splat(x)))
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        x.sqrt()
    }
}

/// Largest integer not above `x`.
#[inline]
pub fn floor(x: f64) -> f64 {
    #[cfg(target_arch = "wasm32")]
    {
        use core::arch::wasm32::*;
        f64x2_extract_lane::<0>(f64x2_floor(f64x2_splat(x)))
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        x.floor()
    }
}

/// Smallest integer not below `x`.
#[inline]
pub fn ceil(x: f64) -> f64 {
    -floor(-x)
}

/// e^x in f32 (range reduction to 2^k * 2^f, degree-7 polynomial); relative error below 3e-7
/// for |x| <= 60 (the network needs |x| <= 18); input clamped to +-87.
#[inline]
pub fn expf(x: f32) -> f32 {
    let x = x.clamp(-87.0, 87.0);
    let t = x * core::f32::consts::LOG2_E;
    let k = if t >= 0.0 {
        (t + 0.5) as i32
    } else {
        (t - 0.5) as i32
    };
    // Cody-Waite reduction: ln 2 split so that k * LN2_HI is exact.
    let kf = k as f32;
    let f = (x - kf * 0.693_145_75) - kf * 1.428_606_8e-6; // |f| <= ln2/2
    let mut p = 1.0 / 5040.0;
    p = p * f + 1.0 / 720.0;
    p = p * f + 1.0 / 120.0;
    p = p * f + 1.0 / 24.0;
    p = p * f + 1.0 / 6.0;
    p = p * f + 0.5;
    p = p * f + 1.0;
    p = p * f + 1.0;
    p * f32::from_bits(((k + 127) as u32) << 23)
}

/// Hyperbolic tangent, `1 - 2 / (e^(2x) + 1)`, from [`expf`]; absolute error below 1e-6.
/// Used by the network in training and at run time alike.
#[inline]
pub fn tanh(x: f32) -> f32 {
    if x > 9.0 {
        return 1.0;
    }
    if x < -9.0 {
        return -1.0;
    }
    1.0 - 2.0 / (expf(2.0 * x) + 1.0)
}

/// sin(x) in f64 by range reduction to [-pi, pi] and a Taylor series (error below 1e-15).
#[inline(never)]
pub fn sin(x: f64) -> f64 {
    let two_pi = 2.0 * core::f64::consts::PI;
    let k = floor(x / two_pi + 0.5);
    let r = x - k * two_pi;
    // Further reduce to [-pi/2, pi/2] using sin(pi - r) = sin(r).
    let half_pi = core::f64::consts::FRAC_PI_2;
    let r = if r > half_pi {
        core::f64::consts::PI - r
    } else if r < -half_pi {
        -core::f64::consts::PI - r
    } else {
        r
    };
    let r2 = r * r;
    let mut term = r;
    let mut sum = r;
    let mut n = 1.0;
    while n < 27.0 {
        term *= -r2 / ((n + 1.0) * (n + 2.0));
        sum += term;
        n += 2.0;
    }
    sum
}

/// cos(x) in f64.
pub fn cos(x: f64) -> f64 {
    sin(x + core::f64::consts::FRAC_PI_2)
}

/// Modified Bessel function of the first kind, order 0 (series), for the Kaiser window.
#[inline(never)]
pub fn bessel_i0(x: f64) -> f64 {
    let q = x * x / 4.0;
    let mut term = 1.0;
    let mut sum = 1.0;
    let mut k = 1.0;
    while k < 60.0 {
        term *= q / (k * k);
        sum += term;
        if term < sum * 1e-17 {
            break;
        }
        k += 1.0;
    }
    sum
}

/// Dot product with eight interleaved accumulators (two [`F32x4`]), combined pairwise, then
/// the tail into lane `i % 4`. The summation order is fixed, and the same on every target (see
/// `simd.rs`). Always inlined: at opt-level "s" an out-of-line call per network row is slow.
#[inline(always)]
pub fn dot(a: &[f32], b: &[f32]) -> f32 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let chunks = n / 8;
    let mut v0 = F32x4::zero();
    let mut v1 = F32x4::zero();
    for i in 0..chunks {
        // SAFETY: i * 8 + 8 <= n, the length of both slices.
        unsafe {
            let (a0, b0) = (F32x4::load_unchecked(a, i * 8), F32x4::load_unchecked(b, i * 8));
            let (a1, b1) = (F32x4::load_unchecked(a, i * 8 + 4), F32x4::load_unchecked(b, i * 8 + 4));
            v0 = v0.mul_add(a0, b0);
            v1 = v1.mul_add(a1, b1);
        }
    }
    let mut v = v0.add(v1);
    let mut i = chunks * 8;
    if n - i >= 4 {
        v = v.mul_add(F32x4::load(a, i), F32x4::load(b, i));
        i += 4;
    }
    let mut acc = v.to_array();
    for k in i..n {
        acc[k & 3] += a[k] * b[k];
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ln_matches_std() {
        for &x in &[
            1e-12, 1e-5, 0.3, 0.7071, 1.0, 1.5, 2.0, 10.0, 12345.678, 1e30,
        ] {
            assert!((ln(x) - x.ln()).abs() < 2e-7, "ln({x})");
        }
        assert_eq!(ln(0.0), -1.0e30);
        assert_eq!(ln(-1.0), -1.0e30);
    }

    #[test]
    fn tanh_matches_std() {
        let mut x = -6.0f32;
        while x < 6.0 {
            assert!((tanh(x) - x.tanh()).abs() < 1e-6, "tanh({x})");
            x += 0.01;
        }
    }

    #[test]
    fn expf_matches_std() {
        let mut x = -60.0f32;
        while x < 60.0 {
            let (a, b) = (expf(x), x.exp());
            assert!(((a - b) / b).abs() < 3e-7, "exp({x}) {a} {b}");
            x += 0.173;
        }
    }

    #[test]
    fn sin_cos_match_std() {
        let mut x = -40.0f64;
        while x < 40.0 {
            assert!((sin(x) - x.sin()).abs() < 1e-13, "sin({x})");
            assert!((cos(x) - x.cos()).abs() < 1e-13, "cos({x})");
            x += 0.0137;
        }
    }

    #[test]
    fn dot_exact_on_integers() {
        let a: Vec<f32> = (0..37).map(|i| i as f32).collect();
        let b: Vec<f32> = (0..37).map(|i| (i % 5) as f32).collect();
        let want: f32 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
        assert_eq!(dot(&a, &b), want);
    }
}
