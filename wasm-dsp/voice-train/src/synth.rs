//! Klatt-style cascade formant synthesiser at 16 kHz: a Rosenberg glottal pulse with jitter,
//! shimmer and aspiration noise, five time-varying second-order resonators, lip radiation.
//!
//! A [`Track`] is a list of control points (time, formants, bandwidths, F0, amplitude, noise);
//! the synthesiser interpolates linearly between them every 16 samples.

use crate::rng::Pcg;

/// Output sample rate.
pub const FS: f64 = 16_000.0;
/// Control update interval in samples.
const UPDATE: usize = 16;

/// Synthesiser controls at one instant.
#[derive(Clone, Copy, Debug)]
pub struct Control {
    /// Time in seconds.
    pub t: f64,
    /// Formant frequencies F1..F5, Hz.
    pub f: [f64; 5],
    /// Formant bandwidths, Hz.
    pub bw: [f64; 5],
    /// Fundamental frequency, Hz.
    pub f0: f64,
    /// Voicing amplitude (linear, 0 = unvoiced).
    pub av: f64,
    /// Aspiration / frication noise amplitude (linear).
    pub an: f64,
}

/// Voice-source settings of one speaker / token.
#[derive(Clone, Copy, Debug)]
pub struct Source {
    /// Relative period jitter (standard deviation), e.g. 0.01.
    pub jitter: f64,
    /// Amplitude shimmer in dB (standard deviation), e.g. 0.5.
    pub shimmer_db: f64,
    /// Breathiness: aspiration noise relative to voicing, 0..0.3.
    pub breath: f64,
    /// Open quotient of the glottal pulse, 0.4..0.7.
    pub open_quotient: f64,
}

fn interp(a: &Control, b: &Control, t: f64) -> Control {
    let w = if b.t > a.t {
        ((t - a.t) / (b.t - a.t)).clamp(0.0, 1.0)
    } else {
        1.0
    };
    let l = |x: f64, y: f64| x + w * (y - x);
    let mut c = *a;
    for i in 0..5 {
        c.f[i] = l(a.f[i], b.f[i]);
        c.bw[i] = l(a.bw[i], b.bw[i]);
    }
    c.f0 = l(a.f0, b.f0);
    c.av = l(a.av, b.av);
    c.an = l(a.an, b.an);
    c.t = t;
    c
}

/// Controls at time `t` from a sorted track.
pub fn control_at(track: &[Control], t: f64) -> Control {
    match track.iter().position(|c| c.t > t) {
        Some(0) => track[0],
        Some(i) => interp(&track[i - 1], &track[i], t),
        None => *track.last().expect("non-empty track"),
    }
}

#[derive(Clone, Copy, Default)]
struct Resonator {
    a: f64,
    b: f64,
    c: f64,
    y1: f64,
    y2: f64,
}

impl Resonator {
    fn set(&mut self, f: f64, bw: f64) {
        let r = (-std::f64::consts::PI * bw / FS).exp();
        self.c = -r * r;
        self.b = 2.0 * r * (2.0 * std::f64::consts::PI * f / FS).cos();
        self.a = 1.0 - self.b - self.c;
    }
    fn run(&mut self, x: f64) -> f64 {
        let y = self.a * x + self.b * self.y1 + self.c * self.y2;
        self.y2 = self.y1;
        self.y1 = y;
        y
    }
}

/// Synthesises `track` (its last control point's time is the duration) with `source`.
pub fn synthesize(track: &[Control], source: &Source, rng: &mut Pcg) -> Vec<f32> {
    let dur = track.last().map(|c| c.t).unwrap_or(0.0);
    let n = (dur * FS) as usize;
    let mut out = Vec::with_capacity(n);
    let mut res = [Resonator::default(); 5];
    let mut ctl = track[0];
    let mut phase = 0.0f64; // position in the current period, 0..1
    let mut period_scale = 1.0;
    let mut period_amp = 1.0;
    let mut prev_g = 0.0;
    let mut lp = 0.0; // 1st-order low-pass state for coloured aspiration
    for i in 0..n {
        if i % UPDATE == 0 {
            ctl = control_at(track, i as f64 / FS);
            for k in 0..5 {
                let f = ctl.f[k].min(FS * 0.45);
                res[k].set(f, ctl.bw[k]);
            }
        }
        // Glottal flow (Rosenberg), one period at a time with jitter and shimmer.
        let f0 = ctl.f0 * period_scale;
        phase += f0 / FS;
        if phase >= 1.0 {
            phase -= 1.0;
            period_scale = 1.0 + source.jitter * rng.normal();
            period_amp = 10f64.powf(source.shimmer_db * rng.normal() / 20.0);
        }
        let tp = source.open_quotient * 0.7;
        let tn = source.open_quotient * 0.3;
        let g = if phase < tp {
            0.5 * (1.0 - (std::f64::consts::PI * phase / tp).cos())
        } else if phase < tp + tn {
            (std::f64::consts::PI * (phase - tp) / (2.0 * tn)).cos()
        } else {
            0.0
        };
        // Flow derivative = source with lip radiation folded in.
        let dg = (g - prev_g) * f0.max(50.0) / 100.0;
        prev_g = g;
        let noise = rng.normal();
        lp = 0.7 * lp + 0.3 * noise;
        let open = if phase < tp + tn { 1.0 } else { 0.3 };
        let asp = (source.breath * ctl.av * open + ctl.an) * (noise - 0.5 * lp) * 0.05;
        let mut y = ctl.av * period_amp * dg + asp;
        for r in res.iter_mut() {
            y = r.run(y);
        }
        out.push(y as f32);
    }
    out
}
