//! The tiny training run (a few seconds) proves the whole pipeline: synthesis, front end,
//! training, per-speaker sets, serialisation, and speaker selection by enrolment.
//! (Unit tests rather than integration tests: integration tests would make cargo build the
//! binaries with `panic = "abort"` next to the unwinding test harness, which cannot link.)

use crate::corpus::{parse_keys, parse_speakers, session, DUTCH, LABEL_CLOSED};
use crate::rng::Pcg;
use crate::synth::{synthesize, Control, Source};
use crate::train::{run, Config};
use voice::adapt::Enrolment;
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
    for label in 0..=LABEL_CLOSED {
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
    let mut enrol = Enrolment::default();
    enrol.begin(-2).unwrap();
    let mut frames = vec![];
    for chunk in audio.chunks(4096) {
        an.push_observed(chunk, &mut frames, &mut enrol).unwrap();
    }
    enrol.begin(-1).unwrap();
    let best = enrol.finish(&mut an, 20).unwrap();
    let r = &enrol.result;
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

/// A diphone-like voice made with the synthesiser: words "ba", "mi", "tu", "le", "ko" of
/// speaker 0 with phone timings, written as the corpus generator writes them.
fn fake_diphone_dir(dir: &std::path::Path) {
    let speakers = parse_speakers(CSV, &DUTCH).unwrap();
    let f = speakers[0].formants;
    let v = dir.join("fake_diphone");
    std::fs::create_dir_all(&v).unwrap();
    let src = Source {
        jitter: 0.005,
        shimmer_db: 0.3,
        breath: 0.05,
        open_quotient: 0.6,
    };
    let cons = ["lab b", "lab m", "cons t", "cons l", "cons k"];
    let names = ["a", "i", "u", "e", "o"];
    for (w, fm) in f.iter().enumerate() {
        let c = |t: f64, av: f64| Control {
            t,
            f: [fm[0], fm[1], fm[2], 3500.0, 4500.0],
            bw: [80.0, 100.0, 150.0, 250.0, 300.0],
            f0: 120.0,
            av,
            an: 0.0,
        };
        let track = [
            c(0.0, 0.0),
            c(0.3, 0.0),
            c(0.38, 1.0),
            c(0.7, 1.0),
            c(0.72, 0.0),
            c(1.0, 0.0),
        ];
        let x = synthesize(&track, &src, &mut Pcg::new(4, w as u64));
        let bytes: Vec<u8> = x.iter().flat_map(|s| (0.3 * s).to_le_bytes()).collect();
        std::fs::write(v.join(format!("{w:03}.f32")), bytes).unwrap();
        let lab = format!(
            "0.0 0.3 sil #\n0.3 0.38 {}\n0.38 0.72 {} {}\n0.72 1.0 sil #\n",
            cons[w], names[w], names[w]
        );
        std::fs::write(v.join(format!("{w:03}.lab")), lab).unwrap();
    }
}

#[test]
fn every_diphone_warp_rate_is_accepted_and_scales_formants() {
    use crate::diphone::WARP_RATES;
    // The warp reads 16 kHz audio as if it were at `rate`: a 1 kHz tone comes out at
    // 1000 * rate / 16000 Hz. Count zero crossings of one second of output.
    let tone: Vec<f32> = (0..24_000)
        .map(|i| (2.0 * std::f64::consts::PI * 1000.0 * i as f64 / 16_000.0).sin() as f32)
        .collect();
    assert!(WARP_RATES.contains(&16_000));
    for &rate in &WARP_RATES {
        let mut rs = voice::resample::Resampler::new(rate).expect("accepted");
        let mut out = Vec::new();
        rs.process(&tone, &mut out);
        let x = &out[1000..17_000];
        let crossings = x
            .windows(2)
            .filter(|w| (w[0] < 0.0) != (w[1] < 0.0))
            .count();
        let f = crossings as f64 / 2.0;
        let want = 1000.0 * rate as f64 / 16_000.0;
        assert!((f - want).abs() < 3.0, "{rate}: {f} Hz, want {want}");
    }
}

#[test]
fn diphone_voices_load_make_sessions_and_train() {
    use crate::diphone::{load, parse_lab, session as diphone_session, Class};
    use crate::train::run_with;
    let dir = std::env::temp_dir().join(format!("voice-train-diphone-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    fake_diphone_dir(&dir);
    let voices = load(&dir).unwrap();
    assert_eq!(voices.len(), 1);
    assert_eq!(voices[0].words.len(), 5);
    assert_eq!(voices[0].words[0].phones[1].class, Class::Labial);
    assert_eq!(voices[0].words[2].phones[2].class, Class::Vowel(2));
    let keys = parse_keys(MOUTH).unwrap();
    let s = diphone_session(
        &voices[0],
        &keys,
        6,
        crate::corpus::VARIATION_DEFAULT,
        &mut Pcg::new(1, 1),
    );
    for label in 0..=LABEL_CLOSED {
        assert!(
            s.samples.iter().any(|x| x.label == label),
            "label {label} missing"
        );
    }
    // Training with the voice: same bank size without per-voice sets, one more with them.
    let speakers = parse_speakers(CSV, &DUTCH).unwrap();
    let a = run_with(&speakers, &voices, &keys, &Config::tiny());
    assert_eq!(a.bank.sets.len(), 4);
    let b = run_with(
        &speakers,
        &voices,
        &keys,
        &Config {
            diphone_sets: true,
            ..Config::tiny()
        },
    );
    assert_eq!(b.bank.sets.len(), 5);
    assert_eq!(b.bank.sets[4].label_str(), "diphone-fake");
    assert_ne!(
        a.bank.to_bytes(),
        run(&speakers, &keys, &Config::tiny()).bank.to_bytes()
    );
    // Errors name the file and the problem.
    assert!(parse_lab("0.1 0.2 vowel x\n")
        .unwrap_err()
        .contains("unknown class vowel"));
    assert!(parse_lab("0.1 zz sil #\n")
        .unwrap_err()
        .contains("bad time zz"));
    let empty = dir.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    assert!(load(&empty).unwrap_err().contains("no diphone voices"));
    std::fs::write(dir.join("fake_diphone/009.lab"), "0 1 sil #\n").unwrap();
    assert!(load(&dir).unwrap_err().contains("009.f32"));
    std::fs::remove_file(dir.join("fake_diphone/009.lab")).unwrap();
    // A voice without one of the vowels could never finish a session: refused at load.
    std::fs::write(
        dir.join("fake_diphone/002.lab"),
        "0.0 0.3 sil #\n0.3 0.38 cons t\n0.38 0.72 o o\n0.72 1.0 sil #\n",
    )
    .unwrap();
    assert!(load(&dir).unwrap_err().contains("no word has the vowel u"));
    std::fs::remove_dir_all(&dir).unwrap();
}
