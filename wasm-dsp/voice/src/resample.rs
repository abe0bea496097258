//! Streaming rational resampler from the capture rate to 16 kHz (Kaiser-windowed sinc, polyphase).
//!
//! Output sample `n` sits exactly at input time `t = n * in_rate / 16000` (the filter is centred),
//! so frame times need no delay correction. The kernel is
//! `h(x) = fc * sinc(fc * x) * kaiser(x / half, beta)`, with `fc = min(1, 16000 / in_rate) * ROLLOFF`
//! and `half = ZERO_CROSSINGS / fc` input samples; `scripts/fixtures/voice_fixtures.py` implements the
//! same definition independently.

use crate::consts::{MAX_BLOCK, MAX_PHASES, MAX_RATE_HZ, MIN_RATE_HZ, SAMPLE_RATE_HZ};
use crate::error::VoiceError;
use crate::mathf::{bessel_i0, ceil, dot, sin, sqrt};
use alloc::vec;
use alloc::vec::Vec;

/// Passband edge as a fraction of the output Nyquist frequency.
pub const ROLLOFF: f64 = 0.9;
/// Zero crossings of the sinc on each side of the centre.
pub const ZERO_CROSSINGS: f64 = 6.0;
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
    pub fn process(&mut self, input: &[f32], out: &mut Vec<f32>) -> usize {
        if self.taps == 0 {
            out.extend_from_slice(input);
            return input.len();
        }
        self.buf.extend_from_slice(input);
        let before = out.len();
        let stride = self.taps;
        let end = self.buf_start + self.buf.len() as u64;
        let lead = self.lead as u64;
        loop {
            // Taps cover input indices next_int - lead .. next_int - lead + stride - 1 (padded taps
            // read zeros from the table, but the samples must still exist).
            let first = self.next_int - lead;
            if first + stride as u64 > end {
                break;
            }
            let off = (first - self.buf_start) as usize;
            let p = self.next_phase as usize;
            let y = dot(
                &self.buf[off..off + stride],
                &self.table[p * stride..p * stride + stride],
            );
            out.push(y);
            let ph = self.next_phase + self.down;
            self.next_int += (ph / self.up) as u64;
            self.next_phase = ph % self.up;
        }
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
