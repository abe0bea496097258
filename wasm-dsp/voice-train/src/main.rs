//! `voice-train`: builds `static/models/voice/voices.vxw` (generic set + one per speaker).
//!
//! Usage: `voice-train [--tiny] [--seed N] [--speakers N] [--holdout K] [--threads N]
//!         [--epochs N] [--sessions N] [--formant-scale F] [--tilt A] [--hf P]
//!         [--closed-keep P] [--noise-seconds S] [--murmur-noise]
//!         [--diphone DIR] [--diphone-sessions N] [--speaker-mix R] [--diphone-sets]
//!         [--data CSV] [--mouth mouth.json] [--out FILE.vxw] [--quiet] [--check-args]`
//! (the training-data options are described at `corpus::Variation` and `train::Config`; their
//! defaults build the shipped weights, and docs/voice.md records what the others gave). A flag
//! that is unknown, repeated or lacks its value, or a value that does not parse or is out of
//! range, is refused with exit status 2 (`voice_train::cli`); `--check-args` only checks.

use std::process::ExitCode;

use voice_train::cli::{parse_train_args, TrainArgs, TRAIN_USAGE};
use voice_train::corpus::{parse_keys, parse_speakers, DUTCH};
use voice_train::diphone::load;
use voice_train::train::{run_with, Config};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let TrainArgs {
        cfg,
        data,
        mouth,
        out,
        diphone_dir,
        check_only,
    } = match parse_train_args(&args) {
        Ok(a) => a,
        Err(e) => {
            eprintln!("voice-train: {e}\n{TRAIN_USAGE}");
            return ExitCode::from(2);
        }
    };
    if check_only {
        return ExitCode::SUCCESS;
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
