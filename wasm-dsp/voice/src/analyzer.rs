//! The whole per-frame pipeline: resample -> front end -> gate -> speaker normalisation ->
//! network -> gate blend -> one-pole smoothing -> nearest key shape.
//!
//! The analyzer knows nothing of enrolment: it shows each scheduled frame to a
//! [`FrameObserver`] passed to [`Analyzer::push_observed`], and speaker adaptation
//! (`crate::adapt`) captures its frames that way and installs its result through the public
//! setters ([`Analyzer::set_active`], [`Analyzer::set_speaker_enrol`]).

use crate::consts::*;
use crate::error::VoiceError;
use crate::frontend::{Features, FrontEnd};
use crate::mathf::db10;
use crate::mlp::Net;
use crate::resample::Resampler;
use crate::speaker::{RingFrame, SpeakerModel, SpeakerState, CONTEXT, HOP as SPEAKER_HOP};
use crate::vad::{Gate, SOFT_WIDTH_DB};
use crate::weights::Bank;
use alloc::vec;
use alloc::vec::Vec;

/// Default smoothing coefficient (new = old + alpha * (target - old)); its group delay is
/// (1 - alpha) / alpha = 0.54 frame, within the one-frame budget of issue 3.
pub const SMOOTHING_DEFAULT: f32 = 0.65;
/// Default floor of the running cepstral-mean rate per voiced frame (time constant ~ 300 frames,
/// ~10 s of speech). Until that many voiced frames have been seen the mean is a cumulative
/// average (rate 1/(n+1)), so that a new voice is normalised within a second or two.
pub const MEAN_RATE_DEFAULT: f32 = 1.0 / 300.0;
/// Weight, in frames, of a set's stored mean when no enrolment has been made.
pub const PRIOR_MEAN_FRAMES: f32 = 50.0;
/// Gate openness above which a frame counts as voiced (mean update, enrolment capture).
pub const VOICED_GATE: f32 = 0.5;
/// Onset detection block, 16 kHz samples (4 ms): while the mouth is closed, the level of every
/// such block is checked, and a block loud enough to open the gate at least to [`VOICED_GATE`]
/// triggers an onset frame at once on the newest 512 samples (instead of waiting up to a hop).
pub const ONSET_BLOCK: usize = 64;

/// One analysed frame, as written into the record buffer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Front-end features.
    pub features: Features,
    /// Gate openness 0..=1.
    pub gate: f32,
    /// Smoothed mouth parameters, mm.
    pub mouth: [f32; MOUTH_LEN],
    /// Index of the nearest key shape (0..=5: a i u e o closed).
    pub vowel: usize,
    /// 16 kHz samples since creation or reset at the end of this frame's window; its centre,
    /// the frame's time, is `end - 256` samples (`(end - 256) / 16000` s of input time).
    pub end: u64,
    /// Whether an onset triggered this frame (off the hop schedule, which restarts from it).
    pub onset: bool,
}

/// Sees every frame the analyzer computes on its hop schedule (onset frames excepted), in order,
/// as the frame enters the pipeline (before the speaker model's look-ahead): its number since
/// creation or reset, its cepstrum and its gate openness. Enrolment capture is one
/// (`adapt::Enrolment`); `()` ignores the frames.
pub trait FrameObserver {
    /// Called once per scheduled frame.
    fn observe(&mut self, index: u64, cepstrum: &[f32; CEPSTRUM_LEN], gate: f32);
}

impl FrameObserver for () {
    #[inline]
    fn observe(&mut self, _index: u64, _cepstrum: &[f32; CEPSTRUM_LEN], _gate: f32) {}
}

/// Streaming voice-to-mouth analyzer.
pub struct Analyzer {
    resampler: Resampler,
    frontend: FrontEnd,
    bank: Option<Bank>,
    /// The speaker model (weights v2) and its state; when set it replaces the bank's network.
    speaker: Option<(SpeakerModel, SpeakerState)>,
    /// Features and window end of the frames still in the speaker model's context ring, by
    /// frame number modulo the ring size.
    pending: [(Features, u64, f32); CONTEXT + 1],
    active: Net,
    active_index: usize,
    speaker_mean: [f32; CEPSTRUM_LEN],
    mean_rate: f32,
    /// Voiced frames (or their equivalent weight) behind the current speaker mean.
    mean_count: f32,
    /// Weight the speaker mean has after select/enrolment/reset.
    mean_prior: f32,
    gate: Gate,
    smoothing: f32,
    mouth: [f32; MOUTH_LEN],
    started: bool,
    /// Onset frames enabled (default on).
    onset_enabled: bool,
    /// Onset detection runs while this is set: after a frame whose gate was below VOICED_GATE
    /// (silence), and after a voiced frame that still showed the closed mouth (a slow rise, or
    /// an onset window still mostly silence) until one hop after the first voiced frame; then
    /// the schedule alone goes on (a long closed-mouth sound such as /m/ triggers no more).
    onset_armed: bool,
    /// End position before which a closed-mouth voiced frame keeps onset detection on (set by
    /// the first voiced frame after silence).
    onset_until: Option<u64>,
    resampled: Vec<f32>,
    frame_buf: Vec<Frame>,
    /// Input block buffer written by the FFI caller.
    pub input: Vec<f32>,
    /// Frame records of the last push, [`RECORD_LEN`] floats each.
    pub records: Vec<f32>,
    /// Per frame of the last push: window centre (16 kHz samples since reset) and flags
    /// (1 = onset frame), as f64 so that positions stay exact.
    pub frame_info: Vec<f64>,
    /// Frames analysed since creation or reset.
    pub frames_total: u64,
}

impl Analyzer {
    /// Creates an analyzer for input at `rate_hz` with a hop of 256 or 512 samples at 16 kHz.
    pub fn new(rate_hz: u32, hop: usize) -> Result<Self, VoiceError> {
        if hop != 256 && hop != 512 {
            return Err(VoiceError::HopUnsupported.with_detail(512, hop as u32));
        }
        let resampler = Resampler::new(rate_hz)?;
        let cap = resampler.max_output(MAX_BLOCK) + FRAME_LEN;
        Ok(Analyzer {
            resampler,
            frontend: FrontEnd::new(hop),
            bank: None,
            speaker: None,
            pending: [(
                Features {
                    cepstrum: [0.0; CEPSTRUM_LEN],
                    rms: 0.0,
                    level_db: -120.0,
                },
                0,
                0.0,
            ); CONTEXT + 1],
            active: Net::zeroed(""),
            active_index: 0,
            speaker_mean: [0.0; CEPSTRUM_LEN],
            mean_rate: MEAN_RATE_DEFAULT,
            mean_count: PRIOR_MEAN_FRAMES,
            mean_prior: PRIOR_MEAN_FRAMES,
            gate: Gate::for_hop(hop),
            smoothing: SMOOTHING_DEFAULT,
            mouth: [0.0; MOUTH_LEN],
            started: false,
            onset_enabled: true,
            onset_armed: true,
            onset_until: None,
            resampled: Vec::with_capacity(cap),
            frame_buf: Vec::with_capacity(MAX_FRAMES_PER_PUSH),
            input: vec![0.0; MAX_BLOCK],
            records: vec![0.0; MAX_FRAMES_PER_PUSH * RECORD_LEN],
            frame_info: vec![0.0; MAX_FRAMES_PER_PUSH * 2],
            frames_total: 0,
        })
    }

    /// Installs a weights bank (the paper's network) and selects set 0.
    pub fn load(&mut self, bank: Bank) {
        self.speaker = None;
        self.bank = Some(bank);
        // Set 0 always exists (the parser rejects empty banks).
        let _ = self.select(0);
    }

    /// The loaded bank, if any.
    pub fn bank(&self) -> Option<&Bank> {
        self.bank.as_ref()
    }

    /// Installs a speaker model: frames then come every 16 ms (its hop) without onset frames,
    /// and each is decided two frames later (its look-ahead). Clears the signal history.
    pub fn load_speaker(&mut self, model: SpeakerModel) {
        if self.frontend.hop() != SPEAKER_HOP {
            self.frontend = FrontEnd::new(SPEAKER_HOP);
        }
        let state = SpeakerState::new(&model);
        self.bank = None;
        self.speaker = Some((model, state));
        self.reset();
    }

    /// The speaker model and its state, if one is loaded.
    pub fn speaker(&self) -> Option<&(SpeakerModel, SpeakerState)> {
        self.speaker.as_ref()
    }

    /// Replaces the speaker model's enrolment (None: back to no enrolment) and restarts its state.
    pub fn set_speaker_enrol(&mut self, e: Option<crate::speaker::SpeakerEnrol>) {
        if let Some((m, st)) = &mut self.speaker {
            let (rate, smoothing) = (st.mean_rate, st.smoothing);
            m.enrol = e;
            *st = SpeakerState::new(m);
            st.mean_rate = rate;
            st.smoothing = smoothing;
        }
    }

    /// Key shapes a i u e o closed of whatever is loaded.
    pub fn keys(&self) -> Option<&[[f32; MOUTH_LEN]; KEY_COUNT]> {
        match (&self.speaker, &self.bank) {
            (Some((m, _)), _) => Some(&m.keys),
            (None, Some(b)) => Some(&b.keys),
            _ => None,
        }
    }

    /// Selects weight set `index` and takes its stored cepstral mean as the speaker mean.
    pub fn select(&mut self, index: usize) -> Result<(), VoiceError> {
        let bank = self.bank.as_ref().ok_or(VoiceError::NoWeights)?;
        let set = bank
            .sets
            .get(index)
            .ok_or(VoiceError::SetIndex.with_detail(bank.sets.len() as u32, index as u32))?;
        self.active = set.clone();
        self.active_index = index;
        self.speaker_mean = set.in_mean;
        self.mean_prior = PRIOR_MEAN_FRAMES;
        self.mean_count = PRIOR_MEAN_FRAMES;
        Ok(())
    }

    /// Index of the selected set.
    pub fn active_index(&self) -> usize {
        self.active_index
    }

    /// The network in use (after enrolment fine-tuning, a modified copy of the selected set).
    pub fn active(&self) -> &Net {
        &self.active
    }

    /// Replaces the network in use and the speaker mean (used by enrolment); `weight` is how many
    /// voiced frames the mean stands for (it slows the running update accordingly).
    pub fn set_active(&mut self, net: Net, index: usize, mean: [f32; CEPSTRUM_LEN], weight: f32) {
        self.active = net;
        self.active_index = index;
        self.speaker_mean = mean;
        self.active.in_mean = mean;
        self.mean_prior = weight.max(1.0);
        self.mean_count = self.mean_prior;
    }

    /// Current speaker cepstral mean.
    pub fn speaker_mean(&self) -> &[f32; CEPSTRUM_LEN] {
        match &self.speaker {
            Some((_, st)) => &st.mean,
            None => &self.speaker_mean,
        }
    }

    /// Sets the smoothing coefficient (clamped to 0.05..=1; 1 disables smoothing).
    pub fn set_smoothing(&mut self, alpha: f32) {
        self.smoothing = if alpha.is_finite() {
            alpha.clamp(0.05, 1.0)
        } else {
            SMOOTHING_DEFAULT
        };
        if let Some((m, st)) = &mut self.speaker {
            st.smoothing = if alpha.is_finite() {
                alpha.clamp(0.05, 1.0)
            } else {
                m.scalars[crate::speaker::S_SMOOTHING]
            };
        }
    }

    /// Sets the running cepstral-mean rate per voiced frame (0 freezes the mean; clamped to 0..=0.5).
    pub fn set_mean_rate(&mut self, rate: f32) {
        self.mean_rate = if rate.is_finite() {
            rate.clamp(0.0, 0.5)
        } else {
            MEAN_RATE_DEFAULT
        };
        if let Some((_, st)) = &mut self.speaker {
            st.mean_rate = self.mean_rate;
        }
    }

    /// Sets how many voiced frames the current speaker mean stands for (e.g. 300 after loading
    /// an enrolled profile, so that the running update starts at its slowest rate).
    pub fn set_mean_weight(&mut self, frames: f32) {
        if frames.is_finite() {
            self.mean_prior = frames.clamp(1.0, 1.0e6);
            self.mean_count = self.mean_prior;
            if let Some((_, st)) = &mut self.speaker {
                st.set_mean_weight(frames);
            }
        }
    }

    /// Enables or disables onset frames (see [`ONSET_BLOCK`]); without them frames come strictly
    /// every hop.
    pub fn set_onset(&mut self, enabled: bool) {
        self.onset_enabled = enabled;
    }

    /// Clears signal history (resampler, pre-emphasis, partial frame, gate, smoothing, frame count)
    /// and restores the speaker mean of the active set. Weights, and an enrolment installed in
    /// them, stay.
    pub fn reset(&mut self) {
        self.resampler.reset();
        self.frontend.reset();
        self.gate = Gate::for_hop(self.frontend.hop());
        self.started = false;
        self.onset_armed = true;
        self.onset_until = None;
        self.frames_total = 0;
        self.speaker_mean = self.active.in_mean;
        self.mean_count = self.mean_prior;
        if let Some((m, st)) = &mut self.speaker {
            let (rate, smoothing, prior) = (st.mean_rate, st.smoothing, st.mean_prior);
            *st = SpeakerState::new(m);
            st.mean_rate = rate;
            st.smoothing = smoothing;
            st.set_mean_weight(prior);
        }
    }

    /// Analyses a block of input samples (at most [`MAX_BLOCK`]). Each completed frame is
    /// appended to `frames` (cleared first). Errors if no weights are loaded or the block is too long.
    pub fn push(&mut self, input: &[f32], frames: &mut Vec<Frame>) -> Result<usize, VoiceError> {
        self.push_observed(input, frames, &mut ())
    }

    /// [`Analyzer::push`] that also shows every scheduled frame to `observer` (see
    /// [`FrameObserver`]).
    pub fn push_observed<O: FrameObserver>(
        &mut self,
        input: &[f32],
        frames: &mut Vec<Frame>,
        observer: &mut O,
    ) -> Result<usize, VoiceError> {
        frames.clear();
        if input.len() > MAX_BLOCK {
            return Err(VoiceError::BlockTooLarge.with_detail(MAX_BLOCK as u32, input.len() as u32));
        }
        if self.speaker.is_some() {
            self.push_speaker(input, frames, observer);
            return Ok(frames.len());
        }
        let keys = match &self.bank {
            Some(b) => b.keys,
            None => return Err(VoiceError::NoWeights),
        };
        self.resampled.clear();
        self.resampler.process(input, &mut self.resampled);
        let resampled = core::mem::take(&mut self.resampled);
        // Feed the front end in pieces that end on ONSET_BLOCK boundaries of the 16 kHz stream
        // (hops are multiples of it, so scheduled frames end on boundaries too).
        let mut rest = &resampled[..];
        while !rest.is_empty() {
            let to_boundary =
                ONSET_BLOCK - (self.frontend.position() % ONSET_BLOCK as u64) as usize;
            let take = to_boundary.min(rest.len());
            // At most one scheduled frame per piece (hop >= 256 > ONSET_BLOCK).
            let mut scheduled = None;
            self.frontend
                .process(&rest[..take], |f, end| scheduled = Some((*f, end)));
            rest = &rest[take..];
            if let Some((f, end)) = scheduled {
                let fr = self.frame(&f, &keys, f.level_db, end, false, observer);
                frames.push(fr);
            } else if take == to_boundary && self.onset_enabled && self.onset_armed {
                let ms = self.frontend.recent_mean_square(ONSET_BLOCK);
                let block_db = if ms > 1e-12 { db10(ms) as f32 } else { -120.0 };
                if block_db >= self.gate.threshold_db() + VOICED_GATE * SOFT_WIDTH_DB {
                    let f = self.frontend.analyse_now();
                    let end = self.frontend.position();
                    // The 512-sample window is mostly what came before the onset: gate on the
                    // onset block's level, so that the mouth opens now.
                    let fr = self.frame(&f, &keys, f.level_db.max(block_db), end, true, observer);
                    // Once it has opened the mouth, the schedule restarts from this frame; an
                    // onset frame that still shows the closed mouth (a slow rise) leaves the
                    // schedule alone, and the next block may try again.
                    if fr.vowel != KEY_CLOSED {
                        self.frontend.restart_schedule();
                    }
                    frames.push(fr);
                }
            }
        }
        self.resampled = resampled;
        Ok(frames.len())
    }

    /// The speaker model's path: every scheduled frame goes through the gate and into the
    /// context ring; the frame two hops back comes out decided.
    fn push_speaker<O: FrameObserver>(
        &mut self,
        input: &[f32],
        frames: &mut Vec<Frame>,
        observer: &mut O,
    ) {
        self.resampled.clear();
        self.resampler.process(input, &mut self.resampled);
        let resampled = core::mem::take(&mut self.resampled);
        const SLOTS: u64 = CONTEXT as u64 + 1;
        for piece in resampled.chunks(SPEAKER_HOP) {
            // A piece of at most one hop completes at most one frame.
            let mut done = None;
            self.frontend
                .process(piece, |f, end| done = Some((*f, end)));
            let Some((f, end)) = done else { continue };
            let gate = self.gate.update(f.level_db);
            observer.observe(self.frames_total, &f.cepstrum, gate);
            let tag = self.frames_total;
            self.pending[(tag % SLOTS) as usize] = (f, end, gate);
            self.frames_total += 1;
            // Always loaded here (`push_observed` comes here only then); no `expect`, whose
            // message formatting would pull `core::fmt`'s string padding into the module.
            let Some((m, st)) = self.speaker.as_mut() else {
                break;
            };
            if let Some(d) = st.push(
                m,
                RingFrame {
                    cep: f.cepstrum,
                    gate,
                    tag,
                },
            ) {
                let (cf, cend, cgate) = self.pending[(d.tag % SLOTS) as usize];
                frames.push(Frame {
                    features: cf,
                    gate: cgate,
                    mouth: d.mouth,
                    vowel: d.vowel,
                    end: cend,
                    onset: false,
                });
            }
        }
        self.resampled = resampled;
    }

    /// Like [`Analyzer::push`] on `self.input[..n]`, writing [`RECORD_LEN`]-float records into
    /// `self.records`; returns the frame count.
    pub fn push_input(&mut self, n: usize) -> Result<usize, VoiceError> {
        self.push_input_observed(n, &mut ())
    }

    /// [`Analyzer::push_input`] that also shows every scheduled frame to `observer`.
    pub fn push_input_observed<O: FrameObserver>(
        &mut self,
        n: usize,
        observer: &mut O,
    ) -> Result<usize, VoiceError> {
        if n > MAX_BLOCK {
            return Err(VoiceError::BlockTooLarge.with_detail(MAX_BLOCK as u32, n as u32));
        }
        let input = core::mem::take(&mut self.input);
        let mut frames = core::mem::take(&mut self.frame_buf);
        let r = self.push_observed(&input[..n], &mut frames, observer);
        self.input = input;
        let count = frames.len().min(MAX_FRAMES_PER_PUSH);
        if let Err(e) = r {
            self.frame_buf = frames;
            return Err(e);
        }
        for (i, fr) in frames.iter().enumerate().take(MAX_FRAMES_PER_PUSH) {
            self.frame_info[2 * i] = fr.end as f64 - (FRAME_LEN / 2) as f64;
            self.frame_info[2 * i + 1] = if fr.onset { 1.0 } else { 0.0 };
            let rec = &mut self.records[i * RECORD_LEN..(i + 1) * RECORD_LEN];
            rec[0] = fr.features.rms;
            rec[1] = fr.gate;
            rec[2] = fr.vowel as f32;
            rec[3] = fr.features.level_db;
            rec[4..4 + MOUTH_LEN].copy_from_slice(&fr.mouth);
            rec[4 + MOUTH_LEN..].copy_from_slice(&fr.features.cepstrum);
        }
        self.frame_buf = frames;
        Ok(count)
    }

    /// One frame through gate, normalisation, network, blend and smoothing; `gate_db` is the
    /// level the gate sees (the frame level, or for an onset frame the onset block's if higher).
    /// A scheduled (non-onset) frame is shown to `observer`.
    fn frame<O: FrameObserver>(
        &mut self,
        f: &Features,
        keys: &[[f32; MOUTH_LEN]; KEY_COUNT],
        gate_db: f32,
        end: u64,
        onset: bool,
        observer: &mut O,
    ) -> Frame {
        let gate = self.gate.update(gate_db);
        let mut norm = [0.0f32; CEPSTRUM_LEN];
        for i in 0..CEPSTRUM_LEN {
            norm[i] = f.cepstrum[i] - self.speaker_mean[i];
        }
        let net = self.active.mouth(&norm);
        // Onset frames are mostly the silence before the onset: they drive the mouth but stay
        // out of the speaker mean and the enrolment. So do frames the network maps to the
        // closed mouth: loud steady noise keeps the gate open for seconds, and letting it pull
        // the mean would make it look like the average vowel.
        if gate > VOICED_GATE
            && self.mean_rate > 0.0
            && !onset
            && nearest_key(&net, keys) != KEY_CLOSED
        {
            self.mean_count += 1.0;
            let rate = (1.0 / self.mean_count).max(self.mean_rate);
            for i in 0..CEPSTRUM_LEN {
                self.speaker_mean[i] += rate * (f.cepstrum[i] - self.speaker_mean[i]);
            }
        }
        if !onset {
            observer.observe(self.frames_total, &f.cepstrum, gate);
        }
        let closed = &keys[KEY_CLOSED];
        let mut target = [0.0f32; MOUTH_LEN];
        for k in 0..MOUTH_LEN {
            target[k] = closed[k] + gate * (net[k] - closed[k]);
        }
        if !self.started {
            self.mouth = *closed;
            self.started = true;
        }
        // An onset frame follows frames that showed the closed mouth: there is no jitter to
        // smooth, and smoothing would only hold the mouth shut for another frame.
        let alpha = if onset { 1.0 } else { self.smoothing };
        for k in 0..MOUTH_LEN {
            self.mouth[k] += alpha * (target[k] - self.mouth[k]);
        }
        self.frames_total += 1;
        let vowel = nearest_key(&self.mouth, keys);
        self.onset_armed = if gate < VOICED_GATE {
            self.onset_until = None;
            true
        } else {
            let until = *self
                .onset_until
                .get_or_insert(end + self.frontend.hop() as u64);
            vowel == KEY_CLOSED && end + (ONSET_BLOCK as u64) < until
        };
        Frame {
            features: *f,
            gate,
            mouth: self.mouth,
            vowel,
            end,
            onset,
        }
    }
}

/// Index of the key shape nearest (Euclidean, mm) to `mouth`; ties go to the lower index.
#[inline(never)]
pub fn nearest_key(mouth: &[f32; MOUTH_LEN], keys: &[[f32; MOUTH_LEN]; KEY_COUNT]) -> usize {
    let mut best = 0;
    let mut best_d = f32::INFINITY;
    for (i, k) in keys.iter().enumerate() {
        let d: f32 = k.iter().zip(mouth).map(|(a, b)| (a - b) * (a - b)).sum();
        if d < best_d {
            best_d = d;
            best = i;
        }
    }
    best
}
