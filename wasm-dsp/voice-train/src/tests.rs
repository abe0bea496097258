//! The tiny training run (a few seconds) proves the whole pipeline: synthesis, front end,
//! training, per-speaker sets, serialisation, and speaker selection by enrolment.
//! (Unit tests rather than integration tests: integration tests would make cargo build the
//! binaries with `panic = "abort"` next to the unwinding test harness, which cannot link.)

use crate::corpus::{parse_keys, parse_speakers, session, DUTCH};
use crate::rng::Pcg;
use crate::synth::{synthesize, Control, Source};
use crate::train::{run, Config};
use voice::analyzer::Analyzer;
use voice::weights::Bank;

const CSV: &str = include_str!("../../../static/models/voice/polsvannierop73.csv");
const MOUTH: &str = include_str!("../../../static/models/mouth.json");

#[test]
fn tiny_training_is_deterministic_and_learns() {
    let speakers = parse_speakers(CSV, &DUTCH).unwrap();
    assert_eq!(
        speakers.len(),
        75,
        "all 75 Pols & Van Nierop speakers have aa/ie/oe/ee/oo"
    );
    let keys = parse_keys(MOUTH).unwrap();
    let cfg = Config::tiny();
    let t = std::time::Instant::now();
    let a = run(&speakers, &keys, &cfg);
    assert!(
        t.elapsed().as_secs_f64() < 20.0,
        "tiny mode took {:?}",
        t.elapsed()
    );
    assert_eq!(a.bank.sets.len(), 4, "generic + 3 speakers");
    assert_eq!(a.bank.sets[0].label_str(), "generic");
    assert_eq!(a.bank.sets[1].label_str(), "pols-m-01");
    // Five vowels: chance is 0.2. Three epochs on three speakers reach well above it.
    assert!(
        a.train_accuracy > 0.5,
        "train accuracy {}",
        a.train_accuracy
    );
    let bytes = a.bank.to_bytes();
    assert_eq!(Bank::parse(&bytes).unwrap(), a.bank);
    // Same seed, same bytes (two threads notwithstanding).
    let b = run(&speakers, &keys, &cfg);
    assert_eq!(b.bank.to_bytes(), bytes);
    // Another seed, other weights.
    let c = run(
        &speakers,
        &keys,
        &Config {
            seed: 2,
            ..Config::tiny()
        },
    );
    assert_ne!(c.bank.to_bytes(), bytes);
}

#[test]
fn training_data_options_change_the_data_as_documented() {
    let speakers = parse_speakers(CSV, &DUTCH).unwrap();
    let keys = parse_keys(MOUTH).unwrap();
    let base = run(&speakers, &keys, &Config::tiny());
    // Fewer silent frames: fewer frames in all; no noise-only frames: fewer still.
    let fewer = run(
        &speakers,
        &keys,
        &Config {
            closed_keep: 0.1,
            ..Config::tiny()
        },
    );
    assert!(
        fewer.frames < base.frames,
        "{} vs {}",
        fewer.frames,
        base.frames
    );
    let quiet = run(
        &speakers,
        &keys,
        &Config {
            closed_keep: 0.1,
            noise_seconds: 0.0,
            ..Config::tiny()
        },
    );
    assert!(
        quiet.frames < fewer.frames,
        "{} vs {}",
        quiet.frames,
        fewer.frames
    );
    // Varied upper formants: other weights from the same seed.
    let mut cfg = Config::tiny();
    cfg.variation.hf = 0.5;
    let hf = run(&speakers, &keys, &cfg);
    assert_ne!(hf.bank.to_bytes(), base.bank.to_bytes());
    assert!(
        hf.train_accuracy > 0.5,
        "train accuracy {}",
        hf.train_accuracy
    );
}

#[test]
fn csv_errors_are_reported() {
    assert!(parse_speakers("", &DUTCH).is_err());
    assert_eq!(
        parse_speakers("Sex,Speaker,Vowel\n", &DUTCH).unwrap_err(),
        "CSV has no column F1"
    );
    assert!(parse_keys("{}").unwrap_err().contains("parameters"));
}

#[test]
fn session_frames_cover_all_vowels_and_silence() {
    let speakers = parse_speakers(CSV, &DUTCH).unwrap();
    let keys = parse_keys(MOUTH).unwrap();
    let mut rng = Pcg::new(3, 3);
    let s = session(&speakers[0], &keys, 8, &mut rng);
    for label in 0..6u8 {
        assert!(
            s.samples.iter().any(|x| x.label == label),
            "label {label} missing"
        );
    }
}

/// Synthesises a, i, u, e, o of `speaker` separated by silence (an enrolment recording).
fn enrol_audio(f: &[[f64; 3]; 5], f0: f64) -> Vec<f32> {
    let mut track = vec![];
    let mut t = 0.3;
    let c = |t: f64, fm: [f64; 3], av: f64| Control {
        t,
        f: [fm[0], fm[1], fm[2], 3500.0, 4500.0],
        bw: [80.0, 100.0, 150.0, 250.0, 300.0],
        f0,
        av,
        an: 0.0,
    };
    track.push(c(0.0, f[0], 0.0));
    for fm in f {
        track.push(c(t, *fm, 0.0));
        track.push(c(t + 0.03, *fm, 1.0));
        track.push(c(t + 0.6, *fm, 1.0));
        track.push(c(t + 0.63, *fm, 0.0));
        t += 1.0;
    }
    track.push(c(t, f[4], 0.0));
    let mut rng = Pcg::new(9, 9);
    let src = Source {
        jitter: 0.005,
        shimmer_db: 0.3,
        breath: 0.05,
        open_quotient: 0.6,
    };
    let mut x = synthesize(&track, &src, &mut rng);
    let peak = x.iter().fold(0.0f32, |m, v| m.max(v.abs()));
    x.iter_mut().for_each(|v| *v *= 0.3 / peak);
    x
}

#[test]
fn enrolment_picks_the_matching_speaker() {
    let speakers = parse_speakers(CSV, &DUTCH).unwrap();
    let keys = parse_keys(MOUTH).unwrap();
    let o = run(&speakers, &keys, &Config::tiny());
    // Speaker 2 (index 1 in the tiny set) uttering the vowels: the chosen set must beat generic
    // on its own outputs, and per-vowel counts must be filled.
    let audio = enrol_audio(&speakers[1].formants, 120.0);
    let mut an = Analyzer::new(16_000, 512).unwrap();
    an.load(o.bank.clone());
    an.enrol.begin(-2).unwrap();
    let mut frames = vec![];
    for chunk in audio.chunks(4096) {
        an.push(chunk, &mut frames).unwrap();
    }
    an.enrol.begin(-1).unwrap();
    let best = voice::adapt::finish(&mut an, 20).unwrap();
    let r = &an.enrol.result;
    assert_eq!(r[0] as usize, best);
    for v in 0..5 {
        assert!(r[7 + v] >= 4.0, "vowel {v}: {} frames", r[7 + v]);
    }
    let set_rms = &r[voice::adapt::RESULT_HEAD..];
    assert_eq!(set_rms.len(), 4);
    assert!(
        set_rms.iter().all(|&x| x >= set_rms[best]),
        "chosen set has the lowest error: {set_rms:?}"
    );
    assert!(
        r[17] <= r[1] + 1e-4,
        "fine-tuning does not increase the enrolment error: {} -> {}",
        r[1],
        r[17]
    );
}
