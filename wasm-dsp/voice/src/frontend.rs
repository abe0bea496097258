//! LPC-cepstrum front end at 16 kHz: pre-emphasis (state carried across frames), 512-sample
//! Hamming-windowed frames, autocorrelation, Levinson-Durbin, LPC-to-cepstrum recursion.
//!
//! Training (native) and the runtime (wasm) run this same code, so features match bit for bit.

use crate::consts::{CEPSTRUM_LEN, FRAME_LEN, LPC_ORDER, PREEMPHASIS, WHITE_NOISE_CORRECTION};
use crate::mathf::{cos, db10, dot, sqrt};

/// Features of one analysis frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Features {
    /// LPC cepstrum c1..c20 (c0, the gain, is left out).
    pub cepstrum: [f32; CEPSTRUM_LEN],
    /// RMS of the frame before pre-emphasis (full scale = 1).
    pub rms: f32,
    /// 10*log10(mean square) of the frame before pre-emphasis, dBFS; -120 for digital silence.
    pub level_db: f32,
}

/// Frames a 16 kHz stream and computes [`Features`] every `hop` samples.
pub struct FrontEnd {
    hop: usize,
    window: [f32; FRAME_LEN],
    raw: [f32; FRAME_LEN],
    emph: [f32; FRAME_LEN],
    filled: usize,
    prev: f32,
    work: [f32; FRAME_LEN],
}

impl FrontEnd {
    /// Creates a front end with the given hop (256 or 512; checked by the caller).
    pub fn new(hop: usize) -> Self {
        let mut window = [0.0f32; FRAME_LEN];
        let n1 = (FRAME_LEN - 1) as f64;
        for (n, w) in window.iter_mut().enumerate() {
            *w = (0.54 - 0.46 * cos(2.0 * core::f64::consts::PI * n as f64 / n1)) as f32;
        }
        FrontEnd {
            hop,
            window,
            raw: [0.0; FRAME_LEN],
            emph: [0.0; FRAME_LEN],
            filled: 0,
            prev: 0.0,
            work: [0.0; FRAME_LEN],
        }
    }

    /// Hop in samples.
    pub fn hop(&self) -> usize {
        self.hop
    }

    /// Forgets all history (pre-emphasis state and partial frame).
    pub fn reset(&mut self) {
        self.filled = 0;
        self.prev = 0.0;
    }

    /// Feeds 16 kHz samples; calls `on_frame` for every completed frame.
    pub fn process<F: FnMut(&Features)>(&mut self, input: &[f32], mut on_frame: F) {
        let mut rest = input;
        while !rest.is_empty() {
            let take = (FRAME_LEN - self.filled).min(rest.len());
            let (chunk, tail) = rest.split_at(take);
            rest = tail;
            let raw = &mut self.raw[self.filled..self.filled + take];
            let emph = &mut self.emph[self.filled..self.filled + take];
            let mut prev = self.prev;
            for i in 0..take {
                let x = if chunk[i].is_finite() { chunk[i] } else { 0.0 };
                raw[i] = x;
                emph[i] = x - PREEMPHASIS * prev;
                prev = x;
            }
            self.prev = prev;
            self.filled += take;
            if self.filled == FRAME_LEN {
                let f = self.analyse();
                on_frame(&f);
                self.raw.copy_within(self.hop.., 0);
                self.emph.copy_within(self.hop.., 0);
                self.filled = FRAME_LEN - self.hop;
            }
        }
    }

    fn analyse(&mut self) -> Features {
        let ms = dot(&self.raw, &self.raw) as f64 / FRAME_LEN as f64;
        for i in 0..FRAME_LEN {
            self.work[i] = self.emph[i] * self.window[i];
        }
        let mut r = [0.0f64; LPC_ORDER + 1];
        for (k, rk) in r.iter_mut().enumerate() {
            *rk = dot(&self.work[k..], &self.work[..FRAME_LEN - k]) as f64;
        }
        Features {
            cepstrum: lpc_cepstrum(&r),
            rms: sqrt(ms) as f32,
            level_db: if ms > 1e-12 { db10(ms) as f32 } else { -120.0 },
        }
    }
}

/// LPC cepstrum c1..c20 from autocorrelation r[0..=16]. Returns zeros for a silent frame
/// (r[0] below 1e-10). The predictor stops at the last stable order if the recursion degenerates.
pub fn lpc_cepstrum(r: &[f64; LPC_ORDER + 1]) -> [f32; CEPSTRUM_LEN] {
    let mut c = [0.0f32; CEPSTRUM_LEN];
    if !(r[0] > 1e-10) {
        return c;
    }
    let a = levinson(r);
    let mut cc = [0.0f64; CEPSTRUM_LEN + 1];
    for n in 1..=CEPSTRUM_LEN {
        let mut acc = if n <= LPC_ORDER { -a[n] } else { 0.0 };
        let kmin = if n > LPC_ORDER { n - LPC_ORDER } else { 1 };
        for k in kmin..n {
            acc -= (k as f64 / n as f64) * cc[k] * a[n - k];
        }
        cc[n] = acc;
    }
    for n in 0..CEPSTRUM_LEN {
        c[n] = cc[n + 1] as f32;
    }
    c
}

/// Levinson-Durbin: predictor a[0..=16] with a[0] = 1 and A(z) = 1 + sum a_k z^-k.
pub fn levinson(r: &[f64; LPC_ORDER + 1]) -> [f64; LPC_ORDER + 1] {
    let mut a = [0.0f64; LPC_ORDER + 1];
    let mut tmp = [0.0f64; LPC_ORDER + 1];
    a[0] = 1.0;
    let mut err = r[0] * (1.0 + WHITE_NOISE_CORRECTION);
    for i in 1..=LPC_ORDER {
        let mut acc = r[i];
        for j in 1..i {
            acc += a[j] * r[i - j];
        }
        let k = -acc / err;
        if !(k.abs() < 1.0) || !(err > 0.0) {
            break;
        }
        tmp[..i].copy_from_slice(&a[..i]);
        for j in 1..i {
            a[j] = tmp[j] + k * tmp[i - j];
        }
        a[i] = k;
        err *= 1.0 - k * k;
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_pole_cepstrum_is_geometric() {
        // r[k] = alpha^k / (1 - alpha^2) is the autocorrelation of an AR(1) process; its cepstrum
        // is c_n = alpha^n / n. White-noise correction perturbs it slightly (tolerance 2e-3).
        let alpha = 0.8f64;
        let mut r = [0.0f64; LPC_ORDER + 1];
        for (k, rk) in r.iter_mut().enumerate() {
            *rk = alpha.powi(k as i32) / (1.0 - alpha * alpha);
        }
        let c = lpc_cepstrum(&r);
        for n in 1..=CEPSTRUM_LEN {
            let want = alpha.powi(n as i32) / n as f64;
            assert!(
                (c[n - 1] as f64 - want).abs() < 2e-3,
                "c{n}: {} vs {want}",
                c[n - 1]
            );
        }
    }

    #[test]
    fn silence_gives_zero_cepstrum_and_floor_level() {
        let mut fe = FrontEnd::new(512);
        let mut got = Vec::new();
        fe.process(&[0.0; 1024], |f| got.push(*f));
        assert_eq!(got.len(), 2);
        assert_eq!(got[0].cepstrum, [0.0; CEPSTRUM_LEN]);
        assert_eq!(got[0].level_db, -120.0);
    }
}
