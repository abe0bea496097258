//! The 20-20-13 feed-forward network (tanh hidden layer, linear output) with its input and output
//! scaling, plus the gradient and Adam step used by the trainer and by enrolment fine-tuning.

use crate::consts::{CEPSTRUM_LEN as NI, HIDDEN_LEN as NH, MOUTH_LEN as NO};
use crate::mathf::{dot, sqrtf, tanh};
use alloc::vec;
use alloc::vec::Vec;

/// One weight set: the paper's 3-layer network plus the normalisation around it.
#[derive(Debug, Clone, PartialEq)]
pub struct Net {
    /// Label, ASCII, e.g. `generic` or `pols-m01`.
    pub label: [u8; 16],
    /// Cepstral mean used when no enrolment is available (this set's training-speaker mean).
    pub in_mean: [f32; NI],
    /// Multiplies the mean-normalised cepstrum (1 / training standard deviation).
    pub in_scale: [f32; NI],
    /// Hidden weights, row-major [hidden][input].
    pub w1: [[f32; NI]; NH],
    /// Hidden biases.
    pub b1: [f32; NH],
    /// Output weights, row-major [output][hidden].
    pub w2: [[f32; NH]; NO],
    /// Output biases.
    pub b2: [f32; NO],
    /// Output scale to millimetres.
    pub out_scale: [f32; NO],
    /// Output offset in millimetres.
    pub out_offset: [f32; NO],
}

/// Gradients of the trainable parameters (same shapes as [`Net`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Grad {
    /// d loss / d w1.
    pub w1: [[f32; NI]; NH],
    /// d loss / d b1.
    pub b1: [f32; NH],
    /// d loss / d w2.
    pub w2: [[f32; NH]; NO],
    /// d loss / d b2.
    pub b2: [f32; NO],
}

impl Grad {
    /// All-zero gradient.
    pub fn zero() -> Self {
        Grad {
            w1: [[0.0; NI]; NH],
            b1: [0.0; NH],
            w2: [[0.0; NH]; NO],
            b2: [0.0; NO],
        }
    }

    /// The gradient as four flat slices: w1, b1, w2, b2.
    pub fn slices_mut(&mut self) -> [&mut [f32]; 4] {
        [
            self.w1.as_flattened_mut(),
            &mut self.b1,
            self.w2.as_flattened_mut(),
            &mut self.b2,
        ]
    }

    /// Read-only flat view, in the order of [`Grad::slices_mut`].
    pub fn slices(&self) -> [&[f32]; 4] {
        [
            self.w1.as_flattened(),
            &self.b1,
            self.w2.as_flattened(),
            &self.b2,
        ]
    }

    /// `self += w * other`.
    #[inline(never)]
    pub fn add_scaled(&mut self, other: &Grad, w: f32) {
        for (a, b) in self.slices_mut().into_iter().zip(other.slices()) {
            axpy(a, b, w);
        }
    }
}

impl Net {
    /// A network with all weights zero and identity scaling, labelled `label`.
    pub fn zeroed(label: &str) -> Self {
        let mut l = [0u8; 16];
        for (d, s) in l.iter_mut().zip(label.bytes()) {
            *d = s;
        }
        Net {
            label: l,
            in_mean: [0.0; NI],
            in_scale: [1.0; NI],
            w1: [[0.0; NI]; NH],
            b1: [0.0; NH],
            w2: [[0.0; NH]; NO],
            b2: [0.0; NO],
            out_scale: [1.0; NO],
            out_offset: [0.0; NO],
        }
    }

    /// The label as a string (up to the first zero byte).
    pub fn label_str(&self) -> &str {
        let n = self.label.iter().position(|&b| b == 0).unwrap_or(16);
        core::str::from_utf8(&self.label[..n]).unwrap_or("?")
    }

    /// Scales a cepstrum already normalised by the speaker mean into network input units.
    #[inline]
    pub fn scale_input(&self, cep_minus_mean: &[f32; NI]) -> [f32; NI] {
        let mut x = [0.0; NI];
        for i in 0..NI {
            x[i] = cep_minus_mean[i] * self.in_scale[i];
        }
        x
    }

    /// Runs the network on a scaled input; returns hidden activations and raw outputs.
    #[inline(never)]
    pub fn forward_raw(&self, x: &[f32; NI]) -> ([f32; NH], [f32; NO]) {
        let mut h = [0.0; NH];
        for j in 0..NH {
            h[j] = tanh(dot(&self.w1[j], x) + self.b1[j]);
        }
        let mut o = [0.0; NO];
        for k in 0..NO {
            o[k] = dot(&self.w2[k], &h) + self.b2[k];
        }
        (h, o)
    }

    /// Mouth parameters in mm for a cepstrum already normalised by the speaker mean.
    pub fn mouth(&self, cep_minus_mean: &[f32; NI]) -> [f32; NO] {
        let (_, o) = self.forward_raw(&self.scale_input(cep_minus_mean));
        let mut m = [0.0; NO];
        for k in 0..NO {
            m[k] = o[k] * self.out_scale[k] + self.out_offset[k];
        }
        m
    }

    /// Adds the gradient of 0.5*||raw_out - target_raw||^2 (target in raw output units) for
    /// one scaled input to `g`; returns the loss.
    #[inline(never)]
    pub fn accumulate_grad(&self, x: &[f32; NI], target_raw: &[f32; NO], g: &mut Grad) -> f32 {
        let (h, o) = self.forward_raw(x);
        let mut d_o = [0.0; NO];
        let mut loss = 0.0;
        for k in 0..NO {
            d_o[k] = o[k] - target_raw[k];
            loss += 0.5 * d_o[k] * d_o[k];
        }
        let mut d_h = [0.0; NH];
        for k in 0..NO {
            for j in 0..NH {
                g.w2[k][j] += d_o[k] * h[j];
                d_h[j] += d_o[k] * self.w2[k][j];
            }
            g.b2[k] += d_o[k];
        }
        for j in 0..NH {
            let dz = d_h[j] * (1.0 - h[j] * h[j]);
            for i in 0..NI {
                g.w1[j][i] += dz * x[i];
            }
            g.b1[j] += dz;
        }
        loss
    }

    /// Converts a target in mm to raw output units.
    #[inline(never)]
    pub fn target_raw(&self, mouth_mm: &[f32; NO]) -> [f32; NO] {
        let mut t = [0.0; NO];
        for k in 0..NO {
            t[k] = (mouth_mm[k] - self.out_offset[k]) / self.out_scale[k];
        }
        t
    }

    /// Trainable parameters as four flat slices: w1, b1, w2, b2 (same order as [`Grad`]).
    pub fn params_mut(&mut self) -> [&mut [f32]; 4] {
        [
            self.w1.as_flattened_mut(),
            &mut self.b1,
            self.w2.as_flattened_mut(),
            &mut self.b2,
        ]
    }
}

#[inline(never)]
fn axpy(a: &mut [f32], b: &[f32], w: f32) {
    for (x, y) in a.iter_mut().zip(b) {
        *x += w * y;
    }
}

#[inline(never)]
fn adam_update(
    ps: &mut [f32],
    gs: &[f32],
    m: &mut [f32],
    v: &mut [f32],
    [lr, decay, c1, c2]: [f32; 4],
) {
    const B1: f32 = 0.9;
    const B2: f32 = 0.999;
    for i in 0..ps.len().min(gs.len()).min(m.len()).min(v.len()) {
        let gi = gs[i] + decay * ps[i];
        m[i] = B1 * m[i] + (1.0 - B1) * gi;
        v[i] = B2 * v[i] + (1.0 - B2) * gi * gi;
        ps[i] -= lr * (m[i] * c1) / (sqrtf(v[i] * c2) + 1e-8);
    }
}

/// Number of trainable parameters.
pub const PARAM_COUNT: usize = NH * NI + NH + NO * NH + NO;

/// Adam optimiser state for one [`Net`].
pub struct Adam {
    m: Vec<f32>,
    v: Vec<f32>,
    b1t: f32,
    b2t: f32,
    /// Learning rate.
    pub lr: f32,
    /// L2 weight decay added to the gradient.
    pub decay: f32,
}

impl Adam {
    /// New optimiser with learning rate `lr` and weight decay `decay`.
    pub fn new(lr: f32, decay: f32) -> Self {
        Adam {
            m: vec![0.0; PARAM_COUNT],
            v: vec![0.0; PARAM_COUNT],
            b1t: 1.0,
            b2t: 1.0,
            lr,
            decay,
        }
    }

    /// Applies gradient `g` (already averaged over the batch) to `net`.
    #[inline(never)]
    pub fn step(&mut self, net: &mut Net, g: &Grad) {
        const B1: f32 = 0.9;
        const B2: f32 = 0.999;
        self.b1t *= B1;
        self.b2t *= B2;
        let c1 = 1.0 / (1.0 - self.b1t);
        let c2 = 1.0 / (1.0 - self.b2t);
        let mut off = 0;
        for (ps, gs) in net.params_mut().into_iter().zip(g.slices()) {
            let n = ps.len();
            adam_update(
                ps,
                gs,
                &mut self.m[off..off + n],
                &mut self.v[off..off + n],
                [self.lr, self.decay, c1, c2],
            );
            off += n;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seeded_net() -> Net {
        let mut n = Net::zeroed("t");
        let mut s = 12345u32;
        let mut rnd = || {
            s = s.wrapping_mul(1664525).wrapping_add(1013904223);
            (s >> 8) as f32 / 16777216.0 - 0.5
        };
        for sl in n.params_mut() {
            sl.iter_mut().for_each(|p| *p = rnd());
        }
        n
    }

    #[test]
    fn gradient_matches_finite_difference() {
        let net = seeded_net();
        let x: [f32; NI] = core::array::from_fn(|i| (i as f32 * 0.37).sin());
        let t: [f32; NO] = core::array::from_fn(|k| (k as f32 * 0.11).cos());
        let mut g = Grad::zero();
        net.accumulate_grad(&x, &t, &mut g);
        let loss = |n: &Net| {
            let mut z = Grad::zero();
            n.accumulate_grad(&x, &t, &mut z) as f64
        };
        // Central difference in f32 arithmetic: tolerance 2e-2 relative + 1e-3 absolute.
        for (j, i) in [(0usize, 0usize), (3, 7), (19, 19)] {
            let mut a = net.clone();
            let mut b = net.clone();
            a.w1[j][i] += 1e-2;
            b.w1[j][i] -= 1e-2;
            let fd = (loss(&a) - loss(&b)) / 2e-2;
            let an = g.w1[j][i] as f64;
            assert!(
                (fd - an).abs() < 1e-3 + 2e-2 * an.abs(),
                "w1[{j}][{i}] fd {fd} an {an}"
            );
        }
        for k in [0usize, 12] {
            let mut a = net.clone();
            let mut b = net.clone();
            a.w2[k][5] += 1e-2;
            b.w2[k][5] -= 1e-2;
            let fd = (loss(&a) - loss(&b)) / 2e-2;
            let an = g.w2[k][5] as f64;
            assert!(
                (fd - an).abs() < 1e-3 + 2e-2 * an.abs(),
                "w2[{k}][5] fd {fd} an {an}"
            );
        }
    }

    #[test]
    fn adam_reduces_loss() {
        let mut net = seeded_net();
        let x: [f32; NI] = core::array::from_fn(|i| (i as f32 * 0.37).sin());
        let t = [0.25f32; NO];
        let mut opt = Adam::new(0.01, 0.0);
        let mut first = 0.0;
        let mut last = 0.0;
        for it in 0..200 {
            let mut g = Grad::zero();
            let l = net.accumulate_grad(&x, &t, &mut g);
            if it == 0 {
                first = l;
            }
            last = l;
            opt.step(&mut net, &g);
        }
        assert!(last < first * 0.01, "loss {first} -> {last}");
    }
}
