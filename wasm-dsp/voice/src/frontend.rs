//! LPC-cepstrum front end at 16 kHz: pre-emphasis (state carried across frames), 512-sample
//! Hamming-windowed frames, autocorrelation, Levinson-Durbin, LPC-to-cepstrum recursion.
//!
//! Training (native) and the runtime (wasm) run this same code, so features match bit for bit.

use crate::consts::{CEPSTRUM_LEN, FRAME_LEN, LPC_ORDER, PREEMPHASIS, WHITE_NOISE_CORRECTION};
use crate::mathf::{cos, db10, dot, sqrt};
use crate::simd::F32x4;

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

/// Samples of history kept: three frames and the one sample before them (the pre-emphasis
/// state). When it is full, the newest frame and the sample before it move to the front.
const HIST_LEN: usize = 3 * FRAME_LEN + 1;
/// Lags computed per autocorrelation block (two blocks give r[0..16]; r[16] separately).
const LAG_BLOCK: usize = 8;
/// Zeros after the windowed frame, so that every lag read stays inside the work buffer.
const WORK_PAD: usize = LPC_ORDER;

/// Frames a 16 kHz stream and computes [`Features`] every `hop` samples; it can also analyse the
/// newest 512 samples on demand ([`FrontEnd::analyse_now`], the onset frame) and restart its hop
/// schedule from there ([`FrontEnd::restart_schedule`]).
pub struct FrontEnd {
    hop: usize,
    window: [f32; FRAME_LEN],
    /// Input history; `hist[len - 1]` is the newest sample. Starts with one zero: the
    /// pre-emphasis state before the first sample.
    hist: [f32; HIST_LEN],
    len: usize,
    /// Samples still needed before the next scheduled frame.
    due: usize,
    /// 16 kHz samples consumed since creation or reset.
    pos: u64,
    work: [f32; FRAME_LEN + WORK_PAD],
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
            hist: [0.0; HIST_LEN],
            len: 1,
            due: FRAME_LEN,
            pos: 0,
            work: [0.0; FRAME_LEN + WORK_PAD],
        }
    }

    /// Hop in samples.
    pub fn hop(&self) -> usize {
        self.hop
    }

    /// 16 kHz samples consumed since creation or reset; a frame emitted now ends here.
    pub fn position(&self) -> u64 {
        self.pos
    }

    /// Forgets all history (pre-emphasis state and partial frame).
    pub fn reset(&mut self) {
        self.hist[0] = 0.0;
        self.len = 1;
        self.due = FRAME_LEN;
        self.pos = 0;
    }

    /// Feeds 16 kHz samples; calls `on_frame` for every completed frame with its features and
    /// its end position (see [`FrontEnd::position`]; the window centre is `end - 256`).
    pub fn process<F: FnMut(&Features, u64)>(&mut self, input: &[f32], mut on_frame: F) {
        let mut rest = input;
        while !rest.is_empty() {
            if self.len == HIST_LEN {
                // Keep the newest frame and the sample before it.
                self.hist.copy_within(HIST_LEN - FRAME_LEN - 1.., 0);
                self.len = FRAME_LEN + 1;
            }
            let take = self.due.min(rest.len()).min(HIST_LEN - self.len);
            let (chunk, tail) = rest.split_at(take);
            rest = tail;
            let dst = &mut self.hist[self.len..self.len + take];
            let whole = take / 4 * 4;
            let mut i = 0;
            while i < whole {
                F32x4::load(chunk, i).finite_or_zero().store(dst, i);
                i += 4;
            }
            for i in whole..take {
                dst[i] = if chunk[i].is_finite() { chunk[i] } else { 0.0 };
            }
            self.len += take;
            self.pos += take as u64;
            self.due -= take;
            if self.due == 0 {
                self.due = self.hop;
                let f = self.analyse_now();
                on_frame(&f, self.pos);
            }
        }
    }

    /// Whether the newest 512 samples exist (false only before the first frame after a reset).
    pub fn has_frame(&self) -> bool {
        self.pos >= FRAME_LEN as u64
    }

    /// Mean square of the newest `n` samples (`n` at most 512 and at most [`FrontEnd::position`]).
    pub fn recent_mean_square(&self, n: usize) -> f64 {
        let n = n.min(FRAME_LEN).min(self.len - 1).max(1);
        let x = &self.hist[self.len - n..self.len];
        dot(x, x) as f64 / n as f64
    }

    /// Restarts the hop schedule: the next scheduled frame ends `hop` samples from here.
    pub fn restart_schedule(&mut self) {
        self.due = self.hop;
    }

    /// Analyses the newest 512 samples now (zeros before the first sample); the schedule is
    /// unchanged (a scheduled frame restarts it itself; see [`FrontEnd::restart_schedule`]).
    pub fn analyse_now(&mut self) -> Features {
        if self.len < FRAME_LEN + 1 {
            // Fewer than 512 samples since the last reset: left-pad with the zero history.
            let n = self.len;
            self.hist.copy_within(0..n, FRAME_LEN + 1 - n);
            self.hist[..FRAME_LEN + 1 - n].fill(0.0);
            self.len = FRAME_LEN + 1;
        }
        let start = self.len - FRAME_LEN - 1;
        let frame = &self.hist[start..self.len];
        let ms = dot(&frame[1..], &frame[1..]) as f64 / FRAME_LEN as f64;
        // Pre-emphasis (x[n] - 0.97 x[n-1], the sample before the frame carried in) and window.
        let pre = F32x4::splat(PREEMPHASIS);
        let mut i = 0;
        while i < FRAME_LEN {
            let x = F32x4::load(frame, i + 1);
            let prev = F32x4::load(frame, i);
            x.sub(pre.mul(prev))
                .mul(F32x4::load(&self.window, i))
                .store(&mut self.work, i);
            i += 4;
        }
        Features {
            cepstrum: lpc_cepstrum(&autocorrelation(&self.work)),
            rms: sqrt(ms) as f32,
            level_db: if ms > 1e-12 { db10(ms) as f32 } else { -120.0 },
        }
    }
}

/// Linear cepstra (c1..c64, extended from the LPC model) behind the mel-warped cepstrum.
pub const MEL_TERMS: usize = 64;

/// The matrix taking linear cepstra c1..c64 to the cepstra c~1..c~20 of the same log spectrum on
/// a frequency axis warped by the first-order all-pass of coefficient `alpha` (0.42 at 16 kHz is
/// close to the mel scale): the recursion of Oppenheim and Johnson (1972), applied to each unit
/// vector in f64, rounded to f32. Stored by input term: `w[u * 20 + j]` takes c_{u+1} to c~_{j+1}.
/// The gain c0 only reaches c~0 and is left out.
pub fn mel_warp_matrix(alpha: f64) -> alloc::vec::Vec<f32> {
    let mut w = alloc::vec![0.0f32; CEPSTRUM_LEN * MEL_TERMS];
    let b = 1.0 - alpha * alpha;
    for u in 0..MEL_TERMS {
        let mut d = [0.0f64; CEPSTRUM_LEN + 1];
        for i in (0..=MEL_TERMS).rev() {
            let g = d;
            let ci = if i == u + 1 { 1.0 } else { 0.0 };
            d[0] = ci + alpha * g[0];
            d[1] = b * g[0] + alpha * g[1];
            for j in 2..=CEPSTRUM_LEN {
                d[j] = g[j - 1] + alpha * (g[j] - d[j - 1]);
            }
        }
        for j in 0..CEPSTRUM_LEN {
            w[u * CEPSTRUM_LEN + j] = d[j + 1] as f32;
        }
    }
    w
}

/// The mel-warped cepstrum of a frame from its LPC cepstrum c1..c20: the predictor a1..a16 is
/// recovered from c1..c16 and the cepstrum extended to c64 by the recursion of
/// [`lpc_cepstrum`] (f64), then warped by `w` from [`mel_warp_matrix`] in f32, one input term
/// at a time (four outputs per vector, multiply then add). `tools/lipsync/speaker-model.js`
/// `melCepstrum` does the same operations in the same order, so both give the same values.
///
/// The recursions run on `d_n = n c_n` (exact for n <= 20: an f32 times a small integer), where
/// they need no division: `n a_n = -d_n - sum_{j<n} d_{n-j} a_j` and, past the predictor's order,
/// `d_n = -sum_{j=1..16} a_j d_{n-j}` (the predictor's own recursion). Each sum adds its newest
/// term last, so that one step waits on the previous one for a multiply and an add only, and the
/// extension keeps four partial sums (j mod 4) for the older terms; `c_n = d_n / n` is off that
/// chain.
pub fn mel_cepstrum(cep: &[f32; CEPSTRUM_LEN], w: &[f32]) -> [f32; CEPSTRUM_LEN] {
    let mut d = [0.0f64; MEL_TERMS + 1];
    // The predictor, negated (-a_j), so that the extension's sums need no negation.
    let mut na = [0.0f64; LPC_ORDER + 1];
    for n in 1..=CEPSTRUM_LEN {
        d[n] = n as f64 * cep[n - 1] as f64;
    }
    for n in 1..=LPC_ORDER {
        let mut s = d[n];
        for j in 1..n {
            s -= d[n - j] * na[j];
        }
        na[n] = s * (1.0 / n as f64);
    }
    let mut c = [0.0f32; MEL_TERMS];
    c[..CEPSTRUM_LEN].copy_from_slice(cep);
    for n in CEPSTRUM_LEN + 1..=MEL_TERMS {
        // Terms j = 16..2 in four partial sums (by j mod 4); the newest, j = 1, last.
        let t = |j: usize| na[j] * d[n - j];
        let s0 = ((t(16) + t(12)) + t(8)) + t(4);
        let s1 = ((t(15) + t(11)) + t(7)) + t(3);
        let s2 = ((t(14) + t(10)) + t(6)) + t(2);
        let s3 = (t(13) + t(9)) + t(5);
        d[n] = ((s0 + s1) + (s2 + s3)) + t(1);
        c[n - 1] = (d[n] / n as f64) as f32;
    }
    let w: &[f32; MEL_TERMS * CEPSTRUM_LEN] = match w[..MEL_TERMS * CEPSTRUM_LEN].try_into() {
        Ok(w) => w,
        Err(_) => unreachable!(),
    };
    // Five named accumulators, not an array: at opt-level "s" a loop over an array of vectors
    // is not unrolled, and the array then lives in memory (a load and a store per product).
    let z = F32x4::zero();
    let (mut a0, mut a1, mut a2, mut a3, mut a4) = (z, z, z, z, z);
    for u in 0..MEL_TERMS {
        let cu = F32x4::splat(c[u]);
        let o = u * CEPSTRUM_LEN;
        // SAFETY: o + 20 <= 64 * 20, the length of `w`.
        unsafe {
            a0 = a0.mul_add(F32x4::load_unchecked(w, o), cu);
            a1 = a1.mul_add(F32x4::load_unchecked(w, o + 4), cu);
            a2 = a2.mul_add(F32x4::load_unchecked(w, o + 8), cu);
            a3 = a3.mul_add(F32x4::load_unchecked(w, o + 12), cu);
            a4 = a4.mul_add(F32x4::load_unchecked(w, o + 16), cu);
        }
    }
    let mut out = [0.0f32; CEPSTRUM_LEN];
    for (v, a) in [a0, a1, a2, a3, a4].into_iter().enumerate() {
        a.store(&mut out, 4 * v);
    }
    out
}

/// Autocorrelation r[0..=16] of the windowed frame `w[..512]` (followed by zeros).
///
/// Lags in blocks of eight (0..8, 8..16) share one load of `w[i..i + 4]`; of the eight shifted
/// vectors of one step, the first four are the last four of the previous step, so each step
/// loads five vectors for 32 products. Lag 16 is a plain dot product. Summation order per lag:
/// four lane sums over `i` (step 4), then `(l0 + l1) + (l2 + l3)`.
fn autocorrelation(w: &[f32; FRAME_LEN + WORK_PAD]) -> [f64; LPC_ORDER + 1] {
    let mut r = [0.0f64; LPC_ORDER + 1];
    for k0 in [0, LAG_BLOCK] {
        let z = F32x4::zero();
        let (mut c0, mut c1, mut c2, mut c3, mut c4, mut c5, mut c6, mut c7) =
            (z, z, z, z, z, z, z, z);
        let (mut b0, mut b1, mut b2, mut b3) = (
            F32x4::load(w, k0),
            F32x4::load(w, k0 + 1),
            F32x4::load(w, k0 + 2),
            F32x4::load(w, k0 + 3),
        );
        let mut i = 0;
        while i < FRAME_LEN {
            // SAFETY: i + k0 + 7 + 4 <= 508 + 8 + 11 <= 512 + WORK_PAD, the work length.
            let (a, b4, b5, b6, b7) = unsafe {
                (
                    F32x4::load_unchecked(w, i),
                    F32x4::load_unchecked(w, i + k0 + 4),
                    F32x4::load_unchecked(w, i + k0 + 5),
                    F32x4::load_unchecked(w, i + k0 + 6),
                    F32x4::load_unchecked(w, i + k0 + 7),
                )
            };
            c0 = c0.mul_add(a, b0);
            c1 = c1.mul_add(a, b1);
            c2 = c2.mul_add(a, b2);
            c3 = c3.mul_add(a, b3);
            c4 = c4.mul_add(a, b4);
            c5 = c5.mul_add(a, b5);
            c6 = c6.mul_add(a, b6);
            c7 = c7.mul_add(a, b7);
            (b0, b1, b2, b3) = (b4, b5, b6, b7);
            i += 4;
        }
        for (d, c) in [c0, c1, c2, c3, c4, c5, c6, c7].into_iter().enumerate() {
            r[k0 + d] = c.sum() as f64;
        }
    }
    r[LPC_ORDER] = dot(&w[..FRAME_LEN], &w[LPC_ORDER..LPC_ORDER + FRAME_LEN]) as f64;
    r
}

/// LPC cepstrum c1..c20 from autocorrelation r[0..=16]. Returns zeros for a silent frame
/// (r[0] below 1e-10). The predictor stops at the last stable order if the recursion degenerates.
pub fn lpc_cepstrum(r: &[f64; LPC_ORDER + 1]) -> [f32; CEPSTRUM_LEN] {
    let mut c = [0.0f32; CEPSTRUM_LEN];
    if !(r[0] > 1e-10) {
        return c;
    }
    let a = levinson(r);
    // On d_n = n c_n: d_n = -n a_n - sum_{k} d_k a_{n-k}, no division in the recursion. The
    // older terms go into two partial sums, the newest (d_{n-1} a_1) last, so that one
    // coefficient waits on the one before it for a multiply and a subtraction only.
    let mut d = [0.0f64; CEPSTRUM_LEN + 1];
    for n in 1..=CEPSTRUM_LEN {
        let kmin = if n > LPC_ORDER { n - LPC_ORDER } else { 1 };
        let (mut s0, mut s1) = (0.0, 0.0);
        let mut k = kmin;
        while k + 2 < n {
            s0 += d[k] * a[n - k];
            s1 += d[k + 1] * a[n - k - 1];
            k += 2;
        }
        if k + 1 < n {
            s0 += d[k] * a[n - k];
        }
        let an = if n <= LPC_ORDER { a[n] } else { 0.0 };
        d[n] = (-(n as f64) * an - (s0 + s1)) - d[n - 1] * a[1];
        c[n - 1] = (d[n] / n as f64) as f32;
    }
    c
}

/// Levinson-Durbin: predictor a[0..=16] with a[0] = 1 and A(z) = 1 + sum a_k z^-k.
///
/// The inner sums use two accumulators (even and odd j) so that the f64 additions of one order
/// are not a single dependency chain; the predictor update is done in place, pairwise.
pub fn levinson(r: &[f64; LPC_ORDER + 1]) -> [f64; LPC_ORDER + 1] {
    let mut a = [0.0f64; LPC_ORDER + 1];
    a[0] = 1.0;
    let mut err = r[0] * (1.0 + WHITE_NOISE_CORRECTION);
    for i in 1..=LPC_ORDER {
        let (mut s0, mut s1) = (r[i], 0.0);
        let mut j = 1;
        while j + 1 < i {
            s0 += a[j] * r[i - j];
            s1 += a[j + 1] * r[i - j - 1];
            j += 2;
        }
        if j < i {
            s0 += a[j] * r[i - j];
        }
        let k = -(s0 + s1) / err;
        if !(k.abs() < 1.0) || !(err > 0.0) {
            break;
        }
        for j in 1..=(i - 1) / 2 {
            let (lo, hi) = (a[j], a[i - j]);
            a[j] = lo + k * hi;
            a[i - j] = hi + k * lo;
        }
        if i % 2 == 0 {
            a[i / 2] += k * a[i / 2];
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
    fn mel_warp_of_one_pole_is_exact() {
        // 1 / (1 - p z^-1) with z^-1 -> (z^-1 + a) / (1 + a z^-1) is, up to gain,
        // (1 + a z^-1) / (1 - q z^-1) with q = (p - a) / (1 - p a): c~_n = (q^n - (-a)^n) / n.
        let (p, a) = (0.5f64, 0.42f64);
        let cep: [f32; CEPSTRUM_LEN] =
            core::array::from_fn(|i| (p.powi(i as i32 + 1) / (i + 1) as f64) as f32);
        let got = mel_cepstrum(&cep, &mel_warp_matrix(a));
        let q = (p - a) / (1.0 - p * a);
        for n in 1..=CEPSTRUM_LEN {
            let want = (q.powi(n as i32) - (-a).powi(n as i32)) / n as f64;
            assert!(
                (got[n - 1] as f64 - want).abs() < 1e-6,
                "c~{n}: {} vs {want}",
                got[n - 1]
            );
        }
        // alpha 0 is the identity.
        assert_eq!(mel_cepstrum(&cep, &mel_warp_matrix(0.0)), cep);
    }

    #[test]
    fn silence_gives_zero_cepstrum_and_floor_level() {
        let mut fe = FrontEnd::new(512);
        let mut got = Vec::new();
        fe.process(&[0.0; 1024], |f, _| got.push(*f));
        assert_eq!(got.len(), 2);
        assert_eq!(got[0].cepstrum, [0.0; CEPSTRUM_LEN]);
        assert_eq!(got[0].level_db, -120.0);
    }
}
