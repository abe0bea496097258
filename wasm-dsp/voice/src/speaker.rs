//! The speaker model (weights format v2, the default): a frame becomes a vowel and a mouth
//! through class posteriors instead of the paper's network.
//!
//! - A speaker-independent linear Gaussian classifier over five frames of context (+-2 at a 16 ms
//!   hop) of LPC cepstra minus the speaker's running mean, trained on real speakers' words.
//! - The speaker's five vowels as Gaussians on the centre frame (after enrolment: the enrolment
//!   vowels shifted by the learned sustained-to-in-word difference; without one, the classifier's
//!   own class means), with a covariance pooled from training speakers; their log-likelihood,
//!   weighted, is added to the classifier's.
//! - Mouth: the posterior-weighted blend of the key shapes (lip closure and silence: closed;
//!   other consonants take no shape), gated to closed by the voice-activity gate, smoothed;
//!   `vowel`: the most probable of a i u e o and closed.
//!
//! The trainer and the reference decoder are `tools/lipsync/speaker-model.js`; the byte layout
//! is in `docs/weights-format.md`:
//! ```text
//! 0  4 "VOXW"   4 u16 version (2)   6 u16 classes (8)   8 u16 cepstra (20)  10 u16 context (5)
//! 12 u16 hop (256)  14 u16 LPC order (16)  16 u16 frame length (512)  18 u16 flags (bit 0: enrolled)
//! 20 f32[6*13] key shapes, u8[16] label, f32[12] scalars (see `S_*`), prior_mean[20],
//!    speech_offset[20], w[8*100], b[8], bias[8], chol[20*20] (U with precision = U^T U),
//!    shift[5*20], si_means[5*20], other_means[3*20];
//!    if enrolled: enrol_means[5*20], enrol_mean[20], enrol_frames[1]
//! end u32 CRC-32 of every byte before it
//! ```

use crate::consts::{CEPSTRUM_LEN as D, FRAME_LEN, KEY_CLOSED, KEY_COUNT, LPC_ORDER, MOUTH_LEN};
use crate::error::VoiceError;
use crate::simd::F32x4;
use crate::weights::{check_header, check_length_and_crc, crc32, Reader, MAGIC};
use alloc::vec;
use alloc::vec::Vec;

/// Weights format version of the speaker model.
pub const VERSION: u16 = 2;
/// Classes: a i u e o, lip closure (m b p), other consonants, silence.
pub const CLASSES: usize = 8;
/// Frames of context (the centre and two on each side).
pub const CONTEXT: usize = 5;
/// Hop at 16 kHz.
pub const HOP: usize = 256;
const HALF: usize = (CONTEXT - 1) / 2;
const X: usize = CONTEXT * D;
const LAB: usize = 5;
const CONS: usize = 6;
const SIL: usize = 7;
/// Scalars stored in the file, by index.
pub const SCALARS: usize = 16;
/// Weight of the classifier's log-score.
pub const S_ALPHA: usize = 0;
/// Weight of the enrolment Gaussians' log-likelihood.
pub const S_BETA: usize = 1;
/// The same weight without enrolment (the classifier's own class means as the Gaussians).
pub const S_BETA_NONE: usize = 2;
/// One-pole coefficient of the mouth.
pub const S_SMOOTHING: usize = 3;
/// Gate openness below which `vowel` is closed.
pub const S_VOWEL_GATE: usize = 4;
/// Floor of the running mean's rate per voiced frame.
pub const S_MEAN_RATE: usize = 5;
/// Frames the stored prior mean stands for.
pub const S_PRIOR_WEIGHT: usize = 6;
/// Frames an enrolment mean stands for.
pub const S_ENROL_WEIGHT: usize = 7;
/// Smallest separation (in pooled standard deviations) of two enrolment vowels' means.
pub const S_MIN_SEPARATION: usize = 8;
/// Frames around the centre (1, 3 or 5) whose log-likelihoods under the speaker's Gaussians are
/// averaged.
pub const S_ENROL_FRAMES: usize = 9;
/// All-pass coefficient of the model's features: 0 = the LPC cepstrum itself, otherwise its
/// mel-warped cepstrum ([`crate::frontend::mel_cepstrum`]); at most 0.9 in size.
pub const S_MEL_ALPHA: usize = 10;
/// How far an enrolment moves the classifier's vowel means towards the speaker's (0..=1; used
/// when the file has the adaptation section, flag bit 1). Indices 12..=15 are reserved (zero).
pub const S_MAP_LAMBDA: usize = 11;
/// Header bytes.
pub const HEADER_LEN: usize = 20;
/// Floats after the header of an un-enrolled file.
pub const BODY_FLOATS: usize =
    KEY_COUNT * MOUTH_LEN + SCALARS + 2 * D + CLASSES * X + 2 * CLASSES + D * D + 2 * 5 * D + 3 * D;
/// Floats of the enrolment section.
pub const ENROL_FLOATS: usize = 5 * D + D + 1;
/// Floats of the adaptation section (flag bit 1): Q (X x D) and the vowels' full means (5 x X).
pub const ADAPT_FLOATS: usize = X * D + 5 * X;
/// Header flag: enrolled.
pub const FLAG_ENROLLED: u16 = 1;
/// Header flag: the adaptation section is present.
pub const FLAG_ADAPT: u16 = 2;
/// Share of a vowel's enrolment frames that must lie nearest to its own mean.
pub const MIN_ENROL_SELF: f32 = 0.5;

/// A speaker's enrolment: the raw cepstral means of their five vowels.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeakerEnrol {
    /// Mean cepstrum of each vowel (a i u e o), not normalised.
    pub means: [[f32; D]; 5],
    /// Mean of the five.
    pub mean: [f32; D],
    /// Frames behind them.
    pub frames: f32,
}

/// A loaded speaker model.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeakerModel {
    /// Key shapes a i u e o closed, mm.
    pub keys: [[f32; MOUTH_LEN]; KEY_COUNT],
    /// ASCII label, zero-padded.
    pub label: [u8; 16],
    /// Scalars, by the `S_*` indices.
    pub scalars: [f32; SCALARS],
    /// Speaker mean before any speech.
    pub prior_mean: [f32; D],
    /// Speech mean minus enrolment mean, on average.
    pub speech_offset: [f32; D],
    /// Classifier weights, class-major (CLASSES x X).
    pub w: Vec<f32>,
    /// Classifier biases.
    pub b: [f32; CLASSES],
    /// Per-class bias added after weighting.
    pub bias: [f32; CLASSES],
    /// Upper-triangular U with precision = U^T U, row-major.
    pub chol: Vec<f32>,
    /// Sustained-to-in-word shift per vowel.
    pub shift: [[f32; D]; 5],
    /// The classifier's centre-frame vowel means (relative to the speech mean).
    pub si_means: [[f32; D]; 5],
    /// Centre-frame means of lip closure, consonant and silence (relative to the speech mean).
    pub other_means: [[f32; D]; 3],
    /// The enrolment, if any (means of the model's features).
    pub enrol: Option<SpeakerEnrol>,
    /// Mel-warp matrix for [`S_MEL_ALPHA`] (empty: the features are the LPC cepstrum).
    pub mel: Vec<f32>,
    /// Adaptation section: the precision's column blocks summed, X x D row-major (empty: none).
    pub map_q: Vec<f32>,
    /// Adaptation section: the classifier's vowel means over all context frames, 5 x X.
    pub vowel_means: Vec<f32>,
}

fn u16_at(d: &[u8], p: usize) -> u16 {
    u16::from_le_bytes([d[p], d[p + 1]])
}

/// Byte length of a file with the given flags ([`FLAG_ENROLLED`], [`FLAG_ADAPT`]).
pub fn file_len(flags: u16) -> usize {
    let enrol = if flags & FLAG_ENROLLED != 0 {
        ENROL_FLOATS
    } else {
        0
    };
    let adapt = if flags & FLAG_ADAPT != 0 {
        ADAPT_FLOATS
    } else {
        0
    };
    HEADER_LEN + 16 + 4 * (BODY_FLOATS + adapt + enrol) + 4
}

impl SpeakerModel {
    /// Parses and validates a v2 file (length, magic, version, shapes, CRC-32, finiteness).
    pub fn parse(d: &[u8]) -> Result<SpeakerModel, VoiceError> {
        check_header(d, VERSION)?;
        let want = [CLASSES, D, CONTEXT, HOP, LPC_ORDER, FRAME_LEN];
        if let Some(i) = (0..6).find(|&i| u16_at(d, 6 + 2 * i) as usize != want[i]) {
            return Err(
                VoiceError::SpeakerShape.with_detail(want[i] as u32, u16_at(d, 6 + 2 * i) as u32)
            );
        }
        let flags = u16_at(d, 18) & (FLAG_ENROLLED | FLAG_ADAPT);
        let enrolled = flags & FLAG_ENROLLED != 0;
        check_length_and_crc(d, file_len(flags))?;
        let mut m = SpeakerModel {
            keys: [[0.0; MOUTH_LEN]; KEY_COUNT],
            label: [0; 16],
            scalars: [0.0; SCALARS],
            prior_mean: [0.0; D],
            speech_offset: [0.0; D],
            w: vec![0.0; CLASSES * X],
            b: [0.0; CLASSES],
            bias: [0.0; CLASSES],
            chol: vec![0.0; D * D],
            shift: [[0.0; D]; 5],
            si_means: [[0.0; D]; 5],
            other_means: [[0.0; D]; 3],
            enrol: None,
            mel: Vec::new(),
            map_q: Vec::new(),
            vowel_means: Vec::new(),
        };
        let mut r = Reader { d, p: HEADER_LEN };
        r.read_into(m.keys.as_flattened_mut())?;
        m.label.copy_from_slice(&d[r.p..r.p + 16]);
        r.p += 16;
        r.read_into(&mut m.scalars)?;
        let alpha = m.scalars[S_MEL_ALPHA];
        if !(alpha.abs() <= 0.9) {
            // expected: at most 0.9 (x1000), got: the stored value (x1000, saturated).
            return Err(VoiceError::SpeakerShape
                .with_detail(900, (alpha.abs() * 1000.0).min(u32::MAX as f32) as u32));
        }
        if alpha != 0.0 {
            m.mel = crate::frontend::mel_warp_matrix(alpha as f64);
        }
        r.read_into(&mut m.prior_mean)?;
        r.read_into(&mut m.speech_offset)?;
        r.read_into(&mut m.w)?;
        r.read_into(&mut m.b)?;
        r.read_into(&mut m.bias)?;
        r.read_into(&mut m.chol)?;
        r.read_into(m.shift.as_flattened_mut())?;
        r.read_into(m.si_means.as_flattened_mut())?;
        r.read_into(m.other_means.as_flattened_mut())?;
        if flags & FLAG_ADAPT != 0 {
            m.map_q = vec![0.0; X * D];
            m.vowel_means = vec![0.0; 5 * X];
            r.read_into(&mut m.map_q)?;
            r.read_into(&mut m.vowel_means)?;
        }
        if enrolled {
            let mut e = SpeakerEnrol {
                means: [[0.0; D]; 5],
                mean: [0.0; D],
                frames: 0.0,
            };
            r.read_into(e.means.as_flattened_mut())?;
            r.read_into(&mut e.mean)?;
            let mut f = [0.0f32];
            r.read_into(&mut f)?;
            e.frames = f[0];
            m.enrol = Some(e);
        }
        Ok(m)
    }

    /// Serialises the model (inverse of [`SpeakerModel::parse`]).
    pub fn to_bytes(&self) -> Vec<u8> {
        let flags = if self.enrol.is_some() {
            FLAG_ENROLLED
        } else {
            0
        } | if self.map_q.is_empty() { 0 } else { FLAG_ADAPT };
        let len = file_len(flags);
        let mut out = Vec::with_capacity(len);
        out.extend_from_slice(&MAGIC);
        let flags = flags as usize;
        for v in [
            VERSION as usize,
            CLASSES,
            D,
            CONTEXT,
            HOP,
            LPC_ORDER,
            FRAME_LEN,
            flags,
        ] {
            out.extend_from_slice(&(v as u16).to_le_bytes());
        }
        for x in self.keys.as_flattened() {
            out.extend_from_slice(&x.to_le_bytes());
        }
        out.extend_from_slice(&self.label);
        let mut tail: Vec<f32> = Vec::new();
        tail.extend_from_slice(&self.scalars);
        tail.extend_from_slice(&self.prior_mean);
        tail.extend_from_slice(&self.speech_offset);
        tail.extend_from_slice(&self.w);
        tail.extend_from_slice(&self.b);
        tail.extend_from_slice(&self.bias);
        tail.extend_from_slice(&self.chol);
        tail.extend_from_slice(self.shift.as_flattened());
        tail.extend_from_slice(self.si_means.as_flattened());
        tail.extend_from_slice(self.other_means.as_flattened());
        tail.extend_from_slice(&self.map_q);
        tail.extend_from_slice(&self.vowel_means);
        if let Some(e) = &self.enrol {
            tail.extend_from_slice(e.means.as_flattened());
            tail.extend_from_slice(&e.mean);
            tail.push(e.frames);
        }
        for x in &tail {
            out.extend_from_slice(&x.to_le_bytes());
        }
        let c = crc32(&out);
        out.extend_from_slice(&c.to_le_bytes());
        out
    }

    /// The model's features of a frame from its raw LPC cepstrum.
    pub fn features(&self, cep: &[f32; D]) -> [f32; D] {
        if self.mel.is_empty() {
            *cep
        } else {
            crate::frontend::mel_cepstrum(cep, &self.mel)
        }
    }

    /// The classifier with its vowel means moved `lambda` of the way to the enrolment vowels `rel`
    /// (speaker-mean relative, shifted): with D_k = rel_k - si_means_k in every context frame,
    /// `w_k' = w_k + lambda Q d`, `b_k' = b_k - lambda mu_k . Q d - lambda^2 / 2 d . R d` (R the row
    /// blocks of Q summed). f64, rounded to f32, in the order of `speaker-model.js`
    /// `adaptClassifier`. Returns (w, b).
    pub fn adapt_classifier(&self, rel: &[[f32; D]; 5], lambda: f32) -> (Vec<f32>, [f32; CLASSES]) {
        let mut w = self.w.clone();
        let mut b = self.b;
        let lam = lambda as f64;
        for k in 0..5 {
            let mut d = [0.0f64; D];
            for j in 0..D {
                d[j] = rel[k][j] as f64 - self.si_means[k][j] as f64;
            }
            let mut qd = [0.0f64; X];
            for i in 0..X {
                let mut s = 0.0f64;
                for j in 0..D {
                    s += self.map_q[i * D + j] as f64 * d[j];
                }
                qd[i] = s;
            }
            let mut mu_qd = 0.0f64;
            for i in 0..X {
                mu_qd += self.vowel_means[k * X + i] as f64 * qd[i];
            }
            let mut d_rd = 0.0f64;
            for c in 0..CONTEXT {
                for j in 0..D {
                    d_rd += d[j] * qd[c * D + j];
                }
            }
            for i in 0..X {
                w[k * X + i] = (self.w[k * X + i] as f64 + lam * qd[i]) as f32;
            }
            b[k] = (self.b[k] as f64 - lam * mu_qd - 0.5 * lam * lam * d_rd) as f32;
        }
        (w, b)
    }

    /// The log-score of [`SpeakerState`] as one linear function: `alpha (b_k + w_k . x) + bias_k`
    /// plus `beta` times the enrolment Gaussians' log-likelihood averaged over the `nf` centre
    /// frames, `-1/2 ||U (x_j - mu_k)||^2`. Without the `||U x_j||^2` that every class shares,
    /// that term is linear in `x`: `x_j . P mu_k - 1/2 ||U mu_k||^2` (P = U^T U), so it folds
    /// into the weights of the centre frames and the bias, computed once per state instead of
    /// whitening five frames for eight classes on every frame.
    pub fn fold_scores(
        &self,
        w: &[f32],
        b: &[f32; CLASSES],
        rel: &[[f32; D]; 5],
        beta: f32,
    ) -> (Vec<f32>, [f32; CLASSES]) {
        let alpha = self.scalars[S_ALPHA];
        let nf = (self.scalars[S_ENROL_FRAMES] as usize).clamp(1, CONTEXT) | 1;
        let per_frame = beta / nf as f32;
        let mut wf: Vec<f32> = w.iter().map(|&v| alpha * v).collect();
        let mut bf = [0.0f32; CLASSES];
        for k in 0..CLASSES {
            bf[k] = alpha * b[k] + self.bias[k];
            if beta <= 0.0 {
                continue;
            }
            let mu = if k < 5 {
                &rel[k]
            } else {
                &self.other_means[k - 5]
            };
            // z = U mu; P mu = U^T z; ||U mu||^2 = z . z.
            let z = self.whiten(mu);
            let mut pmu = [0.0f32; D];
            for i in 0..D {
                bf[k] -= 0.5 * beta * z[i] * z[i];
                for j in i..D {
                    pmu[j] += self.chol[i * D + j] * z[i];
                }
            }
            for c in HALF - nf / 2..=HALF + nf / 2 {
                for i in 0..D {
                    wf[k * X + c * D + i] += per_frame * pmu[i];
                }
            }
        }
        (wf, bf)
    }

    /// `U x` for a D-vector.
    #[inline(never)]
    fn whiten(&self, x: &[f32; D]) -> [f32; D] {
        let mut out = [0.0f32; D];
        for i in 0..D {
            let row = &self.chol[i * D..(i + 1) * D];
            let mut s = 0.0f32;
            for j in i..D {
                s += row[j] * x[j];
            }
            out[i] = s;
        }
        out
    }
}

/// One frame in the context ring.
#[derive(Debug, Clone, Copy)]
pub struct RingFrame {
    /// Raw cepstrum.
    pub cep: [f32; D],
    /// Gate openness.
    pub gate: f32,
    /// Index into the analyzer's per-frame side data (features, end).
    pub tag: u64,
}

/// One decision, for the frame at the centre of the ring.
#[derive(Debug, Clone, Copy)]
pub struct Decision {
    /// Smoothed mouth, mm.
    pub mouth: [f32; MOUTH_LEN],
    /// 0..=4 a i u e o, 5 closed.
    pub vowel: usize,
    /// The centre frame's tag.
    pub tag: u64,
    /// Posterior of each class.
    pub post: [f32; CLASSES],
}

/// Streaming state of the speaker model.
#[derive(Debug, Clone)]
pub struct SpeakerState {
    /// The context frames, oldest first from `head` on (a rotating buffer: a new frame replaces
    /// the oldest instead of four frames moving down).
    ring: [RingFrame; CONTEXT],
    head: usize,
    filled: usize,
    /// Current speaker mean (of the model's features).
    pub mean: [f32; D],
    count: f32,
    /// Frames the starting mean stands for.
    pub mean_prior: f32,
    /// Floor of the running mean's rate.
    pub mean_rate: f32,
    /// One-pole coefficient of the mouth.
    pub smoothing: f32,
    /// The whole log-score as one linear function of the stacked, mean-relative context
    /// frames: the classifier in use (the model's, or adapted to the enrolment) times alpha,
    /// plus the enrolment Gaussians' log-likelihood folded in ([`SpeakerModel::fold_scores`]).
    w: Vec<f32>,
    b: [f32; CLASSES],
    mouth: [f32; MOUTH_LEN],
    started: bool,
}

impl SpeakerState {
    /// Fresh state for `m` (its enrolment, if any, or the classifier's own vowel means).
    pub fn new(m: &SpeakerModel) -> Self {
        let mut mean = m.prior_mean;
        let mut rel = m.si_means;
        let mut prior = m.scalars[S_PRIOR_WEIGHT];
        let mut beta = m.scalars[S_BETA_NONE];
        if let Some(e) = &m.enrol {
            for i in 0..D {
                mean[i] = e.mean[i] + m.speech_offset[i];
            }
            for v in 0..5 {
                for i in 0..D {
                    rel[v][i] = e.means[v][i] + m.shift[v][i] - mean[i];
                }
            }
            prior = m.scalars[S_ENROL_WEIGHT];
            beta = m.scalars[S_BETA];
        }
        let lambda = m.scalars[S_MAP_LAMBDA];
        let (w, b) = if m.enrol.is_some() && lambda > 0.0 && !m.map_q.is_empty() {
            m.adapt_classifier(&rel, lambda)
        } else {
            (m.w.clone(), m.b)
        };
        let (w, b) = m.fold_scores(&w, &b, &rel, beta);
        SpeakerState {
            ring: [RingFrame {
                cep: [0.0; D],
                gate: 0.0,
                tag: 0,
            }; CONTEXT],
            head: 0,
            filled: 0,
            mean,
            count: prior.max(1.0),
            mean_prior: prior.max(1.0),
            mean_rate: m.scalars[S_MEAN_RATE],
            smoothing: m.scalars[S_SMOOTHING],
            w,
            b,
            mouth: m.keys[KEY_CLOSED],
            started: false,
        }
    }

    /// Sets how many frames the current mean stands for.
    pub fn set_mean_weight(&mut self, frames: f32) {
        self.mean_prior = frames.clamp(1.0, 1.0e6);
        self.count = self.mean_prior;
    }

    /// Clears the signal history (ring, smoothing); the mean and the Gaussians stay.
    pub fn reset_signal(&mut self) {
        self.filled = 0;
        self.head = 0;
        self.started = false;
    }

    /// Log-scores of the centre frame, up to a constant shared by every class (which no
    /// posterior, decision or mouth depends on): `b + W (x - mean)` over the five context frames,
    /// four lanes per class, 8 x 100 products.
    #[inline(never)]
    fn scores(&self) -> [f32; CLASSES] {
        let w = &self.w[..CLASSES * X];
        // Eight named accumulators, not an array (which opt-level "s" would keep in memory).
        let z = F32x4::zero();
        let (mut a0, mut a1, mut a2, mut a3) = (z, z, z, z);
        let (mut a4, mut a5, mut a6, mut a7) = (z, z, z, z);
        let mut i = 0;
        while i < X {
            // x = (context frame i / D) - mean, four values at a time, as it is used.
            let (c, j) = (i / D, i % D);
            let xv = F32x4::load(&self.frame(c).cep, j).sub(F32x4::load(&self.mean, j));
            // SAFETY: k * X + i + 4 <= CLASSES * X = w.len() for k < 8 (i < X, X % 4 == 0).
            unsafe {
                a0 = a0.mul_add(F32x4::load_unchecked(w, i), xv);
                a1 = a1.mul_add(F32x4::load_unchecked(w, X + i), xv);
                a2 = a2.mul_add(F32x4::load_unchecked(w, 2 * X + i), xv);
                a3 = a3.mul_add(F32x4::load_unchecked(w, 3 * X + i), xv);
                a4 = a4.mul_add(F32x4::load_unchecked(w, 4 * X + i), xv);
                a5 = a5.mul_add(F32x4::load_unchecked(w, 5 * X + i), xv);
                a6 = a6.mul_add(F32x4::load_unchecked(w, 6 * X + i), xv);
                a7 = a7.mul_add(F32x4::load_unchecked(w, 7 * X + i), xv);
            }
            i += 4;
        }
        let lo = F32x4::sums4(a0, a1, a2, a3).to_array();
        let hi = F32x4::sums4(a4, a5, a6, a7).to_array();
        let mut s = [0.0f32; CLASSES];
        for k in 0..CLASSES {
            s[k] = self.b[k] + if k < 4 { lo[k] } else { hi[k - 4] };
        }
        s
    }

    /// Context frame `c` (0 the oldest) of a full ring.
    #[inline(always)]
    fn frame(&self, c: usize) -> &RingFrame {
        &self.ring[(self.head + c) % CONTEXT]
    }

    /// Takes the next frame; returns the decision for the frame two hops earlier.
    pub fn push(&mut self, m: &SpeakerModel, f: RingFrame) -> Option<Decision> {
        let f = RingFrame {
            cep: m.features(&f.cep),
            ..f
        };
        if self.filled == 0 {
            for i in 0..HALF {
                self.ring[i] = f;
            }
            self.filled = HALF;
        }
        if self.filled < CONTEXT {
            self.ring[self.filled] = f;
            self.filled += 1;
        } else {
            self.ring[self.head] = f;
            self.head = (self.head + 1) % CONTEXT;
        }
        if self.filled < CONTEXT {
            return None;
        }
        let centre = (self.head + HALF) % CONTEXT;
        let (gate, tag) = (self.ring[centre].gate, self.ring[centre].tag);
        let s = self.scores();
        let mut top = s[0];
        for &v in &s[1..] {
            top = top.max(v);
        }
        let mut p = [0.0f32; CLASSES];
        let mut z = 0.0f32;
        for k in 0..CLASSES {
            p[k] = crate::mathf::expf(s[k] - top);
            z += p[k];
        }
        let raw = p;
        for v in p.iter_mut() {
            *v /= z;
        }
        let closed = m.keys[KEY_CLOSED];
        // The blend renormalises consonants away over the other classes' own exponentials (not
        // by 1 - p_cons, which is ~0 on a frame that is surely a consonant).
        let mut top_other = f32::NEG_INFINITY;
        for k in 0..CLASSES {
            if k != CONS {
                top_other = top_other.max(s[k]);
            }
        }
        let mut e = [0.0f32; CLASSES];
        let mut z_other = 0.0f32;
        for k in 0..CLASSES {
            if k != CONS {
                // Unless the consonant class is the top one, these are the exponentials above.
                e[k] = if top_other == top {
                    raw[k]
                } else {
                    crate::mathf::expf(s[k] - top_other)
                };
                z_other += e[k];
            }
        }
        if !self.started {
            self.mouth = closed;
            self.started = true;
        }
        for j in 0..MOUTH_LEN {
            let mut v = (e[LAB] + e[SIL]) * closed[j];
            for k in 0..5 {
                v += e[k] * m.keys[k][j];
            }
            let target = closed[j] + gate * (v / z_other - closed[j]);
            self.mouth[j] += self.smoothing * (target - self.mouth[j]);
        }
        let mut best = KEY_CLOSED;
        let mut best_p = p[LAB] + p[SIL];
        for k in 0..5 {
            if p[k] > best_p {
                best = k;
                best_p = p[k];
            }
        }
        let vowel = if gate < m.scalars[S_VOWEL_GATE] {
            KEY_CLOSED
        } else {
            best
        };
        if gate >= 0.5 && p[SIL] + p[LAB] < 0.5 && self.mean_rate > 0.0 {
            self.count += 1.0;
            let rate = (1.0 / self.count).max(self.mean_rate);
            for i in 0..D {
                self.mean[i] += rate * (self.ring[centre].cep[i] - self.mean[i]);
            }
        }
        Some(Decision {
            mouth: self.mouth,
            vowel,
            tag,
            post: p,
        })
    }
}

/// Builds an enrolment from each vowel's frames (raw cepstra) and checks that the five are
/// separable: every vowel's frames must mostly lie nearest its own mean (pooled covariance),
/// and no two means may be closer than `S_MIN_SEPARATION` standard deviations. On failure the
/// error names the vowel to redo (detail: expected = that vowel, got = the vowel it resembles).
/// Returns the enrolment and, per vowel, (separation to the nearest other, self share).
pub fn enrol(
    m: &SpeakerModel,
    raw: [&[[f32; D]]; 5],
) -> Result<(SpeakerEnrol, [(f32, f32); 5]), VoiceError> {
    let feats: [Vec<[f32; D]>; 5] =
        core::array::from_fn(|v| raw[v].iter().map(|c| m.features(c)).collect());
    let frames: [&[[f32; D]]; 5] = core::array::from_fn(|v| feats[v].as_slice());
    let mut e = SpeakerEnrol {
        means: [[0.0; D]; 5],
        mean: [0.0; D],
        frames: 0.0,
    };
    for v in 0..5 {
        let n = frames[v].len().max(1) as f32;
        for c in frames[v] {
            for i in 0..D {
                e.means[v][i] += c[i] / n;
            }
        }
        for i in 0..D {
            e.mean[i] += e.means[v][i] / 5.0;
        }
        e.frames += frames[v].len() as f32;
    }
    let u: [[f32; D]; 5] = core::array::from_fn(|v| m.whiten(&e.means[v]));
    let mut stats = [(0.0f32, 0.0f32); 5];
    let mut worst: Option<(f32, usize, usize)> = None;
    for v in 0..5 {
        // Nearest other mean.
        let mut sep = f32::INFINITY;
        let mut near = v;
        for o in 0..5 {
            if o == v {
                continue;
            }
            let d: f32 = (0..D)
                .map(|i| (u[v][i] - u[o][i]) * (u[v][i] - u[o][i]))
                .sum();
            let d = crate::mathf::sqrtf(d);
            if d < sep {
                sep = d;
                near = o;
            }
        }
        // Share of the vowel's frames nearest its own mean, and the most common other.
        let mut own = 0usize;
        let mut other = [0usize; 5];
        for c in frames[v] {
            let z = m.whiten(c);
            let mut best = 0;
            let mut best_d = f32::INFINITY;
            for o in 0..5 {
                let d: f32 = (0..D).map(|i| (z[i] - u[o][i]) * (z[i] - u[o][i])).sum();
                if d < best_d {
                    best_d = d;
                    best = o;
                }
            }
            if best == v {
                own += 1;
            } else {
                other[best] += 1;
            }
        }
        let share = own as f32 / frames[v].len().max(1) as f32;
        stats[v] = (sep, share);
        let confused = (0..5).max_by_key(|&o| other[o]).unwrap_or(near);
        let bad = if share < MIN_ENROL_SELF {
            Some((share, v, if other[confused] > 0 { confused } else { near }))
        } else if sep < m.scalars[S_MIN_SEPARATION] {
            // Ranked after every vowel whose own frames fail (those are the ones to redo).
            Some((
                MIN_ENROL_SELF + sep / m.scalars[S_MIN_SEPARATION].max(1e-6),
                v,
                near,
            ))
        } else {
            None
        };
        if let Some(b) = bad {
            if worst.is_none_or(|w| b.0 < w.0) {
                worst = Some(b);
            }
        }
    }
    if let Some((_, v, o)) = worst {
        return Err(VoiceError::EnrolConfused.with_detail(v as u32, o as u32));
    }
    Ok((e, stats))
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) fn sample(enrolled: bool) -> SpeakerModel {
        let mut chol = vec![0.0; D * D];
        for i in 0..D {
            chol[i * D + i] = 1.0;
        }
        let mut m = SpeakerModel {
            keys: [[0.0; MOUTH_LEN]; KEY_COUNT],
            label: *b"speaker-test\0\0\0\0",
            scalars: [
                1.0,
                1.0,
                0.0,
                0.8,
                0.5,
                1.0 / 300.0,
                50.0,
                300.0,
                1.0,
                1.0,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
            ],
            prior_mean: [0.0; D],
            speech_offset: [0.0; D],
            w: vec![0.0; CLASSES * X],
            b: [0.0; CLASSES],
            bias: [0.0; CLASSES],
            chol,
            shift: [[0.0; D]; 5],
            si_means: [[0.0; D]; 5],
            other_means: [[0.0; D]; 3],
            enrol: None,
            mel: Vec::new(),
            map_q: Vec::new(),
            vowel_means: Vec::new(),
        };
        m.keys[0][12] = -10.0;
        if enrolled {
            let mut e = SpeakerEnrol {
                means: [[0.0; D]; 5],
                mean: [0.0; D],
                frames: 40.0,
            };
            for v in 0..5 {
                e.means[v][v] = 3.0;
                e.mean[v] = 0.6;
            }
            m.enrol = Some(e);
        }
        m
    }

    #[test]
    fn round_trip_and_typed_errors() {
        for enrolled in [false, true] {
            let m = sample(enrolled);
            let d = m.to_bytes();
            assert_eq!(d.len(), file_len(enrolled as u16));
            assert_eq!(SpeakerModel::parse(&d).unwrap(), m);
            for n in 0..d.len() {
                assert!(SpeakerModel::parse(&d[..n]).is_err(), "length {n}");
            }
            let mut bad = d.clone();
            bad[40] ^= 1;
            assert_eq!(SpeakerModel::parse(&bad), Err(VoiceError::WeightsChecksum));
            let mut bad = d.clone();
            bad[10] = 7;
            assert_eq!(SpeakerModel::parse(&bad), Err(VoiceError::SpeakerShape));
            assert_eq!(crate::error::last_detail(), (5, 7));
        }
        // A mel-warped model: the matrix comes back from the stored coefficient; one out of
        // range is refused with its value.
        let mut m = sample(true);
        m.scalars[S_MEL_ALPHA] = 0.42;
        m.mel = crate::frontend::mel_warp_matrix(0.42f32 as f64);
        assert_eq!(SpeakerModel::parse(&m.to_bytes()).unwrap(), m);
        m.scalars[S_MEL_ALPHA] = 1.5;
        assert_eq!(
            SpeakerModel::parse(&m.to_bytes()),
            Err(VoiceError::SpeakerShape)
        );
        assert_eq!(crate::error::last_detail(), (900, 1500));
    }

    #[test]
    fn folded_scores_are_the_classifier_plus_the_gaussians_up_to_one_constant() {
        // A full upper-triangular U, a classifier, biases and three centre frames: the folded
        // linear score minus the definition (alpha (b + w x) + bias - beta/(2 nf) sum_j
        // ||U (x_j - mu_k)||^2) is the same for every class, on every frame.
        let mut m = sample(true);
        m.scalars[S_ALPHA] = 0.7;
        m.scalars[S_BETA] = 1.3;
        m.scalars[S_ENROL_FRAMES] = 3.0;
        for i in 0..D {
            for j in i..D {
                m.chol[i * D + j] = if i == j {
                    1.0 + 0.05 * i as f32
                } else {
                    0.02 * ((i + 2 * j) % 5) as f32 - 0.04
                };
            }
        }
        m.w = (0..CLASSES * X)
            .map(|n| ((n * 13) % 17) as f32 * 0.01 - 0.08)
            .collect();
        m.b = core::array::from_fn(|k| 0.3 * k as f32 - 1.0);
        m.bias = core::array::from_fn(|k| if k == LAB { -5.0 } else { 0.1 * k as f32 });
        m.other_means =
            core::array::from_fn(|k| core::array::from_fn(|j| 0.1 * ((k + j) % 3) as f32));
        let mut st = SpeakerState::new(&m);
        for t in 0..CONTEXT + 3 {
            let cep: [f32; D] = core::array::from_fn(|i| ((t * 7 + i * 3) % 11) as f32 * 0.2 - 1.0);
            st.push(
                &m,
                RingFrame {
                    cep,
                    gate: 1.0,
                    tag: t as u64,
                },
            );
            if st.filled < CONTEXT {
                continue;
            }
            let got = st.scores();
            let mean = st.mean;
            let rel: [[f32; D]; 5] = core::array::from_fn(|v| {
                core::array::from_fn(|i| {
                    m.enrol.as_ref().unwrap().means[v][i] + m.shift[v][i]
                        - (m.enrol.as_ref().unwrap().mean[i] + m.speech_offset[i])
                })
            });
            let want: Vec<f64> = (0..CLASSES)
                .map(|k| {
                    let mut v = m.b[k] as f64;
                    for c in 0..CONTEXT {
                        for i in 0..D {
                            v += m.w[k * X + c * D + i] as f64
                                * (st.frame(c).cep[i] - mean[i]) as f64;
                        }
                    }
                    let mut s = 0.7 * v + m.bias[k] as f64;
                    let mu = if k < 5 { rel[k] } else { m.other_means[k - 5] };
                    for j in HALF - 1..=HALF + 1 {
                        let d: [f32; D] =
                            core::array::from_fn(|i| st.frame(j).cep[i] - mean[i] - mu[i]);
                        let z = m.whiten(&d);
                        s -= 1.3 / 6.0 * z.iter().map(|v| (*v as f64) * (*v as f64)).sum::<f64>();
                    }
                    s
                })
                .collect();
            let offset = got[0] as f64 - want[0];
            for k in 1..CLASSES {
                let e = got[k] as f64 - want[k] - offset;
                assert!(
                    e.abs() < 1e-3 * (1.0 + want[k].abs()),
                    "frame {t} class {k}: off by {e}"
                );
            }
        }
    }

    #[test]
    fn adapted_classifier_is_the_gaussian_classifier_of_the_moved_means() {
        // With precision P = I: w_k = mu_k, b_k = -|mu_k|^2 / 2, Q[i][j] = 1 where i % D == j.
        let mut m = sample(false);
        m.vowel_means = (0..5 * X)
            .map(|i| ((i * 7) % 11) as f32 * 0.1 - 0.5)
            .collect();
        for k in 0..5 {
            let mu = &m.vowel_means[k * X..(k + 1) * X];
            m.w[k * X..(k + 1) * X].copy_from_slice(mu);
            m.b[k] = -0.5 * mu.iter().map(|v| v * v).sum::<f32>();
            for j in 0..D {
                m.si_means[k][j] = mu[2 * D + j];
            }
        }
        m.map_q = (0..X * D)
            .map(|n| if (n / D) % D == n % D { 1.0 } else { 0.0 })
            .collect();
        let rel: [[f32; D]; 5] =
            core::array::from_fn(|k| core::array::from_fn(|j| (k as f32 - j as f32) * 0.05));
        let (w, b) = m.adapt_classifier(&rel, 0.4);
        for k in 0..5 {
            let moved: Vec<f32> = (0..X)
                .map(|i| m.vowel_means[k * X + i] + 0.4 * (rel[k][i % D] - m.si_means[k][i % D]))
                .collect();
            for i in 0..X {
                assert!((w[k * X + i] - moved[i]).abs() < 1e-5, "w[{k}][{i}]");
            }
            let want = -0.5 * moved.iter().map(|v| v * v).sum::<f32>();
            assert!((b[k] - want).abs() < 1e-4, "b[{k}]: {} vs {want}", b[k]);
        }
        // Classes other than the vowels keep theirs; lambda 0 changes nothing.
        assert_eq!(&w[5 * X..], &m.w[5 * X..]);
        assert_eq!(m.adapt_classifier(&rel, 0.0), (m.w.clone(), m.b));
        // The section survives a round trip, enrolled or not, and sets flag bit 1.
        for enrolled in [false, true] {
            let mut mm = m.clone();
            mm.enrol = sample(true).enrol.filter(|_| enrolled);
            let d = mm.to_bytes();
            assert_eq!(d.len(), file_len(FLAG_ADAPT | enrolled as u16));
            assert_eq!(d[18] & 2, 2);
            assert_eq!(SpeakerModel::parse(&d).unwrap(), mm);
        }
    }

    #[test]
    fn enrolment_gaussians_decide_and_confused_takes_are_refused() {
        let m = sample(false);
        let frames: Vec<Vec<[f32; D]>> = (0..5)
            .map(|v| {
                (0..10)
                    .map(|j| {
                        let mut c = [0.0; D];
                        c[v] = 3.0 + 0.01 * j as f32;
                        c
                    })
                    .collect()
            })
            .collect();
        let refs: [&[[f32; D]]; 5] = core::array::from_fn(|v| frames[v].as_slice());
        let (e, stats) = enrol(&m, refs).unwrap();
        assert!(stats.iter().all(|s| s.1 == 1.0 && s.0 > 4.0));
        let mut me = m.clone();
        me.enrol = Some(e);
        let mut st = SpeakerState::new(&me);
        st.mean_rate = 0.0;
        // Frames of vowel 3 (e) with the gate open: after two frames of look-ahead, e comes out.
        let mut c = me.enrol.as_ref().unwrap().means[3];
        c[3] += 0.1;
        let mut out = None;
        for t in 0..5 {
            out = st
                .push(
                    &me,
                    RingFrame {
                        cep: c,
                        gate: 1.0,
                        tag: t,
                    },
                )
                .or(out);
        }
        let d = out.unwrap();
        assert_eq!(d.vowel, 3);
        assert_eq!(d.tag, 2);
        // A take whose u is another a: refused, naming u (2) and a (0).
        let refs: [&[[f32; D]]; 5] = [&frames[0], &frames[1], &frames[0], &frames[3], &frames[4]];
        assert_eq!(enrol(&m, refs).map(|_| ()), Err(VoiceError::EnrolConfused));
        assert_eq!(crate::error::last_detail(), (2, 0));
    }
}
