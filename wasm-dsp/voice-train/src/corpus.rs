//! Training corpus: speakers from the Pols & Van Nierop table, key shapes from `mouth.json`,
//! synthetic sessions (vowel sequences with glides, consonant-like closures and pauses, then
//! augmentation), and their frames (mean-normalised cepstrum, mouth target, vowel label).

use crate::augment::{self, Noise, COLOURS};
use crate::rng::Pcg;
use crate::synth::{synthesize, Control, Source, FS};
use voice::consts::{CEPSTRUM_LEN, KEY_CLOSED, KEY_COUNT, MOUTH_LEN};
use voice::FrontEnd;

/// Vowel names in key-shape order.
pub const VOWELS: [&str; 5] = ["a", "i", "u", "e", "o"];
/// Dutch vowel codes of the table that stand for a, i, u, e, o.
pub const DUTCH: [&str; 5] = ["aa", "ie", "oe", "ee", "oo"];
/// Hop used to cut training frames (denser than the run-time hop; features do not depend on it).
pub const TRAIN_HOP: usize = 128;

/// One speaker's formants.
#[derive(Clone, Debug)]
pub struct Speaker {
    /// 'm' or 'f'.
    pub sex: char,
    /// Speaker number in the table.
    pub id: u32,
    /// F1, F2, F3 (Hz) for a, i, u, e, o.
    pub formants: [[f64; 3]; 5],
}

impl Speaker {
    /// Label used in the weights bank, e.g. `pols-m-01`.
    pub fn label(&self) -> String {
        format!("pols-{}-{:02}", self.sex, self.id)
    }
}

/// Parses a formant CSV with a header naming Sex, Speaker, Vowel, F1, F2, F3 columns, keeping the
/// speakers that have all of `codes` (in that order for a, i, u, e, o).
pub fn parse_speakers(csv: &str, codes: &[&str; 5]) -> Result<Vec<Speaker>, String> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().ok_or("empty CSV")?.split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h.trim() == name)
            .ok_or(format!("CSV has no column {name}"))
    };
    let (cs, cp, cv, c1, c2, c3) = (
        col("Sex")?,
        col("Speaker")?,
        col("Vowel")?,
        col("F1")?,
        col("F2")?,
        col("F3")?,
    );
    let mut out: Vec<Speaker> = Vec::new();
    let mut seen: Vec<[bool; 5]> = Vec::new();
    for (n, line) in lines.enumerate() {
        let f: Vec<&str> = line.split(',').collect();
        if f.len() < header.len() {
            continue;
        }
        let Some(v) = codes.iter().position(|c| *c == f[cv]) else {
            continue;
        };
        let id: u32 = f[cp]
            .parse()
            .map_err(|_| format!("line {}: bad speaker", n + 2))?;
        let sex = f[cs].chars().next().unwrap_or('?');
        let num = |i: usize| {
            f[i].parse::<f64>()
                .map_err(|_| format!("line {}: bad number {}", n + 2, f[i]))
        };
        let fm = [num(c1)?, num(c2)?, num(c3)?];
        let idx = match out.iter().position(|s| s.id == id && s.sex == sex) {
            Some(i) => i,
            None => {
                out.push(Speaker {
                    sex,
                    id,
                    formants: [[0.0; 3]; 5],
                });
                seen.push([false; 5]);
                out.len() - 1
            }
        };
        if !seen[idx][v] {
            out[idx].formants[v] = fm;
            seen[idx][v] = true;
        }
    }
    let keep: Vec<Speaker> = out
        .into_iter()
        .zip(seen)
        .filter(|(_, s)| s.iter().all(|b| *b))
        .map(|(sp, _)| sp)
        .collect();
    if keep.is_empty() {
        return Err("no speaker has all five vowels".into());
    }
    Ok(keep)
}

/// Reads the key shapes a, i, u, e, o, closed from the text of `mouth.json`.
pub fn parse_keys(json: &str) -> Result<[[f32; MOUTH_LEN]; KEY_COUNT], String> {
    let v: serde_json::Value =
        serde_json::from_str(json).map_err(|e| format!("mouth.json: {e}"))?;
    let params = v["parameters"]
        .as_array()
        .ok_or("mouth.json: no parameters array")?;
    if params.len() != MOUTH_LEN {
        return Err(format!(
            "mouth.json: expected {MOUTH_LEN} parameters, got {}",
            params.len()
        ));
    }
    let mut keys = [[0.0f32; MOUTH_LEN]; KEY_COUNT];
    for (i, name) in ["a", "i", "u", "e", "o", "closed"].iter().enumerate() {
        let arr = v["keyShapes"][name]
            .as_array()
            .ok_or(format!("mouth.json: no keyShapes.{name}"))?;
        if arr.len() != MOUTH_LEN {
            return Err(format!(
                "mouth.json: keyShapes.{name} has {} values, expected {MOUTH_LEN}",
                arr.len()
            ));
        }
        for (j, x) in arr.iter().enumerate() {
            keys[i][j] = x
                .as_f64()
                .ok_or(format!("mouth.json: keyShapes.{name}[{j}] is not a number"))?
                as f32;
        }
    }
    Ok(keys)
}

/// One training frame.
#[derive(Clone, Copy, Debug)]
pub struct Sample {
    /// Cepstrum minus the session's cepstral mean.
    pub x: [f32; CEPSTRUM_LEN],
    /// Mouth target, mm.
    pub target: [f32; MOUTH_LEN],
    /// 0..=4 for a steady vowel (its key index), [`LABEL_CLOSED`] for silence/noise,
    /// [`LABEL_TRANSITION`] for transitions.
    pub label: u8,
}

/// [`Sample::label`] of a silence or noise frame: the closed key shape's index.
pub const LABEL_CLOSED: u8 = KEY_CLOSED as u8;
/// [`Sample::label`] of a frame between two targets (glides, consonants, onsets): no key shape
/// (the first index after them), so it counts in neither accuracy.
pub const LABEL_TRANSITION: u8 = KEY_COUNT as u8;

/// A synthetic recording session of one speaker.
pub struct Session {
    /// Frames, normalised by this session's mean.
    pub samples: Vec<Sample>,
    /// The session's cepstral mean (balanced over the five vowels).
    pub mean: [f32; CEPSTRUM_LEN],
}

pub(crate) fn mix(a: &[f32; MOUTH_LEN], b: &[f32; MOUTH_LEN], w: f32) -> [f32; MOUTH_LEN] {
    core::array::from_fn(|i| a[i] + w * (b[i] - a[i]))
}

/// The upper formants F4 and F5 of a session (not in the tables): F4 = max(F3 + gap4, floor4),
/// F5 = min(F4 + gap5, 7500 Hz).
#[derive(Clone, Copy, Debug)]
struct Upper {
    floor4: f64,
    gap4: f64,
    gap5: f64,
    bw4: f64,
    bw5: f64,
}

impl Upper {
    /// The fixed upper formants used without [`Variation::hf`].
    fn fixed(sex: char) -> Upper {
        Upper {
            floor4: if sex == 'f' { 4000.0 } else { 3500.0 },
            gap4: 600.0,
            gap5: 1000.0,
            bw4: 250.0,
            bw5: 300.0,
        }
    }

    /// Drawn at random: real voices differ most above F3.
    fn random(sex: char, rng: &mut Pcg) -> Upper {
        let (lo, hi) = if sex == 'f' {
            (3700.0, 4600.0)
        } else {
            (3200.0, 4000.0)
        };
        Upper {
            floor4: rng.range(lo, hi),
            gap4: rng.range(400.0, 1100.0),
            gap5: rng.range(700.0, 1700.0),
            bw4: rng.range(150.0, 450.0),
            bw5: rng.range(200.0, 700.0),
        }
    }
}

fn control(t: f64, fm: [f64; 3], up: &Upper, f0: f64, av: f64, an: f64, bwj: f64) -> Control {
    let f4 = (fm[2] + up.gap4).max(up.floor4);
    Control {
        t,
        f: [fm[0], fm[1], fm[2], f4, (f4 + up.gap5).min(7500.0)],
        bw: [
            60.0 * bwj + fm[0] * 0.05,
            80.0 * bwj + fm[1] * 0.02,
            120.0 * bwj,
            up.bw4,
            up.bw5,
        ],
        f0,
        av,
        an,
    }
}

/// Builds one session: `events` vowels in random order (each vowel at least once), with
/// transitions, closures and pauses, augmented at random; returns its frames.
/// Per-session variation beyond the table: vocal-tract length (formant scale) and spectral tilt.
#[derive(Clone, Copy, Debug)]
pub struct Variation {
    /// Formants of a session are scaled by a factor drawn from 1 +- this (0.03 = +-3 %).
    pub formant_scale: f64,
    /// A first-order tilt `y = x - a x[n-1]`, `a` drawn from +- this (0 = none).
    pub tilt: f64,
    /// Variation above F3: random F4/F5 and their bandwidths per session, and with this
    /// probability a 2nd-order low-pass between 3.8 and 7.5 kHz (microphone, codec); 0 = the
    /// fixed upper formants and no low-pass.
    pub hf: f64,
}

/// Session variation used by default (tilt 0.5 chosen on the espeak development set of
/// bench/voice/dev.js: generic 78.8% -> 93.1%, fine-tuned 96.0% -> 99.9%; see docs/voice.md).
pub const VARIATION_DEFAULT: Variation = Variation {
    formant_scale: 0.03,
    tilt: 0.5,
    hf: 0.0,
};

/// [`session_with`] with [`VARIATION_DEFAULT`].
pub fn session(
    sp: &Speaker,
    keys: &[[f32; MOUTH_LEN]; KEY_COUNT],
    events: usize,
    rng: &mut Pcg,
) -> Session {
    session_with(sp, keys, events, VARIATION_DEFAULT, rng)
}

/// Builds one session with the given variation.
pub fn session_with(
    sp: &Speaker,
    keys: &[[f32; MOUTH_LEN]; KEY_COUNT],
    events: usize,
    var: Variation,
    rng: &mut Pcg,
) -> Session {
    let female = sp.sex == 'f';
    let f0_base = if female {
        rng.range(170.0, 250.0)
    } else {
        rng.range(95.0, 150.0)
    };
    let src = Source {
        jitter: rng.range(0.003, 0.02),
        shimmer_db: rng.range(0.2, 1.0),
        breath: rng.range(0.0, 0.3),
        open_quotient: rng.range(0.45, 0.7),
    };
    let scale = rng.range(1.0 - var.formant_scale, 1.0 + var.formant_scale);
    let upper = if var.hf > 0.0 {
        Upper::random(sp.sex, rng)
    } else {
        Upper::fixed(sp.sex)
    };
    let bwj = rng.range(0.8, 1.4);
    let mut order: Vec<usize> = (0..events)
        .map(|i| if i < 5 { i } else { rng.below(5) })
        .collect();
    for i in (1..order.len()).rev() {
        order.swap(i, rng.below(i + 1));
    }
    let closed = keys[KEY_CLOSED];
    let mut track: Vec<Control> = Vec::new();
    let mut targets: Vec<Key> = Vec::new();
    let mut t = rng.range(0.15, 0.4);
    let silent = |t: f64, fm: [f64; 3], f0: f64| control(t, fm, &upper, f0, 0.0, 0.0, bwj);
    let fm_of = |v: usize, rng: &mut Pcg| -> [f64; 3] {
        let j = rng.range(0.96, 1.04);
        [
            sp.formants[v][0] * scale * j,
            sp.formants[v][1] * scale * rng.range(0.97, 1.03),
            sp.formants[v][2] * scale,
        ]
    };
    let first = fm_of(order[0], rng);
    track.push(silent(0.0, first, f0_base));
    targets.push(Key {
        t: 0.0,
        mouth: closed,
        label: LABEL_CLOSED,
    });
    let mut prev: Option<(usize, [f64; 3])> = None;
    for &v in &order {
        let fm = fm_of(v, rng);
        let f0 = f0_base * rng.range(0.85, 1.15);
        let amp = rng.range(0.6, 1.0);
        let dur = rng.range(0.15, 0.6);
        match prev {
            None => {
                track.push(silent(t, fm, f0));
                targets.push(Key {
                    t,
                    mouth: closed,
                    label: LABEL_CLOSED,
                });
                t += 0.04;
            }
            Some((pv, pfm)) => {
                let kind = rng.below(4);
                if kind == 0 {
                    // Pause: decay, silence, onset.
                    track.push(silent(t + 0.03, pfm, f0));
                    targets.push(Key {
                        t: t + 0.03,
                        mouth: closed,
                        label: LABEL_TRANSITION,
                    });
                    t += rng.range(0.12, 0.35);
                    track.push(silent(t, fm, f0));
                    targets.push(Key {
                        t,
                        mouth: closed,
                        label: LABEL_CLOSED,
                    });
                    t += 0.04;
                } else if kind == 1 {
                    // Labial closure (b/m/p): lips shut, F1 and F2 fall.
                    let c = [250.0, pfm[1].min(fm[1]) * 0.8, pfm[2] * 0.95];
                    let murmur = if rng.chance(0.5) { 0.08 } else { 0.0 };
                    t += 0.04;
                    track.push(control(t, c, &upper, f0, murmur, 0.0, bwj));
                    targets.push(Key {
                        t,
                        mouth: closed,
                        label: LABEL_TRANSITION,
                    });
                    t += rng.range(0.03, 0.09);
                    track.push(control(t, c, &upper, f0, murmur, 0.3, bwj));
                    targets.push(Key {
                        t,
                        mouth: closed,
                        label: LABEL_TRANSITION,
                    });
                    t += 0.05;
                } else if kind == 2 {
                    // Alveolar/velar constriction: jaw half-closed, weak voicing, frication noise.
                    let locus = if rng.chance(0.5) { 1800.0 } else { 2300.0 };
                    let c = [300.0, locus, pfm[2]];
                    let half = mix(&mix(&keys[pv], &keys[v], 0.5), &closed, 0.5);
                    t += 0.04;
                    track.push(control(t, c, &upper, f0, 0.1, rng.range(0.0, 1.0), bwj));
                    targets.push(Key {
                        t,
                        mouth: half,
                        label: LABEL_TRANSITION,
                    });
                    t += rng.range(0.03, 0.08);
                    track.push(control(t, c, &upper, f0, 0.1, 0.2, bwj));
                    targets.push(Key {
                        t,
                        mouth: half,
                        label: LABEL_TRANSITION,
                    });
                    t += 0.05;
                } else {
                    // Direct vowel-to-vowel glide.
                    t += rng.range(0.05, 0.12);
                }
            }
        }
        track.push(control(t, fm, &upper, f0, amp, 0.0, bwj));
        targets.push(Key {
            t,
            mouth: keys[v],
            label: v as u8,
        });
        t += dur;
        track.push(control(
            t,
            fm,
            &upper,
            f0 * rng.range(0.9, 1.05),
            amp * rng.range(0.7, 1.0),
            0.0,
            bwj,
        ));
        targets.push(Key {
            t,
            mouth: keys[v],
            label: v as u8,
        });
        prev = Some((v, fm));
    }
    let pfm = prev.map(|p| p.1).unwrap_or(first);
    track.push(silent(t + 0.04, pfm, f0_base));
    targets.push(Key {
        t: t + 0.04,
        mouth: closed,
        label: LABEL_CLOSED,
    });
    t += rng.range(0.3, 0.8);
    track.push(silent(t, pfm, f0_base));
    targets.push(Key {
        t,
        mouth: closed,
        label: LABEL_CLOSED,
    });

    let audio = synthesize(&track, &src, rng);
    finish(audio, &targets, var, rng)
}

/// A mouth target at time `t` of a session.
#[derive(Clone, Copy)]
pub(crate) struct Key {
    pub(crate) t: f64,
    pub(crate) mouth: [f32; MOUTH_LEN],
    pub(crate) label: u8,
}

/// Augments a session's audio (tilt, reverb, telephone band or low-pass, level, noise) and cuts
/// its frames against `targets`.
pub(crate) fn finish(
    mut audio: Vec<f32>,
    targets: &[Key],
    var: Variation,
    rng: &mut Pcg,
) -> Session {
    if var.tilt > 0.0 {
        let a = rng.range(-var.tilt, var.tilt) as f32;
        let mut prev = 0.0f32;
        for v in audio.iter_mut() {
            let x = *v;
            *v = x - a * prev;
            prev = x;
        }
    }
    let speech_rms = augment::rms(&audio) * 1.4;
    if rng.chance(0.25) {
        augment::reverb(&mut audio, rng.range(0.1, 0.35), rng.range(0.1, 0.3));
    }
    if rng.chance(0.15) {
        augment::telephone(&mut audio);
    } else if var.hf > 0.0 && rng.chance(var.hf) {
        augment::lowpass(&mut audio, rng.range(3800.0, 7500.0));
    }
    let level = rng.range(-30.0, -6.0);
    let g = 10f64.powf(level / 20.0) / speech_rms.max(1e-9);
    augment::gain(&mut audio, 20.0 * g.log10());
    if rng.chance(0.7) {
        let colour = COLOURS[rng.below(COLOURS.len())];
        let nz = augment::noise(colour, audio.len(), rng);
        augment::add_noise(
            &mut audio,
            &nz,
            10f64.powf(level / 20.0),
            rng.range(10.0, 35.0),
        );
    } else {
        // Dither-level noise floor of a quiet recording.
        let nz = augment::noise(augment::Noise::White, audio.len(), rng);
        augment::add_noise(&mut audio, &nz, 1.0, rng.range(70.0, 90.0));
    }
    frames(&audio, targets)
}

fn target_at(keys: &[Key], t: f64) -> ([f32; MOUTH_LEN], u8) {
    match keys.iter().position(|k| k.t > t) {
        Some(0) => (keys[0].mouth, keys[0].label),
        Some(i) => {
            let (a, b) = (&keys[i - 1], &keys[i]);
            let w = ((t - a.t) / (b.t - a.t).max(1e-9)) as f32;
            let label = if a.label == b.label {
                a.label
            } else {
                LABEL_TRANSITION
            };
            (mix(&a.mouth, &b.mouth, w), label)
        }
        None => (keys[keys.len() - 1].mouth, keys[keys.len() - 1].label),
    }
}

fn frames(audio: &[f32], keys: &[Key]) -> Session {
    let mut fe = FrontEnd::new(TRAIN_HOP);
    let mut raw: Vec<([f32; CEPSTRUM_LEN], [f32; MOUTH_LEN], u8)> = Vec::new();
    let mut k = 0usize;
    fe.process(audio, |f, _| {
        let centre = (k * TRAIN_HOP + 256) as f64 / FS;
        // A frame counts as a steady vowel only if its whole span is inside the vowel.
        let (m, l) = target_at(keys, centre);
        let (_, l0) = target_at(keys, centre - 0.016);
        let (_, l1) = target_at(keys, centre + 0.016);
        let label = if l == l0 && l == l1 {
            l
        } else {
            LABEL_TRANSITION
        };
        raw.push((f.cepstrum, m, label));
        k += 1;
    });
    let mut mean = [0.0f32; CEPSTRUM_LEN];
    let mut present = 0;
    for v in 0..5u8 {
        let sel: Vec<_> = raw.iter().filter(|r| r.2 == v).collect();
        if sel.is_empty() {
            continue;
        }
        present += 1;
        for i in 0..CEPSTRUM_LEN {
            mean[i] += sel.iter().map(|r| r.0[i]).sum::<f32>() / sel.len() as f32;
        }
    }
    for m in mean.iter_mut() {
        *m /= present.max(1) as f32;
    }
    let samples = raw
        .into_iter()
        .map(|(c, target, label)| Sample {
            x: core::array::from_fn(|i| c[i] - mean[i]),
            target,
            label,
        })
        .collect();
    Session { samples, mean }
}

/// Frames of ambient noise only (several colours and levels, hum), normalised by `mean`,
/// target closed.
pub fn noise_samples(
    keys: &[[f32; MOUTH_LEN]; KEY_COUNT],
    mean: &[f32; CEPSTRUM_LEN],
    seconds: f64,
    colours: &[Noise],
    rng: &mut Pcg,
) -> Vec<Sample> {
    let colour = colours[rng.below(colours.len())];
    let n = (seconds * FS) as usize;
    let mut x = augment::noise(colour, n, rng);
    augment::gain(&mut x, rng.range(-75.0, -30.0));
    if rng.chance(0.2) {
        augment::telephone(&mut x);
    }
    let mut fe = FrontEnd::new(TRAIN_HOP);
    let mut out = Vec::new();
    fe.process(&x, |f, _| {
        out.push(Sample {
            x: core::array::from_fn(|i| f.cepstrum[i] - mean[i]),
            target: keys[KEY_CLOSED],
            label: LABEL_CLOSED,
        })
    });
    out
}
