//! Energy gate: an adaptive noise floor (falls at once, rises slowly) and a soft threshold above
//! it, so that silence and steady ambient noise give the closed mouth whatever the network says.

/// Initial noise floor, dBFS.
pub const FLOOR_INIT_DB: f32 = -70.0;
/// Rise of the floor per 32 ms frame while the level is above it, dB (about 8 dB/s; at a 16 ms
/// hop the rise per frame is halved, so that the floor rises as fast per second):
/// steady noise is gated within a few seconds, while a vowel 30 dB above the floor stays open
/// for about 4 s.
pub const FLOOR_RISE_DB: f32 = 0.25;
/// Gate starts opening this far above the floor, dB.
pub const OPEN_ABOVE_FLOOR_DB: f32 = 8.0;
/// Absolute level under which the gate stays shut, dBFS.
pub const ABSOLUTE_MIN_DB: f32 = -60.0;
/// Width of the soft transition, dB.
pub const SOFT_WIDTH_DB: f32 = 6.0;

/// Voice-activity gate state.
#[derive(Debug, Clone)]
pub struct Gate {
    floor_db: f32,
    rise_db: f32,
}

impl Default for Gate {
    fn default() -> Self {
        Gate::for_hop(512)
    }
}

impl Gate {
    /// A gate for frames every `hop` samples at 16 kHz (the floor's rise is per second).
    pub fn for_hop(hop: usize) -> Self {
        Gate {
            floor_db: FLOOR_INIT_DB,
            rise_db: FLOOR_RISE_DB * hop as f32 / 512.0,
        }
    }

    /// Current noise-floor estimate, dBFS.
    pub fn floor_db(&self) -> f32 {
        self.floor_db
    }

    /// Level at which the gate starts to open, dBFS (openness 0.5 is `SOFT_WIDTH_DB / 2` above).
    pub fn threshold_db(&self) -> f32 {
        (self.floor_db + OPEN_ABOVE_FLOOR_DB).max(ABSOLUTE_MIN_DB)
    }

    /// Updates with one frame level (dBFS, as in `Features::level_db`); returns openness 0..=1.
    pub fn update(&mut self, level_db: f32) -> f32 {
        let threshold = self.threshold_db();
        let g = ((level_db - threshold) / SOFT_WIDTH_DB).clamp(0.0, 1.0);
        if level_db < self.floor_db {
            self.floor_db = level_db.max(-100.0);
        } else {
            self.floor_db += (level_db - self.floor_db).min(self.rise_db);
        }
        g
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn silence_shut_speech_open_steady_noise_shuts() {
        let mut g = Gate::default();
        assert_eq!(g.update(-120.0), 0.0);
        assert_eq!(g.update(-20.0), 1.0);
        let mut g = Gate::default();
        // 10 s of steady -35 dBFS noise: the floor climbs to it and the gate closes.
        let mut last = 1.0;
        for _ in 0..300 {
            last = g.update(-35.0);
        }
        assert_eq!(last, 0.0);
        assert!((g.floor_db() + 35.0).abs() < 0.01);
        // Speech 25 dB over that noise opens it again.
        assert_eq!(g.update(-10.0), 1.0);
    }

    #[test]
    fn a_quiet_high_vowel_after_loud_speech_stays_open_at_either_hop() {
        // Two seconds of a loud vowel (-12 dBFS) after silence, then a quiet i or u 30 dB lower
        // (-42 dBFS): the floor has risen by the same 15.6 dB in 2 s at either hop, and the quiet
        // vowel still opens the gate fully. At 16 ms the old per-frame rise would have doubled
        // that climb and shut it.
        for hop in [512usize, 256] {
            let mut g = Gate::for_hop(hop);
            for _ in 0..16000 / hop * 2 {
                g.update(-80.0);
            }
            let frames = (2 * 16000 / hop) as u32;
            for _ in 0..frames {
                g.update(-12.0);
            }
            let climb = frames as f32 * FLOOR_RISE_DB * hop as f32 / 512.0;
            assert!((15.4..15.7).contains(&climb));
            assert!((g.floor_db() - (-80.0 + climb)).abs() < 0.01, "hop {hop}: floor {}", g.floor_db());
            assert_eq!(g.update(-42.0), 1.0, "hop {hop}");
        }
    }
}
