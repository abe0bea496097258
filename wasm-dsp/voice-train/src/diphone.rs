//! Training sessions from real speakers' diphones: words spoken by Festival's diphone voices
//! (written by `tools/lipsync/diphone-corpus.js`: 16 kHz float32 audio and Festival's phone
//! timings), joined into sessions with pauses, warped in vocal-tract length and pitch, and
//! augmented like the synthetic sessions.

use std::path::Path;

use crate::corpus::{finish, mix, Key, Session, Variation, LABEL_CLOSED, LABEL_TRANSITION};
use crate::rng::Pcg;
use crate::synth::FS;
use voice::consts::{KEY_CLOSED, KEY_COUNT, MOUTH_LEN};
use voice::resample::Resampler;

/// What a phone does to the mouth.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Class {
    /// One of a, i, u, e, o (key index).
    Vowel(u8),
    /// Pause.
    Silence,
    /// Lips shut: p, b, m.
    Labial,
    /// Any other consonant: jaw half-closed between its neighbours.
    Consonant,
}

/// One phone of a word, seconds from the word's start.
#[derive(Clone, Copy, Debug)]
pub struct Phone {
    pub start: f64,
    pub end: f64,
    pub class: Class,
}

/// A spoken word: 16 kHz audio and its phones.
#[derive(Clone, Debug)]
pub struct Word {
    pub audio: Vec<f32>,
    pub phones: Vec<Phone>,
}

/// One diphone voice: its name (directory) and words.
#[derive(Clone, Debug)]
pub struct Voice {
    pub name: String,
    pub words: Vec<Word>,
}

/// Parses a `.lab` file (`start end class phone` per line).
pub fn parse_lab(text: &str) -> Result<Vec<Phone>, String> {
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let f: Vec<&str> = line.split_whitespace().collect();
        if f.is_empty() {
            continue;
        }
        if f.len() < 3 {
            return Err(format!("line {}: expected 'start end class phone'", n + 1));
        }
        let num = |s: &str| {
            s.parse::<f64>()
                .map_err(|_| format!("line {}: bad time {s}", n + 1))
        };
        let class = match f[2] {
            "a" => Class::Vowel(0),
            "i" => Class::Vowel(1),
            "u" => Class::Vowel(2),
            "e" => Class::Vowel(3),
            "o" => Class::Vowel(4),
            "sil" => Class::Silence,
            "lab" => Class::Labial,
            "cons" => Class::Consonant,
            c => return Err(format!("line {}: unknown class {c}", n + 1)),
        };
        out.push(Phone {
            start: num(f[0])?,
            end: num(f[1])?,
            class,
        });
    }
    Ok(out)
}

/// Reads every voice directory under `dir` (sorted by name; each holds NNN.f32 + NNN.lab).
pub fn load(dir: &Path) -> Result<Vec<Voice>, String> {
    let read_dir = |d: &Path| -> Result<Vec<std::path::PathBuf>, String> {
        let mut v: Vec<_> = std::fs::read_dir(d)
            .map_err(|e| format!("{}: {e}", d.display()))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .collect();
        v.sort();
        Ok(v)
    };
    let mut voices = Vec::new();
    for vd in read_dir(dir)?.into_iter().filter(|p| p.is_dir()) {
        let mut words = Vec::new();
        for lab in read_dir(&vd)?
            .into_iter()
            .filter(|p| p.extension().is_some_and(|e| e == "lab"))
        {
            let raw = lab.with_extension("f32");
            let bytes = std::fs::read(&raw).map_err(|e| format!("{}: {e}", raw.display()))?;
            if bytes.len() % 4 != 0 {
                return Err(format!("{}: not float32 samples", raw.display()));
            }
            let audio = bytes
                .chunks_exact(4)
                .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
                .collect();
            let text =
                std::fs::read_to_string(&lab).map_err(|e| format!("{}: {e}", lab.display()))?;
            let phones = parse_lab(&text).map_err(|e| format!("{}: {e}", lab.display()))?;
            words.push(Word { audio, phones });
        }
        if !words.is_empty() {
            let name = vd
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            // A session draws words until every vowel has occurred: each must occur somewhere.
            for v in 0..5u8 {
                if !words
                    .iter()
                    .any(|w| w.phones.iter().any(|p| p.class == Class::Vowel(v)))
                {
                    return Err(format!(
                        "{}: no word has the vowel {}",
                        vd.display(),
                        ["a", "i", "u", "e", "o"][v as usize]
                    ));
                }
            }
            voices.push(Voice { name, words });
        }
    }
    if voices.is_empty() {
        return Err(format!(
            "{}: no diphone voices (make them with: node tools/lipsync/diphone-corpus.js)",
            dir.display()
        ));
    }
    Ok(voices)
}

/// Input rates that play 16 kHz audio back faster or slower (formants and pitch scaled by
/// rate / 16000), chosen so that the resampler accepts them (16000 / gcd <= 1024).
pub const WARP_RATES: [u32; 9] = [
    14_400, 15_000, 15_200, 16_000, 16_800, 17_000, 17_600, 18_000, 18_400,
];

/// Builds one session of `voice`: words drawn at random until every vowel has occurred and at
/// least `min_words` words are in, joined with pauses of 0.1-0.5 s; the whole session is played
/// at one warp rate (vocal-tract length and pitch change together, -10 % .. +15 %) and then
/// augmented as the synthetic sessions are.
pub fn session(
    voice: &Voice,
    keys: &[[f32; MOUTH_LEN]; KEY_COUNT],
    min_words: usize,
    var: Variation,
    rng: &mut Pcg,
) -> Session {
    let closed = keys[KEY_CLOSED];
    let mut audio: Vec<f32> = vec![0.0; (rng.range(0.15, 0.4) * FS) as usize];
    let mut targets = vec![Key {
        t: 0.0,
        mouth: closed,
        label: LABEL_CLOSED,
    }];
    let mut seen = [false; 5];
    let mut count = 0;
    while count < min_words || !seen.iter().all(|s| *s) {
        let w = &voice.words[rng.below(voice.words.len())];
        // Keep the word from 40 ms before its first phone that is not silence to 40 ms after its last.
        let first = w.phones.iter().find(|p| p.class != Class::Silence);
        let last = w.phones.iter().rev().find(|p| p.class != Class::Silence);
        let (Some(first), Some(last)) = (first, last) else {
            continue;
        };
        let from = ((first.start - 0.04).max(0.0) * FS) as usize;
        let to = (((last.end + 0.04) * FS) as usize).min(w.audio.len());
        let t0 = audio.len() as f64 / FS - from as f64 / FS;
        audio.extend_from_slice(&w.audio[from.min(to)..to]);
        let vowels: Vec<(f64, u8)> = w
            .phones
            .iter()
            .filter_map(|p| match p.class {
                Class::Vowel(v) => Some(((p.start + p.end) / 2.0, v)),
                _ => None,
            })
            .collect();
        for p in w.phones.iter().filter(|p| p.class != Class::Silence) {
            let (s, e) = (t0 + p.start, t0 + p.end);
            let edge = ((e - s) / 4.0).min(0.02);
            match p.class {
                Class::Vowel(v) => {
                    seen[v as usize] = true;
                    for t in [s + edge, e - edge] {
                        targets.push(Key {
                            t,
                            mouth: keys[v as usize],
                            label: v,
                        });
                    }
                }
                Class::Labial => {
                    for t in [s + edge, e - edge] {
                        targets.push(Key {
                            t,
                            mouth: closed,
                            label: LABEL_TRANSITION,
                        });
                    }
                }
                Class::Consonant => {
                    let c = (p.start + p.end) / 2.0;
                    let prev = vowels.iter().rev().find(|x| x.0 < c).map(|x| x.1);
                    let next = vowels.iter().find(|x| x.0 > c).map(|x| x.1);
                    let k = |v: Option<u8>| v.map(|v| keys[v as usize]).unwrap_or(closed);
                    let between = match (prev, next) {
                        (Some(_), Some(_)) => mix(&k(prev), &k(next), 0.5),
                        (Some(_), None) => k(prev),
                        _ => k(next),
                    };
                    targets.push(Key {
                        t: t0 + c,
                        mouth: mix(&between, &closed, 0.5),
                        label: LABEL_TRANSITION,
                    });
                }
                Class::Silence => {}
            }
        }
        let end = audio.len() as f64 / FS;
        targets.push(Key {
            t: end + 0.02,
            mouth: closed,
            label: LABEL_CLOSED,
        });
        let pause = rng.range(0.1, 0.5);
        audio.extend(std::iter::repeat_n(0.0, (pause * FS) as usize));
        targets.push(Key {
            t: end + pause - 0.02,
            mouth: closed,
            label: LABEL_CLOSED,
        });
        count += 1;
    }
    // Warp: read the 16 kHz samples as if they were at `rate` and resample to 16 kHz.
    let rate = WARP_RATES[rng.below(WARP_RATES.len())];
    if rate != 16_000 {
        let mut rs = Resampler::new(rate).expect("warp rates are accepted by the resampler");
        let mut out = Vec::with_capacity(rs.max_output(audio.len()));
        rs.process(&audio, &mut out);
        audio = out;
        let k = 16_000.0 / rate as f64;
        for t in targets.iter_mut() {
            t.t *= k;
        }
    }
    finish(audio, &targets, var, rng)
}
