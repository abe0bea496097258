//! Onset frames (issue 3: onset latency): while the mouth is closed, an ONSET_BLOCK-sample block
//! (4 ms at 16 kHz) loud enough to open the gate triggers a frame at once; once one opens the
//! mouth the hop schedule restarts from it; while voiced frames still show the closed mouth, the
//! blocks are checked for one hop more; otherwise frames come every hop.

mod common;

use common::{random_bank, vowel, Rng};
use voice::analyzer::{Analyzer, Frame, ONSET_BLOCK};
use voice::consts::*;
use voice::Bank;

/// A bank whose network always outputs the key shape of 'a' (zero weights, offset = key a), so
/// that an open gate means an open mouth and a closed gate the closed one.
fn always_a() -> Bank {
    always_key(0)
}

/// A bank whose network always outputs key shape `k` (0 = a ... 5 = closed).
fn always_key(k: usize) -> Bank {
    let mut b = random_bank(3);
    let key_a = b.keys[k];
    let net = &mut b.sets[0];
    net.w1 = [[0.0; CEPSTRUM_LEN]; HIDDEN_LEN];
    net.w2 = [[0.0; HIDDEN_LEN]; MOUTH_LEN];
    net.b2 = [0.0; MOUTH_LEN];
    net.out_scale = [1.0; MOUTH_LEN];
    net.out_offset = key_a;
    b
}

/// `silence_s` of digital silence (or low noise), then `voice_s` of a vowel, at `rate`.
fn silence_then_vowel(rate: u32, silence_s: f32, voice_s: f32, noise: f32) -> (Vec<f32>, usize) {
    let mut rng = Rng(rate as u64);
    let n0 = (rate as f32 * silence_s) as usize;
    let mut x: Vec<f32> = (0..n0).map(|_| noise * rng.signed()).collect();
    let v = vowel(
        rate as f32,
        (rate as f32 * voice_s) as usize,
        120.0,
        700.0,
        1200.0,
        0.3,
        &mut rng,
    );
    x.extend(v);
    (x, n0)
}

fn run(rate: u32, hop: usize, input: &[f32], block: usize, onset: bool) -> Vec<Frame> {
    let mut an = Analyzer::new(rate, hop).unwrap();
    an.load(always_a());
    an.set_onset(onset);
    common::push_all(&mut an, input, block)
}

#[test]
fn onset_frame_comes_within_one_block_of_the_voice() {
    for &rate in &[16_000u32, 44_100, 48_000] {
        for &hop in &[512usize, 256] {
            // The vowel starts ~4900 samples (at 16 kHz) in: the next block boundaries (4928,
            // 4992) are no hop boundaries (at one, the scheduled frame itself opens the mouth).
            let (x, n0) = silence_then_vowel(rate, 4900.0 / 16_000.0, 0.5, 0.0);
            let frames = run(rate, hop, &x, 128 * rate as usize / 16_000, true);
            let onset16 = (n0 as u64 * 16_000).div_ceil(rate as u64);
            let first = frames.iter().position(|f| f.onset).expect("an onset frame");
            let f = &frames[first];
            // Its window ends at the first block boundary after the onset (the vowel's
            // first block may be too quiet only if it starts at the block's very end: two blocks).
            assert!(
                f.end > onset16,
                "{rate}/{hop}: onset frame before the voice"
            );
            assert!(
                f.end <= onset16 + 2 * ONSET_BLOCK as u64,
                "{rate}/{hop}: onset frame ends {} samples after the voice",
                f.end - onset16
            );
            assert_eq!(f.end % ONSET_BLOCK as u64, 0);
            assert!(f.gate >= 0.5, "{rate}/{hop}: gate {}", f.gate);
            assert_eq!(f.vowel, 0, "{rate}/{hop}: the onset frame opens the mouth");
            // Every frame before it was closed, and no scheduled frame ended inside the voice.
            for g in &frames[..first] {
                assert_eq!(g.gate, 0.0);
                assert!(g.end <= f.end);
            }
            // Exactly one onset frame: afterwards the mouth is open and frames come every hop,
            // counted from the onset frame.
            assert_eq!(frames.iter().filter(|g| g.onset).count(), 1, "{rate}/{hop}");
            for w in frames[first..].windows(2) {
                assert_eq!(w[1].end - w[0].end, hop as u64, "{rate}/{hop}");
            }
        }
    }
}

#[test]
fn onset_frame_is_earlier_than_the_schedule() {
    let (x, n0) = silence_then_vowel(48_000, 4900.0 / 16_000.0, 0.3, 0.0);
    let with = run(48_000, 512, &x, 512, true);
    let without = run(48_000, 512, &x, 512, false);
    let onset16 = n0 as u64 / 3;
    let first_open = |fr: &[Frame]| {
        fr.iter()
            .find(|f| f.vowel != KEY_CLOSED)
            .map(|f| f.end)
            .unwrap()
    };
    let (a, b) = (first_open(&with), first_open(&without));
    assert!(a < b, "onset frame at {a}, schedule at {b}");
    assert!(a - onset16 <= ONSET_BLOCK as u64);
    // Without onset frames the schedule is strict: frame k ends at 512 (k + 1).
    for (k, f) in without.iter().enumerate() {
        assert_eq!(f.end, 512 * (k as u64 + 1));
        assert!(!f.onset);
    }
}

#[test]
fn a_closed_mouth_voice_is_checked_for_one_hop_only() {
    // A voice the network shows with the closed mouth (like a hummed /m/): onset frames come
    // every block for one hop after the first, then the schedule alone goes on.
    for &hop in &[512usize, 256] {
        let (x, n0) = silence_then_vowel(16_000, 4900.0 / 16_000.0, 0.5, 0.0);
        let mut an = Analyzer::new(16_000, hop).unwrap();
        an.load(always_key(KEY_CLOSED));
        let frames = common::push_all(&mut an, &x, 128);
        let onsets: Vec<&Frame> = frames.iter().filter(|f| f.onset).collect();
        assert!(!onsets.is_empty(), "{hop}: no onset frame");
        assert!(onsets
            .iter()
            .all(|f| f.vowel == KEY_CLOSED && f.end > n0 as u64));
        let span = onsets.last().unwrap().end - onsets[0].end;
        assert!(span < hop as u64, "{hop}: onset frames over {span} samples");
        assert!(
            onsets.len() <= hop / ONSET_BLOCK,
            "{hop}: {} onset frames",
            onsets.len()
        );
        let after: Vec<&Frame> = frames
            .iter()
            .filter(|f| f.end > onsets[0].end + hop as u64)
            .collect();
        assert!(after.len() > 10 && after.iter().all(|f| !f.onset));
        for w in after.windows(2) {
            assert_eq!(w[1].end - w[0].end, hop as u64);
        }
    }
}

#[test]
fn silence_noise_and_steady_voice_keep_the_hop() {
    for &rate in &[16_000u32, 48_000] {
        // Steady low noise (the gate's floor adapts to it), then silence: no onset frame.
        let mut rng = Rng(5);
        let mut x: Vec<f32> = (0..rate as usize * 3)
            .map(|_| 0.002 * rng.signed())
            .collect();
        x.extend(std::iter::repeat_n(0.0, rate as usize));
        let frames = run(rate, 512, &x, 441, true);
        assert!(
            frames.iter().all(|f| !f.onset),
            "{rate}: onset in noise/silence"
        );
        let expect = x.len() as u64 * 16_000 / rate as u64 / 512;
        assert!(
            (frames.len() as u64).abs_diff(expect) <= 1,
            "{rate}: {} frames",
            frames.len()
        );
        // Speech from the first sample: the first frame opens the gate (it is no onset frame,
        // as it comes at the first 512 samples), and then frames come every hop.
        let mut rng = Rng(6);
        let v = vowel(
            rate as f32,
            rate as usize * 2,
            150.0,
            500.0,
            1500.0,
            0.3,
            &mut rng,
        );
        let frames = run(rate, 512, &v, 441, true);
        let onsets = frames.iter().filter(|f| f.onset).count();
        assert!(
            onsets <= 1,
            "{rate}: {onsets} onset frames in steady speech"
        );
        let expect = v.len() as u64 * 16_000 / rate as u64 / 512;
        assert!(
            (frames.len() as u64).abs_diff(expect) <= 1,
            "{rate}: {} frames",
            frames.len()
        );
        for w in frames.windows(2).skip(1) {
            assert_eq!(w[1].end - w[0].end, 512);
        }
    }
}

#[test]
fn block_size_and_reset_do_not_change_onset_frames() {
    let (x, _) = silence_then_vowel(44_100, 0.26, 0.3, 0.001);
    let reference = run(44_100, 512, &x, 1, true);
    assert!(reference.iter().any(|f| f.onset));
    for &block in &[128usize, 441, 1000, MAX_BLOCK] {
        assert_eq!(
            run(44_100, 512, &x, block, true),
            reference,
            "block {block}"
        );
    }
    let mut an = Analyzer::new(44_100, 512).unwrap();
    an.load(always_a());
    let mut frames = Vec::new();
    let mut first = Vec::new();
    for c in x.chunks(441) {
        an.push(c, &mut frames).unwrap();
        first.extend_from_slice(&frames);
    }
    an.reset();
    let mut second = Vec::new();
    for c in x.chunks(441) {
        an.push(c, &mut frames).unwrap();
        second.extend_from_slice(&frames);
    }
    assert_eq!(first, second);
    assert_eq!(first, reference);
}

#[test]
fn the_most_frames_one_push_can_make_fit_the_records() {
    // 8192 samples at 8 kHz (16384 at 16 kHz) of 4 ms bursts and gaps, with a network that keeps
    // the mouth closed: onset frames besides the scheduled ones. All must fit the record buffer.
    let mut an = Analyzer::new(8_000, 256).unwrap();
    an.load(always_key(KEY_CLOSED));
    let mut rng = Rng(9);
    let x: Vec<f32> = (0..MAX_BLOCK)
        .map(|i| {
            if (i / 32) % 2 == 0 {
                0.5 * rng.signed()
            } else {
                0.0
            }
        })
        .collect();
    let mut frames = Vec::new();
    an.push(&x, &mut frames).unwrap();
    let onsets = frames.iter().filter(|f| f.onset).count();
    assert!(onsets >= 4, "the input makes onset frames: {onsets}");
    assert!(
        frames.len() <= MAX_FRAMES_PER_PUSH,
        "{} frames",
        frames.len()
    );
    an.input[..MAX_BLOCK].copy_from_slice(&x);
    an.reset();
    assert_eq!(an.push_input(MAX_BLOCK).unwrap(), frames.len());
}
