//! Constants shared by the core, the trainer, the worklet and the CLI.
//!
//! The JavaScript copy lives in `protocol/voice-constants.js`; `test/voice/constants.test.js`
//! checks it against the values this module exports through `voice_constant`.

/// Analysis sample rate in Hz (the paper's 16 kHz).
pub const SAMPLE_RATE_HZ: u32 = 16_000;
/// Analysis frame length in samples (32 ms at 16 kHz).
pub const FRAME_LEN: usize = 512;
/// Default hop in samples (32 ms, as in the paper). 256 (16 ms) is the other supported hop.
pub const HOP_DEFAULT: usize = 512;
/// LPC order of the all-pole model.
pub const LPC_ORDER: usize = 16;
/// Number of LPC cepstrum coefficients c1..c20 fed to the network.
pub const CEPSTRUM_LEN: usize = 20;
/// Hidden units of the 20-20-13 network.
pub const HIDDEN_LEN: usize = 20;
/// Mouth parameters (see `static/models/mouth.json`).
pub const MOUTH_LEN: usize = 13;
/// Key shapes, in this order: a, i, u, e, o, closed.
pub const KEY_COUNT: usize = 6;
/// Index of the closed key shape.
pub const KEY_CLOSED: usize = 5;
/// Pre-emphasis coefficient; its one-sample state is carried across frames.
pub const PREEMPHASIS: f32 = 0.97;
/// White-noise correction applied to r[0] before Levinson-Durbin (-40 dB).
pub const WHITE_NOISE_CORRECTION: f64 = 1.0e-4;
/// Largest block of input samples one `push` accepts.
pub const MAX_BLOCK: usize = 8192;
/// Floats per analysed-frame record written by `Analyzer::push`.
/// Layout: [rms, gate, vowel, level_db, mouth x13, cepstrum x20].
pub const RECORD_LEN: usize = 4 + MOUTH_LEN + CEPSTRUM_LEN;
/// Most frames one `push` can produce: 8192 samples at 8 kHz are 16384 at 16 kHz, and frames
/// (scheduled or onset) end at least one onset block (64 samples) apart: 256, plus one for a
/// frame that ends right at the start.
pub const MAX_FRAMES_PER_PUSH: usize = 257;
/// Lowest and highest accepted input rates in Hz.
pub const MIN_RATE_HZ: u32 = 8_000;
/// Highest accepted input rate in Hz.
pub const MAX_RATE_HZ: u32 = 192_000;
/// Largest number of polyphase phases (16000/gcd) the resampler builds.
pub const MAX_PHASES: u32 = 1024;
