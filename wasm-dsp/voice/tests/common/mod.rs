//! Helpers shared by the integration tests.
#![allow(dead_code)]

use voice::consts::*;
use voice::mlp::Net;
use voice::weights::Bank;

/// Deterministic xorshift generator for test signals.
pub struct Rng(pub u64);

impl Rng {
    /// Next value in [0, 1).
    pub fn next_f32(&mut self) -> f32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }
    /// Next value in [-1, 1).
    pub fn signed(&mut self) -> f32 {
        2.0 * self.next_f32() - 1.0
    }
}

/// A bank with one set of seeded random weights and distinct key shapes.
pub fn random_bank(seed: u64) -> Bank {
    let mut rng = Rng(seed);
    let mut net = Net::zeroed("random");
    for row in net.w1.iter_mut() {
        for w in row.iter_mut() {
            *w = rng.signed() * 0.5;
        }
    }
    for row in net.w2.iter_mut() {
        for w in row.iter_mut() {
            *w = rng.signed() * 0.5;
        }
    }
    for s in net.in_scale.iter_mut() {
        *s = 2.0;
    }
    let mut keys = [[0.0f32; MOUTH_LEN]; KEY_COUNT];
    for (i, k) in keys.iter_mut().enumerate() {
        for (j, v) in k.iter_mut().enumerate() {
            *v = ((i * 7 + j * 3) % 11) as f32 - 5.0;
        }
    }
    Bank {
        keys,
        sets: vec![net],
    }
}

/// Sawtooth-excited two-resonator "vowel" at `rate` Hz, `n` samples.
pub fn vowel(rate: f32, n: usize, f0: f32, f1: f32, f2: f32, amp: f32, rng: &mut Rng) -> Vec<f32> {
    let mut out = Vec::with_capacity(n);
    let mut ph = 0.0f32;
    let res = |f: f32, bw: f32| {
        let r = (-std::f32::consts::PI * bw / rate).exp();
        (
            2.0 * r * (2.0 * std::f32::consts::PI * f / rate).cos(),
            -r * r,
        )
    };
    let (a1, a2) = res(f1, 80.0);
    let (b1, b2) = res(f2, 120.0);
    let (mut y1, mut y2, mut z1, mut z2) = (0.0f32, 0.0f32, 0.0f32, 0.0f32);
    for _ in 0..n {
        ph += f0 / rate;
        if ph >= 1.0 {
            ph -= 1.0;
        }
        let src = (ph - 0.5) + 0.02 * rng.signed();
        let y = src + a1 * y1 + a2 * y2;
        y2 = y1;
        y1 = y;
        let z = y + b1 * z1 + b2 * z2;
        z2 = z1;
        z1 = z;
        out.push(z);
    }
    let peak = out.iter().fold(0.0f32, |m, v| m.max(v.abs()));
    out.iter().map(|v| v / peak * amp).collect()
}

/// Pushes `input` through `an` in blocks of `block` samples; returns every frame produced.
pub fn push_all(an: &mut voice::analyzer::Analyzer, input: &[f32], block: usize) -> Vec<voice::analyzer::Frame> {
    let mut all = Vec::new();
    let mut frames = Vec::new();
    for chunk in input.chunks(block) {
        an.push(chunk, &mut frames).unwrap();
        all.extend_from_slice(&frames);
    }
    all
}
