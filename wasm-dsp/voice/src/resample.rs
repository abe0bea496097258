//! Streaming rational resampler from the capture rate to 16 kHz (Kaiser-windowed sinc, polyphase).
//!
//! Output sample `n` sits exactly at input time `t = n * in_rate / 16000` (the filter is centred),
//! so frame times need no delay correction. The kernel is
//! `h(x) = fc * sinc(fc * x) * kaiser(x / half, beta)`, with `fc = min(1, 16000 / in_rate) * ROLLOFF`
//! and `half = ZERO_CROSSINGS / fc` input samples; `scripts/fixtures/voice_fixtures.py` implements the
//! same definition independently.

use crate::consts::{MAX_BLOCK, MAX_PHASES, MAX_RATE_HZ, MIN_RATE_HZ, SAMPLE_RATE_HZ};
use crate::error::VoiceError;
use crate::mathf::{bessel_i0, ceil, sin, sqrt};
use crate::simd::F32x4;
use alloc::vec;
use alloc::vec::Vec;

/// Passband edge as a fraction of the output Nyquist frequency.
pub const ROLLOFF: f64 = 0.9;
/// Zero crossings of the sinc on each side of the centre.
pub const ZERO_CROSSINGS: f64 = 4.0;
/// Kaiser window shape parameter.
pub const KAISER_BETA: f64 = 7.0;

fn gcd(mut a: u32, mut b: u32) -> u32 {
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

/// Streaming resampler to 16 kHz. Accepts blocks of any length up to [`MAX_BLOCK`].
pub struct Resampler {
    up: u32,
    down: u32,
    taps: usize,
    /// Half the unpadded kernel length minus one: history samples before the centre tap.
    lead: usize,
    table: Vec<f32>,
    /// Pending input; `buf[0]` is input sample number `buf_start`.
    buf: Vec<f32>,
    buf_start: u64,
    /// Integer part of the next output's input time.
    next_int: u64,
    /// Fractional part of the next output's input time, in units of 1/up.
    next_phase: u32,
}

impl Resampler {
    /// Creates a resampler from `rate_hz` to 16 kHz.
    ///
    /// Errors with [`VoiceError::RateUnsupported`] unless `8000 <= rate_hz <= 192000` and the
    /// reduced ratio needs at most [`MAX_PHASES`] phases.
    pub fn new(rate_hz: u32) -> Result<Self, VoiceError> {
        if !(MIN_RATE_HZ..=MAX_RATE_HZ).contains(&rate_hz) {
            return Err(VoiceError::RateUnsupported);
        }
        let g = gcd(SAMPLE_RATE_HZ, rate_hz);
        let up = SAMPLE_RATE_HZ / g;
        let down = rate_hz / g;
        if up > MAX_PHASES {
            return Err(VoiceError::RateUnsupported);
        }
        let mut r = Resampler {
            up,
            down,
            taps: 0,
            lead: 0,
            table: Vec::new(),
            buf: Vec::new(),
            buf_start: 0,
            next_int: 0,
            next_phase: 0,
        };
        if rate_hz != SAMPLE_RATE_HZ {
            let fc = (SAMPLE_RATE_HZ as f64 / rate_hz as f64).min(1.0) * ROLLOFF;
            let half = ZERO_CROSSINGS / fc;
            let taps = 2 * (ceil(half) as usize);
            // Pad each phase to a multiple of 4 taps (zeros) for the SIMD dot product.
            let stride = (taps + 3) & !3;
            let mut table = vec![0.0f32; up as usize * stride];
            let i0b = bessel_i0(KAISER_BETA);
            for p in 0..up as usize {
                for j in 0..taps {
                    let x = p as f64 / up as f64 + (taps / 2) as f64 - 1.0 - j as f64;
                    table[p * stride + j] = kernel(x, fc, half, i0b) as f32;
                }
            }
            r.taps = stride;
            r.lead = taps / 2 - 1;
            r.table = table;
            r.buf = vec![0.0; taps / 2 - 1];
            r.buf.reserve(MAX_BLOCK + stride + 8);
            // Input index of buf[0] is -(taps/2 - 1): zero history before the first sample.
            r.buf_start = 0;
            r.next_int = (taps / 2 - 1) as u64;
        }
        Ok(r)
    }

    /// Output samples produced per input sample (exactly 16000 / rate).
    pub fn ratio(&self) -> f64 {
        self.up as f64 / self.down as f64
    }

    /// Largest number of output samples one call with `n` input samples can produce.
    pub fn max_output(&self, n: usize) -> usize {
        (n as u64 * self.up as u64 / self.down as u64) as usize + 2
    }

    /// Clears all history, as if newly created.
    pub fn reset(&mut self) {
        if self.taps > 0 {
            self.buf.clear();
            self.buf.resize(self.lead, 0.0);
            self.buf_start = 0;
            self.next_int = self.lead as u64;
            self.next_phase = 0;
        }
    }

    /// Resamples `input`, appending the 16 kHz output to `out`. Returns the number appended.
    ///
    /// At 44.1 kHz (28 padded taps, 160 phases) outputs are computed one at a time with the taps
    /// unrolled ([`dot28`]); at other rates four at a time: four independent [`F32x4`]
    /// accumulators (one per output, each over its own phase's taps) and one transposed
    /// horizontal sum, so that no output pays for its own reduction. Each output's arithmetic is
    /// the same whichever way it is computed (lane `j % 4` sums taps j in order, then
    /// `(l0 + l1) + (l2 + l3)`), so block sizes do not change a bit of the output.
    pub fn process(&mut self, input: &[f32], out: &mut Vec<f32>) -> usize {
        if self.taps == 0 {
            out.extend_from_slice(input);
            return input.len();
        }
        self.buf.extend_from_slice(input);
        let before = out.len();
        let stride = self.taps;
        let lead = self.lead as u64;
        let (up, down) = (self.up as u64, self.down as u64);
        let (step_int, step_frac) = (down / up, down % up);
        // Output n sits at input index next_int + floor((next_phase + n * down) / up); it can be
        // computed once its taps are all present (the padded taps read zeros from the table, but
        // the samples must still exist): index - lead + stride <= end. Closed form of the count:
        let end = self.buf_start + self.buf.len() as u64;
        let last = (end + lead).checked_sub(stride as u64 + self.next_int);
        let count = match last {
            Some(d) => (((d + 1) * up - self.next_phase as u64 + down - 1) / down) as usize,
            None => 0,
        };
        out.resize(before + count, 0.0);
        let dst = &mut out[before..];
        let buf = &self.buf[..];
        let table = &self.table[..];
        let base = self.buf_start + lead;
        let (mut int, mut phase) = (self.next_int, self.next_phase as u64);
        // Input offset and table offset of the next output; advances to the one after it.
        macro_rules! next {
            () => {{
                let at = ((int - base) as usize, phase as usize * stride);
                int += step_int;
                phase += step_frac;
                if phase >= up {
                    phase -= up;
                    int += 1;
                }
                at
            }};
        }
        // Every output read below lies inside `buf` and `table` (by the count above); one
        // checked slice per output and unchecked loads inside, or (44.1 kHz) raw pointers.
        let groups = count / 4;
        // Outputs computed by the kernels below; any left are computed one at a time after them.
        let done = if stride == TAPS_44_48 && self.up != 1 {
            // 28 padded taps and several phases (44.1 kHz): one output at a time, its seven tap
            // vectors unrolled with constant offsets from one input and one table pointer, the
            // offsets kept as word-size integers. Four outputs at once (eight pointers) made V8
            // recompute eight addresses per tap vector, or, unrolled, spill; one output's
            // fourteen loads stay in registers (docs/benchmarks-voice.md, seventh pass).
            let (mut rel, mut hoff) = ((int - base) as usize, phase as usize * stride);
            let (si, hstep, hwrap) = (
                step_int as usize,
                step_frac as usize * stride,
                up as usize * stride,
            );
            let (bp, tp) = (buf.as_ptr(), table.as_ptr());
            for d in dst.iter_mut() {
                // SAFETY: by the count above, every output's window (stride samples from `rel`)
                // lies inside `buf`, and `hoff` is the start of a row of `table`.
                *d = unsafe { dot28(bp.add(rel), tp.add(hoff)) };
                rel += si;
                hoff += hstep;
                if hoff >= hwrap {
                    hoff -= hwrap;
                    rel += 1;
                }
            }
            int = base + rel as u64;
            phase = (hoff / stride) as u64;
            count
        } else if self.up == 1 && self.down == 3 && stride == TAPS_44_48 {
            // 48 kHz: every output uses phase 0, so the seven tap vectors stay in registers,
            // and output p of a group starts 3p samples after output 0: one base, constant offsets.
            let h: &[f32; TAPS_44_48] =
                table[..TAPS_44_48].try_into().unwrap_or(&[0.0; TAPS_44_48]);
            let hv: [F32x4; 7] = core::array::from_fn(|j| F32x4::load(h, 4 * j));
            // Output n of this call reads from input offset o + 3n (the phase stays 0).
            let o = (int - base) as usize;
            for g in 0..groups {
                let o0 = o + 12 * g;
                let x: &[f32; 9 + TAPS_44_48] = match buf[o0..o0 + 9 + TAPS_44_48].try_into() {
                    Ok(x) => x,
                    Err(_) => unreachable!(),
                };
                decim3_group(x, &hv).store(dst, g * 4);
            }
            int += 12 * groups as u64;
            groups * 4
        } else {
            for g in 0..groups {
                let (o0, o1, o2, o3) = (next!(), next!(), next!(), next!());
                let (x0, h0) = (&buf[o0.0..o0.0 + stride], &table[o0.1..o0.1 + stride]);
                let (x1, h1) = (&buf[o1.0..o1.0 + stride], &table[o1.1..o1.1 + stride]);
                let (x2, h2) = (&buf[o2.0..o2.0 + stride], &table[o2.1..o2.1 + stride]);
                let (x3, h3) = (&buf[o3.0..o3.0 + stride], &table[o3.1..o3.1 + stride]);
                let y = group_any([x0, x1, x2, x3], [h0, h1, h2, h3]);
                y.store(dst, g * 4);
            }
            groups * 4
        };
        for d in dst[done..].iter_mut() {
            let o = next!();
            let (x, h) = (&buf[o.0..o.0 + stride], &table[o.1..o.1 + stride]);
            let mut a = F32x4::zero();
            let mut j = 0;
            while j < stride {
                // SAFETY: as above.
                unsafe {
                    a = a.mul_add(F32x4::load_unchecked(x, j), F32x4::load_unchecked(h, j));
                }
                j += 4;
            }
            *d = a.sum();
        }
        let (next_int, next_phase) = (int, phase as u32);
        self.next_int = next_int;
        self.next_phase = next_phase;
        // Drop input no longer needed.
        let keep_from = self.next_int - lead;
        if keep_from > self.buf_start {
            let drop = ((keep_from - self.buf_start) as usize).min(self.buf.len());
            self.buf.copy_within(drop.., 0);
            self.buf.truncate(self.buf.len() - drop);
            self.buf_start += drop as u64;
        }
        out.len() - before
    }
}

/// Padded taps per phase at 48 kHz input (27 non-zero taps), whose decimator is unrolled.
const TAPS_44_48: usize = 28;

/// Four outputs, any phases and any padded tap count: `x[p]` and `h[p]` are output p's input
/// window and taps (all eight of the same length, a multiple of 4). Lane p of the result is output p, summed
/// over j in order and then `(l0 + l1) + (l2 + l3)`, like a single output.
#[inline(always)]
fn group_any(x: [&[f32]; 4], h: [&[f32]; 4]) -> F32x4 {
    let n = x[0].len();
    let ([x0, x1, x2, x3], [h0, h1, h2, h3]) = (x, h);
    let z = F32x4::zero();
    let (mut a0, mut a1, mut a2, mut a3) = (z, z, z, z);
    let mut j = 0;
    while j < n {
        // SAFETY: the caller passes eight slices of the same length n, a multiple of 4 > j.
        unsafe {
            a0 = a0.mul_add(F32x4::load_unchecked(x0, j), F32x4::load_unchecked(h0, j));
            a1 = a1.mul_add(F32x4::load_unchecked(x1, j), F32x4::load_unchecked(h1, j));
            a2 = a2.mul_add(F32x4::load_unchecked(x2, j), F32x4::load_unchecked(h2, j));
            a3 = a3.mul_add(F32x4::load_unchecked(x3, j), F32x4::load_unchecked(h3, j));
        }
        j += 4;
    }
    F32x4::sums4(a0, a1, a2, a3)
}

/// One output over 28 padded taps from `x` and `h` (28 readable values each), with the
/// arithmetic of every other output: lane `j % 4` sums the products of taps j in order, then
/// `(l0 + l1) + (l2 + l3)`.
#[inline(always)]
unsafe fn dot28(x: *const f32, h: *const f32) -> f32 {
    let (xs, hs) = (
        core::slice::from_raw_parts(x, TAPS_44_48),
        core::slice::from_raw_parts(h, TAPS_44_48),
    );
    let mut a = F32x4::zero();
    macro_rules! taps {
        ($($j:expr),*) => {$( a = a.mul_add(F32x4::load_unchecked(xs, 4 * $j), F32x4::load_unchecked(hs, 4 * $j)); )*};
    }
    taps!(0, 1, 2, 3, 4, 5, 6);
    a.sum()
}

/// Four consecutive outputs of the 48 kHz (factor 3) decimator: output p reads `x[3p..3p + 28]`
/// with the taps `hv` (phase 0). Same arithmetic per output as [`group_any`].
#[inline(always)]
fn decim3_group(x: &[f32; 9 + TAPS_44_48], hv: &[F32x4; 7]) -> F32x4 {
    let mut a = [F32x4::zero(); 4];
    macro_rules! taps {
        ($($j:expr),*) => {$(
            a[0] = a[0].mul_add(F32x4::load(x, 4 * $j), hv[$j]);
            a[1] = a[1].mul_add(F32x4::load(x, 3 + 4 * $j), hv[$j]);
            a[2] = a[2].mul_add(F32x4::load(x, 6 + 4 * $j), hv[$j]);
            a[3] = a[3].mul_add(F32x4::load(x, 9 + 4 * $j), hv[$j]);
        )*};
    }
    taps!(0, 1, 2, 3, 4, 5, 6);
    F32x4::sums4(a[0], a[1], a[2], a[3])
}

/// The resampling kernel at offset `x` input samples.
fn kernel(x: f64, fc: f64, half: f64, i0_beta: f64) -> f64 {
    if x.abs() >= half {
        return 0.0;
    }
    let u = x / half;
    let w = bessel_i0(KAISER_BETA * sqrt(1.0 - u * u)) / i0_beta;
    let a = core::f64::consts::PI * fc * x;
    let s = if a.abs() < 1e-12 { 1.0 } else { sin(a) / a };
    fc * s * w
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_bad_rates() {
        assert!(matches!(
            Resampler::new(7999),
            Err(VoiceError::RateUnsupported)
        ));
        assert!(matches!(
            Resampler::new(192_001),
            Err(VoiceError::RateUnsupported)
        ));
        // 44057 is prime-ish against 16000: 16000 phases would be needed.
        assert!(matches!(
            Resampler::new(44_057),
            Err(VoiceError::RateUnsupported)
        ));
        assert!(Resampler::new(44_100).is_ok());
        assert!(Resampler::new(11_025).is_ok());
    }

    /// Every output, whichever kernel computes it (44.1 kHz: one at a time, unrolled; other
    /// rates: four at a time; the tail: one at a time, looped), equals output n computed on its
    /// own from the kernel table: window at input index floor(n * down / up) - lead, phase
    /// (n * down) mod up, lanes summed in tap order, then (l0 + l1) + (l2 + l3). Bit for bit.
    #[test]
    fn every_kernel_matches_the_direct_definition_bit_for_bit() {
        for &rate in &[44_100u32, 48_000, 22_050, 46_000, 96_000] {
            let mut r = Resampler::new(rate).unwrap();
            let (up, down, stride, lead) = (r.up as usize, r.down as usize, r.taps, r.lead);
            let table = r.table.clone();
            let mut s = 7u32;
            let x: Vec<f32> = (0..rate as usize / 5)
                .map(|_| {
                    s = s.wrapping_mul(1664525).wrapping_add(1013904223);
                    (s >> 8) as f32 / 16777216.0 - 0.5
                })
                .collect();
            let mut out = Vec::new();
            for chunk in x.chunks(777) {
                r.process(chunk, &mut out);
            }
            // The input as the resampler sees it: `lead` zeros of history first.
            let padded: Vec<f32> = core::iter::repeat(0.0)
                .take(lead)
                .chain(x.iter().copied())
                .collect();
            assert!(out.len() > 3000, "{rate}: {}", out.len());
            for (n, &y) in out.iter().enumerate() {
                let (o, p) = ((n * down) / up, (n * down) % up);
                let mut l = [0.0f32; 4];
                for j in 0..stride {
                    l[j % 4] += padded[o + j] * table[p * stride + j];
                }
                let want = (l[0] + l[1]) + (l[2] + l[3]);
                assert_eq!(
                    y.to_bits(),
                    want.to_bits(),
                    "{rate} Hz, output {n}: {y} != {want}"
                );
            }
        }
    }

    #[test]
    fn passthrough_at_16k() {
        let mut r = Resampler::new(16_000).unwrap();
        let mut out = Vec::new();
        r.process(&[1.0, 2.0, 3.0], &mut out);
        assert_eq!(out, vec![1.0, 2.0, 3.0]);
    }

    #[test]
    fn dc_gain_is_one_and_count_matches_ratio() {
        for &rate in &[8_000u32, 22_050, 44_100, 48_000, 96_000] {
            let mut r = Resampler::new(rate).unwrap();
            let mut out = Vec::new();
            let n = rate as usize; // one second
            for _ in 0..(n / 1000) {
                r.process(&[0.5; 1000], &mut out);
            }
            let expect = 16_000.0;
            // The output lags the input by the filter half-length: within 60 samples of 16000.
            assert!(
                (out.len() as f64 - expect).abs() < 60.0,
                "{rate}: {}",
                out.len()
            );
            let mid = out[out.len() / 2];
            // Kaiser-sinc DC ripple is below 0.5% for these parameters.
            assert!((mid - 0.5).abs() < 0.0025, "{rate}: dc {mid}");
        }
    }
}
