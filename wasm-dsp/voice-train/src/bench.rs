//! `voice-bench`: native speed of the analysis per 32 ms frame (resample + LPC + cepstrum +
//! network), on the same synthetic input as `bench/voice/speed.bench.js` uses for the wasm build.
//!
//! Usage: `voice-bench [WEIGHTS.vxw [RATE [SECONDS [REPS]]]]` (defaults voices.vxw, 48000 Hz,
//! 20 s, 5) — best of REPS runs; prints one JSON line. A value that does not parse or is out of
//! range is refused with exit status 2 (`voice_train::cli::parse_bench_args`).

use std::time::Instant;
use voice::analyzer::Analyzer;
use voice::weights::Bank;
use voice_train::cli::{parse_bench_args, BenchArgs, BENCH_USAGE};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let BenchArgs {
        weights,
        rate_hz: rate,
        seconds,
        reps,
    } = parse_bench_args(&args).unwrap_or_else(|e| {
        eprintln!("voice-bench: {e}\n{BENCH_USAGE}");
        std::process::exit(2);
    });
    let weights = std::fs::read(&weights).unwrap_or_else(|e| {
        eprintln!("voice-bench: {weights}: {e}");
        std::process::exit(1);
    });
    // Version 2 (offset 4) is the speaker model: frames every 16 ms, each decided two frames later.
    let speaker = weights.get(4..6) == Some(&voice::speaker::VERSION.to_le_bytes()[..]);
    let model = speaker
        .then(|| voice::speaker::SpeakerModel::parse(&weights).expect("valid speaker model"));
    let bank = (!speaker).then(|| Bank::parse(&weights).expect("valid weights"));
    let x = bench_signal(rate, seconds);
    let mut best = f64::INFINITY;
    let mut frames_total = 0;
    for _ in 0..reps {
        let mut an = Analyzer::new(rate, 512).expect("analyzer");
        match (&model, &bank) {
            (Some(m), _) => an.load_speaker(m.clone()),
            (None, Some(b)) => an.load(b.clone()),
            _ => unreachable!(),
        }
        // Strictly every hop (as the wasm side of the bench): no onset frames.
        an.set_onset(false);
        let block = (rate as usize * 128) / 16_000 * 4; // ~one 128-sample render quantum x4
        let t = Instant::now();
        let mut frames = 0;
        for chunk in x.chunks(block) {
            an.input[..chunk.len()].copy_from_slice(chunk);
            frames += an.push_input(chunk.len()).expect("push");
        }
        let us = t.elapsed().as_secs_f64() * 1e6 / frames as f64;
        best = best.min(us);
        frames_total = frames;
    }
    // Per-stage figures (native only): resampler alone, front end alone (16 kHz), network alone.
    let per = |f: &mut dyn FnMut() -> usize| {
        let mut b = f64::INFINITY;
        for _ in 0..5 {
            let t = Instant::now();
            let n = f();
            b = b.min(t.elapsed().as_secs_f64() * 1e6 / n.max(1) as f64);
        }
        b
    };
    let resample_us = per(&mut || {
        let mut r = voice::resample::Resampler::new(rate).expect("rate");
        let mut out = Vec::with_capacity(x.len());
        for c in x.chunks(1536) {
            r.process(c, &mut out);
        }
        out.len() / 512
    });
    let x16 = bench_signal(16_000, seconds);
    let frontend_us = per(&mut || {
        let mut fe = voice::FrontEnd::new(512);
        let mut n = 0;
        fe.process(&x16, |_, _| n += 1);
        n
    });
    // The paper's network alone (0 for the speaker model, whose classifier runs inside push).
    let mlp_us = match &bank {
        Some(b) => {
            let net = b.sets[0].clone();
            per(&mut || {
                let mut acc = 0.0f32;
                for i in 0..10_000 {
                    let c = [i as f32 * 1e-4; 20];
                    acc += net.mouth(&c)[0];
                }
                std::hint::black_box(acc);
                10_000
            })
        }
        None => 0.0,
    };
    println!("{{\"impl\":\"native\",\"rate\":{rate},\"frames\":{frames_total},\"usPerFrame\":{best:.3},\"stages\":{{\"resampleUs\":{resample_us:.3},\"frontendUs\":{frontend_us:.3},\"networkUs\":{mlp_us:.3}}}}}");
}

/// The bench input: a deterministic vowel-like signal (the JS bench builds the same one).
pub fn bench_signal(rate: u32, seconds: f64) -> Vec<f32> {
    let n = (rate as f64 * seconds) as usize;
    let mut s = 22222u32;
    (0..n)
        .map(|i| {
            s = s.wrapping_mul(1664525).wrapping_add(1013904223);
            let t = i as f64 / rate as f64;
            let saw = ((t * 130.0).fract() - 0.5) * 0.2;
            let env = 0.5 + 0.5 * (t * 2.0 * std::f64::consts::PI * 0.7).sin();
            (saw * env + ((s >> 8) as f64 / 16777216.0 - 0.5) * 0.01) as f32
        })
        .collect()
}
