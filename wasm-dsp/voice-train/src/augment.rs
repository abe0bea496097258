//! Augmentation and ambient noise: gain, additive noise at a chosen SNR (white, pink, brown,
//! mains hum), a small Schroeder reverberator, telephone band-limiting (300-3400 Hz).

use crate::rng::Pcg;
use crate::synth::FS;

/// Colours of generated noise.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Noise {
    /// Flat spectrum.
    White,
    /// -3 dB/octave (Voss-McCartney-like filter bank).
    Pink,
    /// -6 dB/octave (leaky integrator).
    Brown,
    /// 50 or 60 Hz mains hum with harmonics plus a little white noise.
    Hum,
    /// Babble-like: white noise through slowly moving resonances.
    Murmur,
}

/// All colours, for random choice.
pub const COLOURS: [Noise; 5] = [
    Noise::White,
    Noise::Pink,
    Noise::Brown,
    Noise::Hum,
    Noise::Murmur,
];

/// The colours of ambient noise used alone (target closed) by default: all but murmur, whose
/// wandering formant-like resonance taught the network that vowel-like spectra mean closed.
pub const AMBIENT: [Noise; 4] = [Noise::White, Noise::Pink, Noise::Brown, Noise::Hum];

/// `n` samples of noise of colour `c`, unit RMS.
pub fn noise(c: Noise, n: usize, rng: &mut Pcg) -> Vec<f32> {
    let mut out = vec![0.0f64; n];
    match c {
        Noise::White => out.iter_mut().for_each(|v| *v = rng.normal()),
        Noise::Pink => {
            // Paul Kellet's economy pink filter.
            let (mut b0, mut b1, mut b2) = (0.0, 0.0, 0.0);
            for v in out.iter_mut() {
                let w = rng.normal();
                b0 = 0.99765 * b0 + w * 0.0990460;
                b1 = 0.96300 * b1 + w * 0.2965164;
                b2 = 0.57000 * b2 + w * 1.0526913;
                *v = b0 + b1 + b2 + w * 0.1848;
            }
        }
        Noise::Brown => {
            let mut s = 0.0;
            for v in out.iter_mut() {
                s = 0.995 * s + 0.1 * rng.normal();
                *v = s;
            }
        }
        Noise::Hum => {
            let f = if rng.chance(0.5) { 50.0 } else { 60.0 };
            let amps: Vec<f64> = (0..6).map(|_| rng.range(0.1, 1.0)).collect();
            let phases: Vec<f64> = (0..6)
                .map(|_| rng.range(0.0, std::f64::consts::TAU))
                .collect();
            for (i, v) in out.iter_mut().enumerate() {
                let t = i as f64 / FS;
                let mut s = 0.0;
                for h in 0..6 {
                    s += amps[h]
                        * (2.0 * std::f64::consts::PI * f * (h + 1) as f64 * t + phases[h]).sin();
                }
                *v = s + 0.05 * rng.normal();
            }
        }
        Noise::Murmur => {
            let mut y = [0.0f64; 4];
            let mut fc = rng.range(300.0, 1500.0);
            for (i, v) in out.iter_mut().enumerate() {
                if i % 800 == 0 {
                    fc = (fc * rng.range(0.8, 1.25)).clamp(200.0, 3000.0);
                }
                let r = 0.97f64;
                let b = 2.0 * r * (2.0 * std::f64::consts::PI * fc / FS).cos();
                let x = rng.normal();
                let s = x + b * y[0] - r * r * y[1];
                y[1] = y[0];
                y[0] = s;
                *v = s;
            }
        }
    }
    let rms = (out.iter().map(|v| v * v).sum::<f64>() / n.max(1) as f64)
        .sqrt()
        .max(1e-12);
    out.iter().map(|v| (v / rms) as f32).collect()
}

/// RMS of the samples whose absolute value matters (whole signal).
pub fn rms(x: &[f32]) -> f64 {
    (x.iter().map(|v| (*v as f64) * (*v as f64)).sum::<f64>() / x.len().max(1) as f64).sqrt()
}

/// Adds `noise` scaled so that the signal-to-noise ratio (by active-speech RMS) is `snr_db`.
pub fn add_noise(x: &mut [f32], noise: &[f32], speech_rms: f64, snr_db: f64) {
    let g = speech_rms / 10f64.powf(snr_db / 20.0);
    for (a, b) in x.iter_mut().zip(noise) {
        *a += (g * *b as f64) as f32;
    }
}

/// Multiplies by a gain in dB.
pub fn gain(x: &mut [f32], db: f64) {
    let g = 10f64.powf(db / 20.0) as f32;
    x.iter_mut().for_each(|v| *v *= g);
}

/// Small room: 4 parallel combs + 2 allpasses (Schroeder), mixed `wet` with the dry signal;
/// `rt60` in seconds sets the comb feedback.
pub fn reverb(x: &mut [f32], rt60: f64, wet: f64) {
    let combs = [1116usize, 1188, 1277, 1356].map(|d| d * 16 / 44);
    let mut bufs: Vec<Vec<f64>> = combs.iter().map(|&d| vec![0.0; d]).collect();
    let gains: Vec<f64> = combs
        .iter()
        .map(|&d| 10f64.powf(-3.0 * d as f64 / FS / rt60))
        .collect();
    let aps = [225usize * 16 / 44, 556 * 16 / 44];
    let mut apb: Vec<Vec<f64>> = aps.iter().map(|&d| vec![0.0; d]).collect();
    for (i, v) in x.iter_mut().enumerate() {
        let dry = *v as f64;
        let mut s = 0.0;
        for (k, b) in bufs.iter_mut().enumerate() {
            let j = i % combs[k];
            let y = b[j];
            b[j] = dry + gains[k] * y;
            s += y;
        }
        s *= 0.25;
        for (k, b) in apb.iter_mut().enumerate() {
            let j = i % aps[k];
            let d = b[j];
            let y = -0.5 * s + d;
            b[j] = s + 0.5 * y;
            s = y;
        }
        *v = ((1.0 - wet) * dry + wet * s) as f32;
    }
}

fn biquad(x: &mut [f32], b: [f64; 3], a: [f64; 2]) {
    let (mut x1, mut x2, mut y1, mut y2) = (0.0, 0.0, 0.0, 0.0);
    for v in x.iter_mut() {
        let x0 = *v as f64;
        let y = b[0] * x0 + b[1] * x1 + b[2] * x2 - a[0] * y1 - a[1] * y2;
        x2 = x1;
        x1 = x0;
        y2 = y1;
        y1 = y;
        *v = y as f32;
    }
}

/// Second-order Butterworth high-pass (`high` false: low-pass) at `fc` Hz, RBJ cookbook.
fn butter(x: &mut [f32], fc: f64, high: bool) {
    let w = 2.0 * std::f64::consts::PI * fc / FS;
    let (s, c) = w.sin_cos();
    let alpha = s / std::f64::consts::SQRT_2;
    let a0 = 1.0 + alpha;
    let (b0, b1) = if high {
        ((1.0 + c) / 2.0, -(1.0 + c))
    } else {
        ((1.0 - c) / 2.0, 1.0 - c)
    };
    biquad(
        x,
        [b0 / a0, b1 / a0, b0 / a0],
        [-2.0 * c / a0, (1.0 - alpha) / a0],
    );
}

/// 2nd-order Butterworth low-pass at `fc` Hz (a microphone's or codec's roll-off).
pub fn lowpass(x: &mut [f32], fc: f64) {
    butter(x, fc, false);
}

/// Telephone channel: 4th-order 300 Hz high-pass and 3400 Hz low-pass.
pub fn telephone(x: &mut [f32]) {
    butter(x, 300.0, true);
    butter(x, 300.0, true);
    butter(x, 3400.0, false);
    butter(x, 3400.0, false);
}
