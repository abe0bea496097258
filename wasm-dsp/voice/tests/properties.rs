//! Property tests: block processing equals sample-by-sample processing, reset restores the
//! initial state, over a grid of rates and block sizes with seeded random inputs.

mod common;

use common::{random_bank, vowel, Rng};
use voice::analyzer::{Analyzer, Frame};
use voice::consts::*;

fn run(rate: u32, hop: usize, input: &[f32], block: usize) -> Vec<Frame> {
    let mut an = Analyzer::new(rate, hop).unwrap();
    an.load(random_bank(3));
    common::push_all(&mut an, input, block)
}

fn signal(rate: u32, seconds: f32, seed: u64) -> Vec<f32> {
    let mut rng = Rng(seed);
    let n = (rate as f32 * seconds) as usize;
    let mut x = vec![0.0f32; n / 4];
    x.extend(vowel(
        rate as f32,
        n / 2,
        130.0,
        700.0,
        1200.0,
        0.3,
        &mut rng,
    ));
    x.extend((0..n / 4).map(|_| 0.01 * rng.signed()));
    x
}

#[test]
fn block_size_does_not_change_output() {
    for &rate in &[16_000u32, 44_100, 48_000] {
        for &hop in &[512usize, 256] {
            let x = signal(rate, 0.6, rate as u64 + hop as u64);
            let reference = run(rate, hop, &x, 1);
            let expect = ((x.len() as f64 * 16_000.0 / rate as f64) as usize)
                .saturating_sub(FRAME_LEN)
                / hop;
            // Onset frames at the vowel (random weights may keep the mouth closed for a few
            // 8 ms blocks; the one that opens it restarts the schedule, which may lose a frame).
            let onsets = reference.iter().filter(|f| f.onset).count();
            assert!(
                (1..=4).contains(&onsets),
                "{rate}/{hop}: {onsets} onset frames"
            );
            let scheduled = reference.len() - onsets;
            assert!(
                scheduled + 2 >= expect && scheduled <= expect + 1,
                "{rate}/{hop}: {scheduled} scheduled frames, ~{expect} expected"
            );
            for &block in &[128usize, 441, 1000, MAX_BLOCK] {
                let got = run(rate, hop, &x, block);
                // Bit-exact: the same arithmetic in the same order whatever the block boundaries.
                assert_eq!(got, reference, "rate {rate} hop {hop} block {block}");
            }
        }
    }
}

#[test]
fn reset_restores_initial_state() {
    for &rate in &[16_000u32, 44_100, 48_000] {
        let x = signal(rate, 0.5, 99);
        let mut an = Analyzer::new(rate, 512).unwrap();
        an.load(random_bank(5));
        let mut first = Vec::new();
        let mut frames = Vec::new();
        for chunk in x.chunks(128) {
            an.push(chunk, &mut frames).unwrap();
            first.extend_from_slice(&frames);
        }
        // Leave a partial frame and odd state behind, then reset.
        an.push(&x[..77], &mut frames).unwrap();
        an.reset();
        let mut second = Vec::new();
        for chunk in x.chunks(128) {
            an.push(chunk, &mut frames).unwrap();
            second.extend_from_slice(&frames);
        }
        assert!(!first.is_empty());
        assert_eq!(first, second, "rate {rate}");
    }
}

#[test]
fn silence_gives_closed_mouth_and_vowel() {
    let mut an = Analyzer::new(48_000, 512).unwrap();
    let bank = random_bank(7);
    let closed = bank.keys[KEY_CLOSED];
    an.load(bank);
    let mut frames = Vec::new();
    let mut all = Vec::new();
    for _ in 0..20 {
        an.push(&[0.0; 4800], &mut frames).unwrap();
        all.extend_from_slice(&frames);
    }
    assert!(all.len() >= 50);
    for f in &all {
        assert_eq!(f.vowel, KEY_CLOSED);
        assert_eq!(f.gate, 0.0);
        assert_eq!(f.mouth, closed);
    }
}

#[test]
fn seeded_random_inputs_give_finite_outputs_in_range() {
    for (i, &rate) in [8_000u32, 16_000, 22_050, 44_100, 48_000, 96_000]
        .iter()
        .enumerate()
    {
        let mut rng = Rng(1234 + i as u64);
        let x: Vec<f32> = (0..rate as usize / 2).map(|_| rng.signed()).collect();
        for f in run(rate, 512, &x, 4096) {
            assert!(f.mouth.iter().all(|v| v.is_finite()), "{rate}");
            assert!(f.features.cepstrum.iter().all(|v| v.is_finite()), "{rate}");
            assert!(f.vowel < KEY_COUNT);
            assert!((0.0..=1.0).contains(&f.gate));
        }
    }
}

#[test]
fn non_finite_input_is_treated_as_zero() {
    let mut x = signal(16_000, 0.3, 1);
    let clean = run(16_000, 512, &x, 512);
    let mut y = x.clone();
    y[100] = f32::NAN;
    x[100] = 0.0;
    assert_eq!(run(16_000, 512, &y, 512), run(16_000, 512, &x, 512));
    assert!(!clean.is_empty());
}

/// A one-set bank whose network always outputs key shape `key` (zero weights, offset = the key).
fn constant_bank(key: usize) -> voice::Bank {
    let mut bank = random_bank(5);
    let net = &mut bank.sets[0];
    for row in net.w2.iter_mut() {
        row.iter_mut().for_each(|w| *w = 0.0);
    }
    net.b2.iter_mut().for_each(|b| *b = 0.0);
    net.out_offset = bank.keys[key];
    bank
}

#[test]
fn speaker_mean_follows_only_frames_shown_open() {
    let mut rng = Rng(11);
    let x = vowel(16_000.0, 16_000, 140.0, 700.0, 1200.0, 0.3, &mut rng);
    for (key, moves) in [(0usize, true), (KEY_CLOSED, false)] {
        let mut an = Analyzer::new(16_000, 512).unwrap();
        an.load(constant_bank(key));
        let before = *an.speaker_mean();
        let frames = common::push_all(&mut an, &x, 512);
        assert!(
            frames.iter().any(|f| f.gate > 0.9),
            "the vowel opens the gate"
        );
        let moved = an
            .speaker_mean()
            .iter()
            .zip(&before)
            .any(|(a, b)| (a - b).abs() > 1e-4);
        assert_eq!(
            moved,
            moves,
            "network output {key}: the speaker mean should {}move",
            if moves { "" } else { "not " }
        );
    }
}
