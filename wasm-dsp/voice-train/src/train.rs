//! The training run: synthesise every speaker's sessions (two threads), train the generic network
//! on all of them, then fine-tune one copy per speaker; write the bank and a manifest.

use std::io::Write;
use std::time::Instant;

use crate::augment::{Noise, AMBIENT, COLOURS};
use crate::corpus::{self, Sample, Speaker, LABEL_CLOSED};
use crate::diphone::{self, Voice};
use crate::rng::Pcg;
use voice::consts::{CEPSTRUM_LEN, KEY_CLOSED, KEY_COUNT, MOUTH_LEN};
use voice::mlp::{Adam, Grad, Net};
use voice::weights::Bank;

/// Training settings.
#[derive(Clone, Debug)]
pub struct Config {
    /// Master seed; every random choice derives from it.
    pub seed: u64,
    /// Use only the first `speakers` speakers (None = all).
    pub speakers: Option<usize>,
    /// Sessions synthesised per speaker.
    pub sessions: usize,
    /// Vowel events per session.
    pub events: usize,
    /// Epochs of generic training.
    pub generic_epochs: usize,
    /// Epochs of per-speaker fine-tuning.
    pub speaker_epochs: usize,
    /// Hold out every k-th speaker from generic training and report accuracy on them (0 = none).
    pub holdout: usize,
    /// Worker threads for synthesis and per-speaker training.
    pub threads: usize,
    /// Print progress to stderr.
    pub progress: bool,
    /// Per-session variation of the synthesis.
    pub variation: corpus::Variation,
    /// Share of a session's silent frames (before, between and after its vowels; target
    /// closed, [`corpus::LABEL_CLOSED`]) kept (1 = all).
    pub closed_keep: f64,
    /// Seconds of ambient noise alone (target closed) per session.
    pub noise_seconds: f64,
    /// Whether that noise may also be murmur (a resonance wandering over 200-3000 Hz, like a
    /// formant); by default it is white, pink, brown or hum only: murmur taught the network that
    /// vowel-like spectra mean a closed mouth (docs/voice.md, Training). Murmur is still added to
    /// speech as background noise.
    pub murmur_noise: bool,
    /// Sessions made per diphone voice (when diphone voices are given to [`run_with`]).
    pub diphone_sessions: usize,
    /// Words per diphone session (at least; more until all five vowels occur).
    pub diphone_words: usize,
    /// Whether each diphone voice also gets a weight set of its own in the bank (after the 75).
    pub diphone_sets: bool,
    /// Per-speaker fine-tuning also sees diphone frames: this many per own frame (0 = none),
    /// drawn at random from all diphone voices, so a selected set keeps what the generic one
    /// learnt from real spectra.
    pub speaker_mix: f64,
}

impl Config {
    /// The full training used for the shipped weights.
    pub fn full() -> Self {
        Config {
            seed: 1,
            speakers: None,
            sessions: 6,
            events: 12,
            generic_epochs: 30,
            speaker_epochs: 6,
            holdout: 0,
            threads: 2,
            progress: true,
            variation: corpus::VARIATION_DEFAULT,
            closed_keep: 1.0,
            noise_seconds: 0.6,
            murmur_noise: false,
            diphone_sessions: 80,
            diphone_words: 10,
            diphone_sets: false,
            speaker_mix: 1.0,
        }
    }

    /// A few-second run that proves the pipeline (used by the test suite).
    pub fn tiny() -> Self {
        Config {
            seed: 1,
            speakers: Some(3),
            sessions: 2,
            events: 8,
            generic_epochs: 8,
            speaker_epochs: 1,
            holdout: 0,
            threads: 2,
            progress: false,
            variation: corpus::VARIATION_DEFAULT,
            closed_keep: 1.0,
            noise_seconds: 0.6,
            murmur_noise: false,
            diphone_sessions: 2,
            diphone_words: 6,
            diphone_sets: false,
            speaker_mix: 0.0,
        }
    }
}

/// What a run produced.
pub struct Outcome {
    /// The bank: set 0 generic, then one set per speaker.
    pub bank: Bank,
    /// Frame accuracy (steady vowels) of the generic set on its training data.
    pub train_accuracy: f64,
    /// Frame accuracy of the generic set on held-out speakers (None without holdout).
    pub holdout_accuracy: Option<f64>,
    /// Share of silence/noise frames mapped to closed, held-out speakers (or training data).
    pub closed_accuracy: f64,
    /// Frames used for the generic network.
    pub frames: usize,
    /// Seconds spent.
    pub seconds: f64,
}

fn progress(on: bool, what: &str, done: usize, total: usize) {
    if !on {
        return;
    }
    let w = 30;
    let filled = (done * w).checked_div(total).unwrap_or(w);
    eprint!(
        "\r[train] {what:<22} [{}{}] {done}/{total}   ",
        "#".repeat(filled),
        "-".repeat(w - filled)
    );
    if done == total {
        eprintln!();
    }
    let _ = std::io::stderr().flush();
}

struct SpeakerData {
    samples: Vec<Sample>,
    mean: [f32; CEPSTRUM_LEN],
}

/// `count` sessions made by `make`, each followed by ambient-noise-only frames normalised by its
/// mean, with [`Config::closed_keep`] of its silent frames kept; the mean of the session means.
fn sessions_data(
    count: usize,
    keys: &[[f32; MOUTH_LEN]; KEY_COUNT],
    cfg: &Config,
    rng: &mut Pcg,
    keep: &mut Pcg,
    mut make: impl FnMut(&mut Pcg) -> corpus::Session,
) -> SpeakerData {
    let colours: &[Noise] = if cfg.murmur_noise { &COLOURS } else { &AMBIENT };
    let mut samples = Vec::new();
    let mut means = Vec::new();
    for _ in 0..count {
        let s = make(rng);
        samples.extend(corpus::noise_samples(
            keys,
            &s.mean,
            cfg.noise_seconds,
            colours,
            rng,
        ));
        let mut speech = s.samples;
        if cfg.closed_keep < 1.0 {
            speech.retain(|x| x.label != LABEL_CLOSED || keep.chance(cfg.closed_keep));
        }
        samples.extend(speech);
        means.push(s.mean);
    }
    let mean = core::array::from_fn(|i| {
        means.iter().map(|m| m[i]).sum::<f32>() / means.len().max(1) as f32
    });
    SpeakerData { samples, mean }
}

fn synth_speaker(
    sp: &Speaker,
    index: usize,
    keys: &[[f32; MOUTH_LEN]; KEY_COUNT],
    cfg: &Config,
) -> SpeakerData {
    let mut rng = Pcg::new(cfg.seed, 1000 + index as u64);
    let mut keep = Pcg::new(cfg.seed, 5000 + index as u64);
    sessions_data(cfg.sessions, keys, cfg, &mut rng, &mut keep, |r| {
        corpus::session_with(sp, keys, cfg.events, cfg.variation, r)
    })
}

fn diphone_voice(
    voice: &Voice,
    index: usize,
    keys: &[[f32; MOUTH_LEN]; KEY_COUNT],
    cfg: &Config,
) -> SpeakerData {
    let mut rng = Pcg::new(cfg.seed, 9000 + index as u64);
    let mut keep = Pcg::new(cfg.seed, 9500 + index as u64);
    sessions_data(cfg.diphone_sessions, keys, cfg, &mut rng, &mut keep, |r| {
        diphone::session(voice, keys, cfg.diphone_words, cfg.variation, r)
    })
}

/// Runs `f(i)` for i in 0..n on `threads` threads; results in index order (deterministic).
fn parallel<T: Send>(
    n: usize,
    threads: usize,
    on: bool,
    what: &str,
    f: impl Fn(usize) -> T + Sync,
) -> Vec<T> {
    let done = std::sync::atomic::AtomicUsize::new(0);
    let mut out: Vec<Option<T>> = (0..n).map(|_| None).collect();
    let chunks: Vec<Vec<usize>> = (0..threads.max(1))
        .map(|t| (t..n).step_by(threads.max(1)).collect())
        .collect();
    std::thread::scope(|s| {
        let handles: Vec<_> = chunks
            .iter()
            .map(|idx| {
                let f = &f;
                let done = &done;
                s.spawn(move || {
                    idx.iter()
                        .map(|&i| {
                            let r = f(i);
                            let d = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                            progress(on, what, d, n);
                            (i, r)
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        for h in handles {
            for (i, r) in h.join().expect("worker panicked") {
                out[i] = Some(r);
            }
        }
    });
    out.into_iter()
        .map(|o| o.expect("every index computed"))
        .collect()
}

fn init_net(label: &str, rng: &mut Pcg) -> Net {
    let mut n = Net::zeroed(label);
    let a1 = (6.0 / (CEPSTRUM_LEN + 20) as f64).sqrt();
    let a2 = (6.0 / (20 + MOUTH_LEN) as f64).sqrt();
    n.w1.iter_mut()
        .flatten()
        .for_each(|w| *w = rng.range(-a1, a1) as f32);
    n.w2.iter_mut()
        .flatten()
        .for_each(|w| *w = rng.range(-a2, a2) as f32);
    n
}

/// Trains `net` on `data` for `epochs` (mini-batches of 64, cosine learning-rate decay).
fn fit(
    net: &mut Net,
    data: &[&Sample],
    epochs: usize,
    lr: f32,
    rng: &mut Pcg,
    on: bool,
    what: &str,
) {
    let mut opt = Adam::new(lr, 1e-5);
    let targets: Vec<[f32; MOUTH_LEN]> = data.iter().map(|s| net.target_raw(&s.target)).collect();
    let inputs: Vec<[f32; CEPSTRUM_LEN]> = data.iter().map(|s| net.scale_input(&s.x)).collect();
    let mut order: Vec<usize> = (0..data.len()).collect();
    let batch = 64;
    let steps_total = epochs * data.len().div_ceil(batch);
    let mut step = 0;
    for e in 0..epochs {
        for i in (1..order.len()).rev() {
            order.swap(i, rng.below(i + 1));
        }
        for chunk in order.chunks(batch) {
            let mut g = Grad::zero();
            for &i in chunk {
                net.accumulate_grad(&inputs[i], &targets[i], &mut g);
            }
            let mut avg = Grad::zero();
            avg.add_scaled(&g, 1.0 / chunk.len() as f32);
            let progress_frac = step as f32 / steps_total.max(1) as f32;
            opt.lr = lr * (0.1 + 0.9 * 0.5 * (1.0 + (std::f32::consts::PI * progress_frac).cos()));
            opt.step(net, &avg);
            step += 1;
        }
        progress(on, what, e + 1, epochs);
    }
}

/// Bank label of a diphone voice, e.g. `lp_diphone` -> `diphone-lp` (at most 16 bytes).
pub fn voice_label(name: &str) -> String {
    let short = name.trim_end_matches("_diphone").replace('_', "-");
    let mut l = format!("diphone-{short}");
    l.truncate(16);
    l
}

/// (steady-vowel accuracy, closed accuracy) of `net` on samples, by nearest key shape.
pub fn accuracy(net: &Net, data: &[&Sample], keys: &[[f32; MOUTH_LEN]; KEY_COUNT]) -> (f64, f64) {
    let (mut ok, mut n, mut cok, mut cn) = (0usize, 0usize, 0usize, 0usize);
    for s in data {
        // Transitions have no key shape to be right about.
        if s.label > LABEL_CLOSED {
            continue;
        }
        let k = voice::analyzer::nearest_key(&net.mouth(&s.x), keys);
        if s.label == LABEL_CLOSED {
            cn += 1;
            cok += (k == KEY_CLOSED) as usize;
        } else {
            n += 1;
            ok += (k == s.label as usize) as usize;
        }
    }
    (ok as f64 / n.max(1) as f64, cok as f64 / cn.max(1) as f64)
}

/// Runs the whole training on the synthetic speakers alone.
pub fn run(speakers: &[Speaker], keys: &[[f32; MOUTH_LEN]; KEY_COUNT], cfg: &Config) -> Outcome {
    run_with(speakers, &[], keys, cfg)
}

/// Runs the whole training: the generic network learns from the synthetic speakers and the
/// diphone voices; the bank holds it, one set per synthetic speaker and, with
/// [`Config::diphone_sets`], one per diphone voice.
pub fn run_with(
    speakers: &[Speaker],
    voices: &[Voice],
    keys: &[[f32; MOUTH_LEN]; KEY_COUNT],
    cfg: &Config,
) -> Outcome {
    let t0 = Instant::now();
    let speakers = &speakers[..cfg.speakers.unwrap_or(speakers.len()).min(speakers.len())];
    let mut data = parallel(
        speakers.len(),
        cfg.threads,
        cfg.progress,
        "synthesising speakers",
        |i| synth_speaker(&speakers[i], i, keys, cfg),
    );
    if !voices.is_empty() {
        data.extend(parallel(
            voices.len(),
            cfg.threads,
            cfg.progress,
            "diphone voices",
            |i| diphone_voice(&voices[i], i, keys, cfg),
        ));
    }
    let is_held = |i: usize| cfg.holdout > 0 && i % cfg.holdout == cfg.holdout - 1;
    let train: Vec<&Sample> = data
        .iter()
        .enumerate()
        .filter(|(i, _)| !is_held(*i))
        .flat_map(|(_, d)| d.samples.iter())
        .collect();
    let held: Vec<&Sample> = data
        .iter()
        .enumerate()
        .filter(|(i, _)| is_held(*i))
        .flat_map(|(_, d)| d.samples.iter())
        .collect();

    let mut rng = Pcg::new(cfg.seed, 7);
    let mut generic = init_net("generic", &mut rng);
    // Input scaling: 1 / standard deviation of the normalised cepstrum over the training frames.
    for i in 0..CEPSTRUM_LEN {
        let var =
            train.iter().map(|s| (s.x[i] as f64).powi(2)).sum::<f64>() / train.len().max(1) as f64;
        generic.in_scale[i] = (1.0 / var.sqrt().max(1e-3)) as f32;
    }
    // Output scaling: mean and spread of the key shapes per parameter.
    for k in 0..MOUTH_LEN {
        let m = keys.iter().map(|s| s[k]).sum::<f32>() / KEY_COUNT as f32;
        let sd = (keys.iter().map(|s| (s[k] - m).powi(2)).sum::<f32>() / KEY_COUNT as f32).sqrt();
        generic.out_offset[k] = m;
        generic.out_scale[k] = sd.max(0.2);
    }
    let train_means: Vec<&[f32; CEPSTRUM_LEN]> = data
        .iter()
        .enumerate()
        .filter(|(i, _)| !is_held(*i))
        .map(|(_, d)| &d.mean)
        .collect();
    generic.in_mean = core::array::from_fn(|i| {
        train_means.iter().map(|m| m[i]).sum::<f32>() / train_means.len().max(1) as f32
    });
    fit(
        &mut generic,
        &train,
        cfg.generic_epochs,
        3e-3,
        &mut rng,
        cfg.progress,
        "generic network",
    );
    let (train_acc, train_closed) = accuracy(&generic, &train, keys);
    let (held_acc, held_closed) = if held.is_empty() {
        (None, train_closed)
    } else {
        let (a, c) = accuracy(&generic, &held, keys);
        (Some(a), c)
    };

    let own_sets = speakers.len() + if cfg.diphone_sets { voices.len() } else { 0 };
    let per_speaker = parallel(
        own_sets,
        cfg.threads,
        cfg.progress,
        "per-speaker networks",
        |i| {
            let mut net = generic.clone();
            net.label = [0; 16];
            let label = if i < speakers.len() {
                speakers[i].label()
            } else {
                voice_label(&voices[i - speakers.len()].name)
            };
            for (d, s) in net.label.iter_mut().zip(label.bytes()) {
                *d = s;
            }
            net.in_mean = data[i].mean;
            let mut r = Pcg::new(cfg.seed, 5000 + i as u64);
            let mut own: Vec<&Sample> = data[i].samples.iter().collect();
            let pool = &data[speakers.len()..];
            let pool_len: usize = pool.iter().map(|d| d.samples.len()).sum();
            if cfg.speaker_mix > 0.0 && pool_len > 0 {
                let n = (own.len() as f64 * cfg.speaker_mix) as usize;
                for _ in 0..n {
                    let mut k = r.below(pool_len);
                    let d = pool.iter().find(|d| {
                        if k < d.samples.len() {
                            true
                        } else {
                            k -= d.samples.len();
                            false
                        }
                    });
                    if let Some(d) = d {
                        own.push(&d.samples[k]);
                    }
                }
            }
            fit(&mut net, &own, cfg.speaker_epochs, 1e-3, &mut r, false, "");
            net
        },
    );
    let mut sets = vec![generic];
    sets.extend(per_speaker);
    Outcome {
        bank: Bank { keys: *keys, sets },
        train_accuracy: train_acc,
        holdout_accuracy: held_acc,
        closed_accuracy: held_closed,
        frames: train.len(),
        seconds: t0.elapsed().as_secs_f64(),
    }
}
