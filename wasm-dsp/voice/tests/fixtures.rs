//! The core against reference values written by `scripts/fixtures/voice_fixtures.py` (numpy, an
//! independent implementation: direct-form resampling, normal equations, FFT cepstrum).

use voice::frontend::FrontEnd;
use voice::resample::Resampler;

struct Case {
    name: String,
    rate: u32,
    hop: usize,
    input: Vec<f32>,
    resampled: Vec<f64>,
    frames: Vec<Vec<f64>>,
}

fn nums(line: &str) -> Vec<f64> {
    line.split_whitespace()
        .skip(1)
        .map(|v| v.parse().unwrap())
        .collect()
}

fn load() -> Vec<Case> {
    let text = include_str!("fixtures/frontend.txt");
    let mut cases: Vec<Case> = Vec::new();
    for line in text.lines() {
        let key = line.split_whitespace().next().unwrap_or("");
        match key {
            "case" => {
                let p: Vec<&str> = line.split_whitespace().collect();
                cases.push(Case {
                    name: p[1].to_string(),
                    rate: p[2].parse().unwrap(),
                    hop: p[3].parse().unwrap(),
                    input: vec![],
                    resampled: vec![],
                    frames: vec![],
                });
            }
            "input" => {
                cases.last_mut().unwrap().input = nums(line).iter().map(|&v| v as f32).collect()
            }
            "resampled" => cases.last_mut().unwrap().resampled = nums(line),
            "frame" => cases.last_mut().unwrap().frames.push(nums(line)),
            _ => {}
        }
    }
    assert_eq!(cases.len(), 4, "fixture cases");
    cases
}

#[test]
fn resampler_matches_numpy() {
    for c in load() {
        let mut r = Resampler::new(c.rate).unwrap();
        let mut out = Vec::new();
        // Odd block sizes, to exercise the streaming state.
        for chunk in c.input.chunks(333) {
            r.process(chunk, &mut out);
        }
        assert_eq!(out.len(), c.resampled.len(), "{}: output count", c.name);
        // f32 taps and accumulation against f64: 2e-6 of a 0.3 full-scale signal.
        let worst = out
            .iter()
            .zip(&c.resampled)
            .map(|(a, b)| (*a as f64 - b).abs())
            .fold(0.0, f64::max);
        assert!(worst < 2e-6, "{}: worst resampling error {worst}", c.name);
    }
}

#[test]
fn cepstrum_and_level_match_numpy() {
    for c in load() {
        let mut r = Resampler::new(c.rate).unwrap();
        let mut y = Vec::new();
        r.process(&c.input, &mut y);
        let mut fe = FrontEnd::new(c.hop);
        let mut got = Vec::new();
        fe.process(&y, |f, _| got.push(*f));
        assert_eq!(got.len(), c.frames.len(), "{}: frame count", c.name);
        for (i, (g, want)) in got.iter().zip(&c.frames).enumerate() {
            // Level: f32 sum of squares over 512 samples, 1e-3 dB.
            assert!(
                (g.level_db as f64 - want[0]).abs() < 1e-3,
                "{} frame {i}: level {} vs {}",
                c.name,
                g.level_db,
                want[0]
            );
            assert!(
                (g.rms as f64 - want[1]).abs() < 1e-5 * want[1].max(1e-3),
                "{} frame {i}: rms",
                c.name
            );
            // Cepstrum: f32 autocorrelation (rel. error ~1e-6) amplified by the order-16 solve
            // on peaky spectra; 2e-3 absolute is far below the inter-vowel distances (~0.1-1).
            for n in 0..20 {
                let d = (g.cepstrum[n] as f64 - want[2 + n]).abs();
                assert!(
                    d < 2e-3,
                    "{} frame {i}: c{} = {} vs {}",
                    c.name,
                    n + 1,
                    g.cepstrum[n],
                    want[2 + n]
                );
            }
        }
    }
}
