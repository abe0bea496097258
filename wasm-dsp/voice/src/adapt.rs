//! Speaker adaptation as in the paper: the new user utters a, i, u, e, o; every stored weight set is
//! run on those frames (each normalised by the user's own cepstral mean) and the set whose outputs
//! come closest to the five key shapes wins. Optionally the winner is fine-tuned on the enrolment
//! frames for a few Adam steps.
//!
//! Adaptation drives the analyzer from outside, through its public interface: an [`Enrolment`]
//! is the [`FrameObserver`] given to [`Analyzer::push_observed`], and [`Enrolment::finish`]
//! installs its result with [`Analyzer::set_active`] (or [`Analyzer::set_speaker_enrol`]). The
//! analyzer does not depend on this module.

use crate::analyzer::{nearest_key, Analyzer, FrameObserver};
use crate::consts::{CEPSTRUM_LEN, KEY_COUNT, MOUTH_LEN};
use crate::error::VoiceError;
use crate::mathf::sqrtf;
use crate::mlp::{Adam, Grad, Net};
use alloc::vec::Vec;

/// Voiced frames needed per vowel after trimming.
pub const MIN_ENROL_FRAMES: usize = 4;
/// Unvoiced frames that end an automatic segment.
pub const SEGMENT_GAP_FRAMES: u64 = 4;
/// Gate openness for a frame to be captured.
pub const CAPTURE_GATE: f32 = 0.9;
/// Most voiced frames kept.
pub const MAX_ENROL_FRAMES: usize = 4096;
/// Layout of [`Enrolment::result`]: chosen set, its RMS error (mm), RMS per vowel x5, frames per
/// vowel x5, frame accuracy per vowel x5, RMS after fine-tuning, then the RMS of every set.
pub const RESULT_HEAD: usize = 18;

#[derive(Debug, Clone, Copy, PartialEq)]
enum Mode {
    Off,
    Vowel(u8),
    Auto,
}

#[derive(Debug, Clone)]
struct Captured {
    cep: [f32; CEPSTRUM_LEN],
    label: u32,
}

/// Enrolment capture state and the last result. Feed it the analyzer's frames by passing it to
/// [`Analyzer::push_observed`]; it keeps those it is asked to capture (see [`Enrolment::begin`]).
#[derive(Debug, Clone)]
pub struct Enrolment {
    mode: Mode,
    frames: Vec<Captured>,
    last_voiced: Option<u64>,
    segment: u32,
    auto: bool,
    /// Frames per 32 ms (2 at the speaker model's 16 ms hop): the frame-count rules scale by it.
    scale: usize,
    /// Result of the last [`finish`], laid out as described at [`RESULT_HEAD`].
    pub result: Vec<f32>,
}

impl Default for Enrolment {
    fn default() -> Self {
        Enrolment {
            mode: Mode::Off,
            frames: Vec::new(),
            last_voiced: None,
            segment: 0,
            auto: false,
            scale: 1,
            result: Vec::new(),
        }
    }
}

impl Enrolment {
    /// Sets the frames per 32 ms (1 or 2) that the segment and trimming rules count in: 2 once a
    /// speaker model (16 ms frames) has been loaded into the analyzer this enrolment observes.
    pub fn set_scale(&mut self, scale: usize) {
        self.scale = scale.max(1);
    }

    /// Starts capturing: `vowel` 0..=4 captures frames for that vowel (dropping earlier frames of it,
    /// so a vowel can be retried); -2 captures one recording of all five vowels separated by silence
    /// (segmented automatically; clears everything); -1 stops capturing.
    pub fn begin(&mut self, vowel: i32) -> Result<(), VoiceError> {
        match vowel {
            -1 => self.mode = Mode::Off,
            -2 => {
                self.frames.clear();
                self.mode = Mode::Auto;
                self.last_voiced = None;
                self.segment = 0;
                self.auto = true;
            }
            0..=4 => {
                if self.auto {
                    self.frames.clear();
                    self.auto = false;
                }
                self.frames.retain(|f| f.label != vowel as u32);
                self.mode = Mode::Vowel(vowel as u8);
            }
            _ => return Err(VoiceError::VowelIndex.with_detail(4, vowel as u32)),
        }
        Ok(())
    }

    /// Voiced frames captured so far for `vowel` (in per-vowel mode) or in total (auto mode).
    pub fn count(&self, vowel: i32) -> usize {
        match self.auto {
            true => self.frames.len(),
            _ => self
                .frames
                .iter()
                .filter(|f| f.label as i32 == vowel)
                .count(),
        }
    }

    /// Takes one analysed frame (number since reset, cepstrum, gate openness) if capturing.
    pub fn capture(&mut self, index: u64, cep: &[f32; CEPSTRUM_LEN], gate: f32) {
        if self.mode == Mode::Off || gate < CAPTURE_GATE || self.frames.len() >= MAX_ENROL_FRAMES {
            return;
        }
        let label = match self.mode {
            Mode::Vowel(v) => v as u32,
            _ => {
                if let Some(last) = self.last_voiced {
                    if index - last > SEGMENT_GAP_FRAMES * self.scale as u64 {
                        self.segment += 1;
                    }
                }
                self.last_voiced = Some(index);
                self.segment
            }
        };
        self.frames.push(Captured { cep: *cep, label });
    }

    /// Finds the five vowels (a i u e o) among the captured frames, trimmed of transitions;
    /// returns (first index, count) of each in `self.frames`.
    #[inline(never)]
    fn vowels(&self) -> Result<[(usize, usize); 5], VoiceError> {
        let mut chosen = [(0usize, 0usize); 5];
        if self.auto {
            // Segments carry increasing labels: find the five longest runs of >= 3 frames.
            let mut found = 0u32;
            let mut i = 0;
            while i < self.frames.len() {
                let label = self.frames[i].label;
                let mut j = i;
                while j < self.frames.len() && self.frames[j].label == label {
                    j += 1;
                }
                let run = (i, j - i);
                if run.1 >= 3 * self.scale {
                    found += 1;
                    // Insert into the five longest kept so far (earlier wins ties).
                    let mut k = 5;
                    while k > 0 && chosen[k - 1].1 < run.1 {
                        k -= 1;
                    }
                    if k < 5 {
                        let mut m = 4;
                        while m > k {
                            chosen[m] = chosen[m - 1];
                            m -= 1;
                        }
                        chosen[k] = run;
                    }
                }
                i = j;
            }
            if found < 5 {
                return Err(VoiceError::EnrolSegments.with_detail(5, found));
            }
            // Back to time order.
            for a in 1..5 {
                let mut b = a;
                while b > 0 && chosen[b - 1].0 > chosen[b].0 {
                    chosen.swap(b - 1, b);
                    b -= 1;
                }
            }
        } else {
            // Per-vowel capture: each vowel's frames are contiguous (a retry replaces them).
            for (i, f) in self.frames.iter().enumerate() {
                let v = f.label as usize;
                if v < 5 {
                    if chosen[v].1 == 0 {
                        chosen[v].0 = i;
                    }
                    chosen[v].1 += 1;
                }
            }
        }
        for (v, c) in chosen.iter_mut().enumerate() {
            let k = self.scale;
            if c.1 >= 8 * k {
                *c = (c.0 + 2 * k, c.1 - 4 * k);
            }
            if c.1 < MIN_ENROL_FRAMES * k {
                return Err(
                    VoiceError::EnrolFrames.with_detail((MIN_ENROL_FRAMES * k) as u32, v as u32)
                );
            }
        }
        Ok(chosen)
    }
}

type Cep = [f32; CEPSTRUM_LEN];

/// Mean squared error (mm^2 per parameter) and nearest-key accuracy of `net` on one vowel's frames.
#[inline(never)]
fn vowel_fit(
    net: &Net,
    frames: &[Captured],
    mean: &Cep,
    keys: &[[f32; MOUTH_LEN]; KEY_COUNT],
    v: usize,
) -> (f32, f32) {
    let mut mse = 0.0f32;
    let mut acc = 0.0f32;
    for c in frames {
        let m = net.mouth(&minus(&c.cep, mean));
        let mut d = 0.0f32;
        for k in 0..MOUTH_LEN {
            d += (m[k] - keys[v][k]) * (m[k] - keys[v][k]);
        }
        mse += d / MOUTH_LEN as f32;
        if nearest_key(&m, keys) == v {
            acc += 1.0;
        }
    }
    let n = frames.len().max(1) as f32;
    (mse / n, acc / n)
}

#[inline(never)]
fn minus(c: &Cep, mean: &Cep) -> Cep {
    let mut x = [0.0f32; CEPSTRUM_LEN];
    for i in 0..CEPSTRUM_LEN {
        x[i] = c[i] - mean[i];
    }
    x
}

/// Per-vowel (mse, accuracy) of `net`.
#[inline(never)]
fn fit(
    net: &Net,
    frames: &[Captured],
    ranges: &[(usize, usize); 5],
    mean: &Cep,
    keys: &[[f32; MOUTH_LEN]; KEY_COUNT],
) -> ([f32; 5], [f32; 5]) {
    let mut mse = [0.0f32; 5];
    let mut acc = [0.0f32; 5];
    for v in 0..5 {
        let (a, n) = ranges[v];
        (mse[v], acc[v]) = vowel_fit(net, &frames[a..a + n], mean, keys, v);
    }
    (mse, acc)
}

/// Adds the gradient over one vowel's frames, weighted by `w`, to `g`.
#[inline(never)]
fn vowel_grad(
    net: &Net,
    frames: &[Captured],
    mean: &Cep,
    target: &[f32; MOUTH_LEN],
    w: f32,
    g: &mut Grad,
) {
    let mut gv = Grad::zero();
    for c in frames {
        net.accumulate_grad(&net.scale_input(&minus(&c.cep, mean)), target, &mut gv);
    }
    g.add_scaled(&gv, w);
}

#[inline(never)]
fn mean_rms(mse: &[f32; 5]) -> f32 {
    sqrtf((mse[0] + mse[1] + mse[2] + mse[3] + mse[4]) / 5.0)
}

impl FrameObserver for Enrolment {
    #[inline]
    fn observe(&mut self, index: u64, cepstrum: &[f32; CEPSTRUM_LEN], gate: f32) {
        self.capture(index, cepstrum, gate);
    }
}

impl Enrolment {
    /// Ends enrolment with the speaker model loaded in `an`: the five vowels' frames become the
    /// speaker's Gaussians (refused with `ERR_ENROL_CONFUSED` when two are not separable).
    /// `result`: [0] 0 (one model), [1] the smallest separation, [2..7] each vowel's separation
    /// from its nearest other (pooled standard deviations), [7..12] frames per vowel, [12..17]
    /// share of each vowel's frames nearest its own mean, [17] 0.
    pub fn finish_speaker(&mut self, an: &mut Analyzer) -> Result<usize, VoiceError> {
        let ranges = self.vowels()?;
        let (model, _) = an.speaker().ok_or(VoiceError::NoWeights)?;
        let mut cep: [Vec<Cep>; 5] = Default::default();
        for v in 0..5 {
            let (a, n) = ranges[v];
            cep[v] = self.frames[a..a + n].iter().map(|c| c.cep).collect();
        }
        let refs: [&[Cep]; 5] = core::array::from_fn(|v| cep[v].as_slice());
        let (e, stats) = crate::speaker::enrol(model, refs)?;
        let mut result = alloc::vec![0.0f32; RESULT_HEAD];
        result[1] = stats.iter().map(|s| s.0).fold(f32::INFINITY, f32::min);
        for v in 0..5 {
            result[2 + v] = stats[v].0;
            result[7 + v] = ranges[v].1 as f32;
            result[12 + v] = stats[v].1;
        }
        self.result = result;
        an.set_speaker_enrol(Some(e));
        Ok(0)
    }

    /// Ends enrolment with the bank loaded in `an`: picks the best stored set for the captured
    /// vowels, sets the speaker mean to the enrolment mean, fine-tunes for `finetune_steps`
    /// full-batch Adam steps (0 = none), installs the result in the analyzer and fills `result`.
    /// Returns the chosen set index.
    pub fn finish(&mut self, an: &mut Analyzer, finetune_steps: u32) -> Result<usize, VoiceError> {
        let ranges = self.vowels()?;
        let frames = &self.frames;
        let bank = an.bank().ok_or(VoiceError::NoWeights)?;
        let keys = bank.keys;
        let mut mean = [0.0f32; CEPSTRUM_LEN];
        let mut weight = 0.0f32;
        for &(a, n) in &ranges {
            let w = 1.0 / (5.0 * n as f32);
            weight += n as f32;
            for c in &frames[a..a + n] {
                for i in 0..CEPSTRUM_LEN {
                    mean[i] += w * c.cep[i];
                }
            }
        }
        let mut result = Vec::with_capacity(RESULT_HEAD + bank.sets.len());
        result.resize(RESULT_HEAD, 0.0);
        let mut best = 0;
        for (si, net) in bank.sets.iter().enumerate() {
            let rms = mean_rms(&fit(net, frames, &ranges, &mean, &keys).0);
            if si == 0 || rms < result[RESULT_HEAD + best] {
                best = si;
            }
            result.push(rms);
        }
        let mut net = bank.sets[best].clone();
        let (mse, acc) = fit(&net, frames, &ranges, &mean, &keys);
        if finetune_steps > 0 {
            let mut opt = Adam::new(2e-3, 0.0);
            let mut targets = [[0.0f32; MOUTH_LEN]; 5];
            for v in 0..5 {
                targets[v] = net.target_raw(&keys[v]);
            }
            for _ in 0..finetune_steps {
                let mut g = Grad::zero();
                for v in 0..5 {
                    let (a, n) = ranges[v];
                    vowel_grad(
                        &net,
                        &frames[a..a + n],
                        &mean,
                        &targets[v],
                        1.0 / (5.0 * n as f32),
                        &mut g,
                    );
                }
                opt.step(&mut net, &g);
            }
        }
        let after = mean_rms(&fit(&net, frames, &ranges, &mean, &keys).0);
        result[0] = best as f32;
        result[1] = result[RESULT_HEAD + best];
        for v in 0..5 {
            result[2 + v] = sqrtf(mse[v]);
            result[7 + v] = ranges[v].1 as f32;
            result[12 + v] = acc[v];
        }
        result[17] = after;
        self.result = result;
        an.set_active(net, best, mean, weight);
        Ok(best)
    }
}
