//! Native trainer for the voice core (issue 3): Klatt-style formant synthesis of the 75 Pols &
//! Van Nierop speakers' a/i/u/e/o with ambient noise and augmentation, deterministic from a seed;
//! trains the generic 20-20-13 network and one per speaker with the same front end as the runtime.

#![cfg(not(target_arch = "wasm32"))]
#![allow(clippy::needless_range_loop)]

pub mod augment;
pub mod cli;
pub mod corpus;
pub mod diphone;
pub mod rng;
pub mod synth;
pub mod train;

#[cfg(test)]
mod tests;
