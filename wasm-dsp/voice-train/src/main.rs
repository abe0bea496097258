//! `voice-train`: builds `static/models/voice/voices.vxw` (generic set + one per speaker).
//!
//! Usage: `voice-train [--tiny] [--seed N] [--speakers N] [--holdout K] [--threads N]
//!         [--epochs N] [--sessions N] [--formant-scale F] [--tilt A] [--hf P]
//!         [--closed-keep P] [--noise-seconds S] [--murmur-noise]
//!         [--diphone DIR] [--diphone-sessions N] [--speaker-mix R] [--diphone-sets]
//!         [--data CSV] [--mouth mouth.json] [--out FILE.vxw] [--quiet]`
//! (the training-data options are described at `corpus::Variation` and `train::Config`; their
//! defaults build the shipped weights, and docs/voice.md records what the others gave).

use std::process::ExitCode;

use voice_train::corpus::{parse_keys, parse_speakers, DUTCH};
use voice_train::diphone::load;
use voice_train::train::{run_with, Config};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut cfg = Config::full();
    let mut data = "static/models/voice/polsvannierop73.csv".to_string();
    let mut mouth = "static/models/mouth.json".to_string();
    let mut out = "static/models/voice/voices.vxw".to_string();
    let mut diphone_dir: Option<String> = None;
    let mut i = 0;
    let val = |i: usize| args.get(i + 1).cloned().unwrap_or_default();
    while i < args.len() {
        match args[i].as_str() {
            "--tiny" => {
                let p = cfg.progress;
                cfg = Config {
                    progress: p,
                    ..Config::tiny()
                };
            }
            "--quiet" => cfg.progress = false,
            "--seed" => {
                cfg.seed = val(i).parse().unwrap_or(1);
                i += 1;
            }
            "--speakers" => {
                cfg.speakers = val(i).parse().ok();
                i += 1;
            }
            "--holdout" => {
                cfg.holdout = val(i).parse().unwrap_or(0);
                i += 1;
            }
            "--threads" => {
                cfg.threads = val(i).parse().unwrap_or(2);
                i += 1;
            }
            "--epochs" => {
                cfg.generic_epochs = val(i).parse().unwrap_or(cfg.generic_epochs);
                i += 1;
            }
            "--sessions" => {
                cfg.sessions = val(i).parse().unwrap_or(cfg.sessions);
                i += 1;
            }
            "--formant-scale" => {
                cfg.variation.formant_scale = val(i).parse().unwrap_or(cfg.variation.formant_scale);
                i += 1;
            }
            "--tilt" => {
                cfg.variation.tilt = val(i).parse().unwrap_or(cfg.variation.tilt);
                i += 1;
            }
            "--closed-keep" => {
                cfg.closed_keep = val(i).parse().unwrap_or(cfg.closed_keep);
                i += 1;
            }
            "--noise-seconds" => {
                cfg.noise_seconds = val(i).parse().unwrap_or(cfg.noise_seconds);
                i += 1;
            }
            "--murmur-noise" => cfg.murmur_noise = true,
            "--diphone" => {
                diphone_dir = Some(val(i));
                i += 1;
            }
            "--diphone-sessions" => {
                cfg.diphone_sessions = val(i).parse().unwrap_or(cfg.diphone_sessions);
                i += 1;
            }
            "--diphone-sets" => cfg.diphone_sets = true,
            "--speaker-mix" => {
                cfg.speaker_mix = val(i).parse().unwrap_or(cfg.speaker_mix);
                i += 1;
            }
            "--hf" => {
                cfg.variation.hf = val(i).parse().unwrap_or(cfg.variation.hf);
                i += 1;
            }
            "--data" => {
                data = val(i);
                i += 1;
            }
            "--mouth" => {
                mouth = val(i);
                i += 1;
            }
            "--out" => {
                out = val(i);
                i += 1;
            }
            other => {
                eprintln!("voice-train: unknown argument {other}");
                return ExitCode::from(2);
            }
        }
        i += 1;
    }
    let read = |p: &str| std::fs::read_to_string(p).map_err(|e| format!("{p}: {e}"));
    let result = (|| -> Result<(), String> {
        let speakers = parse_speakers(&read(&data)?, &DUTCH)?;
        let keys = parse_keys(&read(&mouth)?)?;
        eprintln!(
            "[train] {} speakers from {data}, key shapes from {mouth}, seed {}",
            speakers.len(),
            cfg.seed
        );
        let voices = match &diphone_dir {
            Some(d) => load(std::path::Path::new(d))?,
            None => Vec::new(),
        };
        if !voices.is_empty() {
            eprintln!(
                "[train] {} diphone voices from {}: {}",
                voices.len(),
                diphone_dir.as_deref().unwrap_or(""),
                voices
                    .iter()
                    .map(|v| format!("{} ({} words)", v.name, v.words.len()))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
        let o = run_with(&speakers, &voices, &keys, &cfg);
        let bytes = o.bank.to_bytes();
        std::fs::write(&out, &bytes).map_err(|e| format!("{out}: {e}"))?;
        let labels: Vec<String> = o
            .bank
            .sets
            .iter()
            .map(|n| n.label_str().to_string())
            .collect();
        let manifest = serde_json::json!({
            "format": "VOXW v1 (docs/weights-format.md)",
            "sets": labels,
            "seed": cfg.seed,
            // Only what shapes the weights: showing progress does not.
            "config": format!("{:?}", Config { progress: false, ..cfg.clone() }),
            "trainingFrames": o.frames,
            "trainAccuracy": o.train_accuracy,
            "holdoutAccuracy": o.holdout_accuracy,
            "closedAccuracy": o.closed_accuracy,
            "speakersFrom": data,
            "diphoneVoices": voices.iter().map(|v| v.name.clone()).collect::<Vec<_>>(),
            "keyShapesFrom": mouth,
        });
        let mpath = out.trim_end_matches(".vxw").to_string() + ".json";
        std::fs::write(
            &mpath,
            serde_json::to_string_pretty(&manifest).unwrap_or_default() + "\n",
        )
        .map_err(|e| format!("{mpath}: {e}"))?;
        eprintln!(
            "[train] wrote {out} ({} bytes, {} sets) in {:.1} s; {} frames; train acc {:.3}; holdout acc {}; closed {:.3}",
            bytes.len(), o.bank.sets.len(), o.seconds, o.frames, o.train_accuracy,
            o.holdout_accuracy.map(|a| format!("{a:.3}")).unwrap_or("-".into()), o.closed_accuracy
        );
        Ok(())
    })();
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("voice-train: {e}");
            ExitCode::FAILURE
        }
    }
}
