//! Voice-to-mouth DSP core (issue 3).
//!
//! Audio at the capture rate is resampled to 16 kHz ([`resample`]), framed into 512-sample (32 ms)
//! frames and turned into a 20-coefficient LPC cepstrum ([`frontend`]); an energy gate ([`vad`])
//! decides between voice and silence; the cepstrum, normalised by the speaker's cepstral mean, goes
//! through a 20-20-13 network ([`mlp`]) whose weights come from a versioned binary file
//! ([`weights`]); the result is smoothed and matched to the nearest key shape ([`analyzer`]).
//! Speaker adaptation picks the best stored weight set for a new voice from five enrolment vowels
//! ([`adapt`]). [`ffi`] exposes all of it as raw `extern "C"` functions over linear memory for the
//! AudioWorklet and the Node CLI; no panic crosses that boundary.

#![cfg_attr(target_arch = "wasm32", no_std)]
// Numeric kernels index several fixed-size arrays in lockstep; `!(x > 0.0)` is used on purpose
// so that NaN takes the rejecting branch.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

extern crate alloc;

pub mod adapt;
pub mod analyzer;
pub mod consts;
pub mod error;
pub mod ffi;
pub mod frontend;
pub mod mathf;
pub mod mlp;
pub mod resample;
pub mod simd;
pub mod speaker;
pub mod vad;
#[cfg(target_arch = "wasm32")]
mod wasm_rt;
pub mod weights;

pub use analyzer::Analyzer;
pub use error::VoiceError;
pub use frontend::{Features, FrontEnd};
pub use mlp::Net;
pub use weights::Bank;
