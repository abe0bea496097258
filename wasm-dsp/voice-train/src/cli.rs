//! The command lines of `voice-train` and `voice-bench`. Every flag must be known and every
//! value must parse and lie in its range: a bad one is refused with a message that names the
//! flag and the rule, never replaced by a default (issue 17 §3). The binaries print the error
//! and exit with status 2.

use std::fmt;

use crate::train::Config;
use voice::resample::Resampler;

/// Usage of `voice-train`, printed after a refused command line.
pub const TRAIN_USAGE: &str =
    "usage: voice-train [--tiny] [--seed N] [--speakers N] [--holdout K] [--threads N]
         [--epochs N] [--sessions N] [--formant-scale F] [--tilt A] [--hf P]
         [--closed-keep P] [--noise-seconds S] [--murmur-noise]
         [--diphone DIR] [--diphone-sessions N] [--speaker-mix R] [--diphone-sets]
         [--data CSV] [--mouth mouth.json] [--out FILE.vxw] [--quiet] [--check-args]";

/// Usage of `voice-bench`, printed after a refused command line.
pub const BENCH_USAGE: &str = "usage: voice-bench [WEIGHTS.vxw [RATE [SECONDS [REPS]]]]";

/// Speaker table read by default (`--data`).
pub const DATA_DEFAULT: &str = "static/models/voice/polsvannierop73.csv";
/// Key shapes read by default (`--mouth`).
pub const MOUTH_DEFAULT: &str = "static/models/mouth.json";
/// Bank written by default (`--out`).
pub const OUT_DEFAULT: &str = "static/models/voice/voices.vxw";
/// Weights `voice-bench` measures by default.
pub const BENCH_WEIGHTS_DEFAULT: &str = "static/models/voice/voices.vxw";

/// A refused command line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ArgError {
    /// A flag the program does not know (or, for `voice-bench`, an argument too many).
    Unknown(String),
    /// A flag that takes a value came last or was followed by another flag.
    MissingValue(&'static str),
    /// A value that does not parse or lies outside its range: flag, value, the rule it breaks.
    Invalid {
        flag: &'static str,
        value: String,
        rule: &'static str,
    },
    /// The same flag twice (the later one would silently win).
    Repeated(&'static str),
    /// `--tiny` after an option that it would silently undo (it replaces the whole training
    /// configuration).
    TinyAfter(&'static str),
}

impl fmt::Display for ArgError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ArgError::Unknown(a) => write!(f, "unknown argument {a}"),
            ArgError::MissingValue(flag) => write!(f, "{flag} needs a value"),
            ArgError::Invalid { flag, value, rule } => {
                write!(f, "{flag} must be {rule}, got \"{value}\"")
            }
            ArgError::Repeated(flag) => write!(f, "{flag} given twice"),
            ArgError::TinyAfter(flag) => write!(
                f,
                "--tiny must come before {flag} (it replaces the whole configuration)"
            ),
        }
    }
}

impl std::error::Error for ArgError {}

/// What a `voice-train` command line asks for.
#[derive(Clone, Debug)]
pub struct TrainArgs {
    /// Training settings.
    pub cfg: Config,
    /// Speaker table (`--data`).
    pub data: String,
    /// Key shapes (`--mouth`).
    pub mouth: String,
    /// Output bank (`--out`); its manifest goes next to it as `.json`.
    pub out: String,
    /// Diphone corpus (`--diphone`).
    pub diphone_dir: Option<String>,
    /// `--check-args`: only check the command line and exit (tools/lipsync/train.js does so
    /// before it spends minutes building the diphone corpus).
    pub check_only: bool,
}

const POSITIVE: &str = "a positive integer";
/// What `voice-bench` accepts as RATE: what the core's resampler accepts.
const RATE_RULE: &str =
    "an input rate the resampler supports (8000..=192000 Hz, at most 1024 phases)";

fn parse_int<T: std::str::FromStr + PartialOrd>(
    flag: &'static str,
    value: &str,
    min: T,
    rule: &'static str,
) -> Result<T, ArgError> {
    match value.parse::<T>() {
        Ok(v) if v >= min => Ok(v),
        _ => Err(ArgError::Invalid {
            flag,
            value: value.to_string(),
            rule,
        }),
    }
}

/// A finite number in `lo..=hi` (`hi_open`: `lo..hi`).
fn parse_num(
    flag: &'static str,
    value: &str,
    lo: f64,
    hi: f64,
    hi_open: bool,
    rule: &'static str,
) -> Result<f64, ArgError> {
    match value.parse::<f64>() {
        Ok(v) if v.is_finite() && v >= lo && (v < hi || (!hi_open && v == hi)) => Ok(v),
        _ => Err(ArgError::Invalid {
            flag,
            value: value.to_string(),
            rule,
        }),
    }
}

/// Every flag `voice-train` knows, with whether it takes a value.
const TRAIN_FLAGS: &[(&str, bool)] = &[
    ("--tiny", false),
    ("--quiet", false),
    ("--check-args", false),
    ("--murmur-noise", false),
    ("--diphone-sets", false),
    ("--seed", true),
    ("--speakers", true),
    ("--holdout", true),
    ("--threads", true),
    ("--epochs", true),
    ("--sessions", true),
    ("--formant-scale", true),
    ("--tilt", true),
    ("--hf", true),
    ("--closed-keep", true),
    ("--noise-seconds", true),
    ("--diphone", true),
    ("--diphone-sessions", true),
    ("--speaker-mix", true),
    ("--data", true),
    ("--mouth", true),
    ("--out", true),
];

/// Flags `--tiny` leaves alone (they are not part of the training configuration).
const OUTSIDE_CONFIG: &[&str] = &[
    "--quiet",
    "--check-args",
    "--diphone",
    "--data",
    "--mouth",
    "--out",
];

/// Parses the arguments of `voice-train` (without the program name). Without flags it gives
/// [`Config::full`] and the default paths, which build the shipped weights.
pub fn parse_train_args(args: &[String]) -> Result<TrainArgs, ArgError> {
    let mut a = TrainArgs {
        cfg: Config::full(),
        data: DATA_DEFAULT.to_string(),
        mouth: MOUTH_DEFAULT.to_string(),
        out: OUT_DEFAULT.to_string(),
        diphone_dir: None,
        check_only: false,
    };
    let mut seen: Vec<&'static str> = Vec::new();
    let mut first_config_flag: Option<&'static str> = None;
    let mut i = 0;
    while i < args.len() {
        let Some(&(flag, takes_value)) = TRAIN_FLAGS.iter().find(|f| f.0 == args[i]) else {
            return Err(ArgError::Unknown(args[i].clone()));
        };
        if seen.contains(&flag) {
            return Err(ArgError::Repeated(flag));
        }
        seen.push(flag);
        let value = if takes_value {
            i += 1;
            match args.get(i) {
                // A value never starts with "--": that is the next flag, and this one's value
                // is missing.
                Some(v) if !v.is_empty() && !v.starts_with("--") => v.as_str(),
                _ => return Err(ArgError::MissingValue(flag)),
            }
        } else {
            ""
        };
        if flag == "--tiny" {
            if let Some(f) = first_config_flag {
                return Err(ArgError::TinyAfter(f));
            }
        } else if first_config_flag.is_none() && !OUTSIDE_CONFIG.contains(&flag) {
            first_config_flag = Some(flag);
        }
        let cfg = &mut a.cfg;
        match flag {
            "--tiny" => {
                *cfg = Config {
                    progress: cfg.progress,
                    ..Config::tiny()
                }
            }
            "--quiet" => cfg.progress = false,
            "--check-args" => a.check_only = true,
            "--murmur-noise" => cfg.murmur_noise = true,
            "--diphone-sets" => cfg.diphone_sets = true,
            "--seed" => cfg.seed = parse_int(flag, value, 0, "a non-negative integer")?,
            "--speakers" => cfg.speakers = Some(parse_int(flag, value, 1, POSITIVE)?),
            "--holdout" => {
                let rule = "0 (none) or an integer of at least 2";
                cfg.holdout = parse_int(flag, value, 0, rule)?;
                // Holding out every speaker would leave the generic network nothing to learn.
                if cfg.holdout == 1 {
                    return Err(ArgError::Invalid {
                        flag,
                        value: value.to_string(),
                        rule,
                    });
                }
            }
            "--threads" => cfg.threads = parse_int(flag, value, 1, POSITIVE)?,
            "--epochs" => cfg.generic_epochs = parse_int(flag, value, 1, POSITIVE)?,
            "--sessions" => cfg.sessions = parse_int(flag, value, 1, POSITIVE)?,
            "--diphone-sessions" => cfg.diphone_sessions = parse_int(flag, value, 1, POSITIVE)?,
            "--formant-scale" => {
                let rule = "a number from 0 up to (not including) 1";
                cfg.variation.formant_scale = parse_num(flag, value, 0.0, 1.0, true, rule)?;
            }
            "--tilt" => {
                cfg.variation.tilt =
                    parse_num(flag, value, 0.0, 1.0, false, "a number from 0 to 1")?
            }
            "--hf" => {
                let rule = "a probability from 0 to 1";
                cfg.variation.hf = parse_num(flag, value, 0.0, 1.0, false, rule)?;
            }
            "--closed-keep" => {
                let rule = "a share from 0 to 1";
                cfg.closed_keep = parse_num(flag, value, 0.0, 1.0, false, rule)?;
            }
            "--noise-seconds" => {
                let rule = "a non-negative number of seconds";
                cfg.noise_seconds = parse_num(flag, value, 0.0, f64::INFINITY, true, rule)?;
            }
            "--speaker-mix" => {
                let rule = "a non-negative number";
                cfg.speaker_mix = parse_num(flag, value, 0.0, f64::INFINITY, true, rule)?;
            }
            "--diphone" => a.diphone_dir = Some(value.to_string()),
            "--data" => a.data = value.to_string(),
            "--mouth" => a.mouth = value.to_string(),
            "--out" => a.out = value.to_string(),
            _ => unreachable!("every flag of TRAIN_FLAGS is handled"),
        }
        i += 1;
    }
    Ok(a)
}

/// What a `voice-bench` command line asks for.
#[derive(Clone, Debug, PartialEq)]
pub struct BenchArgs {
    /// Weights file to measure.
    pub weights: String,
    /// Input rate, Hz.
    pub rate_hz: u32,
    /// Seconds of input.
    pub seconds: f64,
    /// Runs; the best is reported.
    pub reps: usize,
}

/// Parses the positional arguments of `voice-bench` (without the program name); missing ones
/// take their defaults (voices.vxw, 48000 Hz, 20 s, 5 runs).
pub fn parse_bench_args(args: &[String]) -> Result<BenchArgs, ArgError> {
    if let Some(extra) = args.get(4) {
        return Err(ArgError::Unknown(extra.clone()));
    }
    if let Some(flag) = args.iter().find(|a| a.starts_with("--")) {
        return Err(ArgError::Unknown(flag.clone()));
    }
    let rate_hz = match args.get(1) {
        None => 48_000,
        Some(v) => {
            let invalid = || ArgError::Invalid {
                flag: "RATE",
                value: v.clone(),
                rule: RATE_RULE,
            };
            let rate = v.parse::<u32>().map_err(|_| invalid())?;
            Resampler::new(rate).map_err(|_| invalid())?;
            rate
        }
    };
    let seconds = match args.get(2) {
        None => 20.0,
        Some(v) => {
            let rule = "a positive number of seconds";
            let s = parse_num("SECONDS", v, 0.0, f64::INFINITY, true, rule)?;
            if s == 0.0 {
                return Err(ArgError::Invalid {
                    flag: "SECONDS",
                    value: v.clone(),
                    rule,
                });
            }
            s
        }
    };
    let reps = match args.get(3) {
        None => 5,
        Some(v) => parse_int("REPS", v, 1, POSITIVE)?,
    };
    Ok(BenchArgs {
        weights: args
            .first()
            .cloned()
            .unwrap_or_else(|| BENCH_WEIGHTS_DEFAULT.to_string()),
        rate_hz,
        seconds,
        reps,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(s: &str) -> Vec<String> {
        s.split_whitespace().map(String::from).collect()
    }

    fn train(s: &str) -> Result<TrainArgs, ArgError> {
        parse_train_args(&args(s))
    }

    fn err(s: &str) -> String {
        train(s).expect_err(s).to_string()
    }

    #[test]
    fn no_flags_build_the_shipped_weights() {
        let a = train("").unwrap();
        assert_eq!(format!("{:?}", a.cfg), format!("{:?}", Config::full()));
        assert_eq!(a.data, DATA_DEFAULT);
        assert_eq!(a.mouth, MOUTH_DEFAULT);
        assert_eq!(a.out, OUT_DEFAULT);
        assert_eq!(a.diphone_dir, None);
        assert!(!a.check_only);
    }

    #[test]
    fn every_valid_flag_sets_its_field() {
        let a = train(
            "--tiny --quiet --seed 7 --speakers 4 --holdout 3 --threads 1 --epochs 2 --sessions 3 \
             --formant-scale 0.05 --tilt 0.25 --hf 0.5 --closed-keep 0.1 --noise-seconds 0 \
             --murmur-noise --diphone d --diphone-sessions 9 --speaker-mix 1.5 --diphone-sets \
             --data x.csv --mouth m.json --out o.vxw --check-args",
        )
        .unwrap();
        let c = &a.cfg;
        assert_eq!(
            (
                c.seed,
                c.speakers,
                c.holdout,
                c.threads,
                c.generic_epochs,
                c.sessions
            ),
            (7, Some(4), 3, 1, 2, 3)
        );
        assert_eq!(
            (c.variation.formant_scale, c.variation.tilt, c.variation.hf),
            (0.05, 0.25, 0.5)
        );
        assert_eq!(
            (c.closed_keep, c.noise_seconds, c.speaker_mix),
            (0.1, 0.0, 1.5)
        );
        assert_eq!(c.diphone_sessions, 9);
        assert!(c.murmur_noise && c.diphone_sets && !c.progress && a.check_only);
        // What --tiny sets and no flag changed.
        assert_eq!((c.events, c.speaker_epochs), (8, 1));
        assert_eq!(a.diphone_dir.as_deref(), Some("d"));
        assert_eq!(
            (a.data.as_str(), a.mouth.as_str(), a.out.as_str()),
            ("x.csv", "m.json", "o.vxw")
        );
    }

    #[test]
    fn tiny_keeps_quiet_and_the_paths_given_before_it() {
        let a = train("--quiet --out o.vxw --diphone d --tiny").unwrap();
        assert!(!a.cfg.progress);
        assert_eq!(a.cfg.speakers, Some(3));
        assert_eq!(
            (a.out.as_str(), a.diphone_dir.as_deref()),
            ("o.vxw", Some("d"))
        );
    }

    #[test]
    fn values_that_do_not_parse_are_refused_naming_flag_rule_and_value() {
        assert_eq!(
            err("--epochs abc"),
            "--epochs must be a positive integer, got \"abc\""
        );
        assert_eq!(
            err("--seed -1"),
            "--seed must be a non-negative integer, got \"-1\""
        );
        assert_eq!(
            err("--seed 1.5"),
            "--seed must be a non-negative integer, got \"1.5\""
        );
        assert_eq!(
            err("--threads two"),
            "--threads must be a positive integer, got \"two\""
        );
        assert_eq!(
            err("--tilt x"),
            "--tilt must be a number from 0 to 1, got \"x\""
        );
        assert_eq!(
            err("--speaker-mix NaN"),
            "--speaker-mix must be a non-negative number, got \"NaN\""
        );
        assert_eq!(
            err("--noise-seconds inf"),
            "--noise-seconds must be a non-negative number of seconds, got \"inf\""
        );
    }

    #[test]
    fn values_out_of_range_are_refused() {
        assert_eq!(
            err("--epochs 0"),
            "--epochs must be a positive integer, got \"0\""
        );
        assert_eq!(
            err("--sessions 0"),
            "--sessions must be a positive integer, got \"0\""
        );
        assert_eq!(
            err("--speakers 0"),
            "--speakers must be a positive integer, got \"0\""
        );
        assert_eq!(
            err("--threads 0"),
            "--threads must be a positive integer, got \"0\""
        );
        assert_eq!(
            err("--diphone-sessions 0"),
            "--diphone-sessions must be a positive integer, got \"0\""
        );
        assert_eq!(
            err("--holdout 1"),
            "--holdout must be 0 (none) or an integer of at least 2, got \"1\""
        );
        assert_eq!(
            err("--closed-keep 1.5"),
            "--closed-keep must be a share from 0 to 1, got \"1.5\""
        );
        assert_eq!(
            err("--hf -0.1"),
            "--hf must be a probability from 0 to 1, got \"-0.1\""
        );
        assert_eq!(
            err("--formant-scale 1"),
            "--formant-scale must be a number from 0 up to (not including) 1, got \"1\""
        );
        assert_eq!(
            err("--noise-seconds -1"),
            "--noise-seconds must be a non-negative number of seconds, got \"-1\""
        );
        // The ends of the closed ranges are accepted.
        let a = train("--closed-keep 0 --hf 1 --tilt 1 --holdout 0 --formant-scale 0").unwrap();
        assert_eq!(
            (a.cfg.closed_keep, a.cfg.variation.hf, a.cfg.holdout),
            (0.0, 1.0, 0)
        );
    }

    #[test]
    fn missing_values_unknown_and_repeated_flags_are_refused() {
        assert_eq!(err("--epochs"), "--epochs needs a value");
        assert_eq!(err("--out --quiet"), "--out needs a value");
        assert_eq!(err("--diphone"), "--diphone needs a value");
        assert_eq!(
            train_with(&["--data", ""]).unwrap_err(),
            ArgError::MissingValue("--data")
        );
        assert_eq!(err("--epoch 3"), "unknown argument --epoch");
        assert_eq!(err("extra"), "unknown argument extra");
        assert_eq!(err("--seed 1 --seed 2"), "--seed given twice");
        assert_eq!(
            err("--epochs 5 --tiny"),
            "--tiny must come before --epochs (it replaces the whole configuration)"
        );
    }

    fn train_with(a: &[&str]) -> Result<TrainArgs, ArgError> {
        parse_train_args(&a.iter().map(|s| s.to_string()).collect::<Vec<_>>())
    }

    #[test]
    fn bench_arguments_default_parse_and_refuse() {
        let d = parse_bench_args(&[]).unwrap();
        assert_eq!(
            d,
            BenchArgs {
                weights: BENCH_WEIGHTS_DEFAULT.into(),
                rate_hz: 48_000,
                seconds: 20.0,
                reps: 5
            }
        );
        let a = parse_bench_args(&args("w.vxw 44100 2.5 3")).unwrap();
        assert_eq!(
            (a.weights.as_str(), a.rate_hz, a.seconds, a.reps),
            ("w.vxw", 44_100, 2.5, 3)
        );
        let e = |s: &str| parse_bench_args(&args(s)).unwrap_err().to_string();
        assert_eq!(e("w 48k"), format!("RATE must be {RATE_RULE}, got \"48k\""));
        assert_eq!(
            e("w 4000"),
            format!("RATE must be {RATE_RULE}, got \"4000\"")
        );
        assert_eq!(
            e("w 16000 0"),
            "SECONDS must be a positive number of seconds, got \"0\""
        );
        assert_eq!(
            e("w 16000 1 0"),
            "REPS must be a positive integer, got \"0\""
        );
        assert_eq!(e("w 16000 1 2 3"), "unknown argument 3");
        assert_eq!(e("--reps 3"), "unknown argument --reps");
        assert_eq!(e("w -5"), format!("RATE must be {RATE_RULE}, got \"-5\""));
    }
}
