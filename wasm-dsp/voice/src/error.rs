//! Typed errors of the core. Every error has a stable negative code (returned across the wasm
//! boundary) and a message that states the rule; the table is repeated in `docs/voice.md`.

#[cfg(target_arch = "wasm32")]
use core::sync::atomic::{AtomicU32, Ordering};

/// Everything that can go wrong in the core.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(i32)]
pub enum VoiceError {
    /// The handle does not name a live analyzer.
    BadHandle = -1,
    /// All analyzer slots are in use.
    TooManyInstances = -2,
    /// Input rate outside 8000..=192000 Hz or needing more than 1024 polyphase phases.
    RateUnsupported = -3,
    /// Hop must be 256 or 512 samples.
    HopUnsupported = -4,
    /// A block longer than `MAX_BLOCK` samples was pushed.
    BlockTooLarge = -5,
    /// A null pointer or a length that does not fit was passed.
    BadPointer = -6,
    /// Weights shorter than the fixed header.
    WeightsTooShort = -10,
    /// Weights do not start with the magic `VOXW`.
    WeightsMagic = -11,
    /// Weights format version is not supported.
    WeightsVersion = -12,
    /// Layer sizes, LPC order or frame length differ from this build.
    WeightsShape = -13,
    /// Byte length differs from the one the header implies.
    WeightsLength = -14,
    /// CRC-32 of the content does not match the trailer.
    WeightsChecksum = -15,
    /// A weight is NaN or infinite.
    WeightsNonFinite = -16,
    /// Set count is 0 or above 255.
    WeightsCount = -17,
    /// Speaker-model classes, cepstra, context, hop, LPC order or frame length differ from this build.
    SpeakerShape = -18,
    /// No weights have been loaded.
    NoWeights = -20,
    /// Weight-set index out of range.
    SetIndex = -21,
    /// Enrolment found fewer than five voiced segments.
    EnrolSegments = -30,
    /// A vowel has fewer than `MIN_ENROL_FRAMES` voiced frames.
    EnrolFrames = -31,
    /// Vowel index must be 0..=4 (a, i, u, e, o) or -1.
    VowelIndex = -32,
    /// The five enrolment vowels are not separable (detail: the vowel to redo, the one it resembles).
    EnrolConfused = -33,
    /// Output buffer too small.
    BufferTooSmall = -40,
}

// The last error's detail. The wasm module runs on one thread: two atomics. Natively (tests, the
// benches) each thread keeps its own, so that tests running side by side do not read each
// other's detail.
#[cfg(target_arch = "wasm32")]
static DETAIL_EXPECTED: AtomicU32 = AtomicU32::new(0);
#[cfg(target_arch = "wasm32")]
static DETAIL_GOT: AtomicU32 = AtomicU32::new(0);
#[cfg(not(target_arch = "wasm32"))]
std::thread_local! {
    static DETAIL: core::cell::Cell<(u32, u32)> = const { core::cell::Cell::new((0, 0)) };
}

fn set_detail(expected: u32, got: u32) {
    #[cfg(target_arch = "wasm32")]
    {
        DETAIL_EXPECTED.store(expected, Ordering::Relaxed);
        DETAIL_GOT.store(got, Ordering::Relaxed);
    }
    #[cfg(not(target_arch = "wasm32"))]
    DETAIL.with(|d| d.set((expected, got)));
}

impl VoiceError {
    /// The stable numeric code.
    pub fn code(self) -> i32 {
        self as i32
    }

    /// A message stating the rule that was broken.
    pub fn message(self) -> &'static str {
        match self {
            VoiceError::BadHandle => "ERR_BAD_HANDLE: handle does not name a live analyzer",
            VoiceError::TooManyInstances => "ERR_TOO_MANY_INSTANCES: at most 16 analyzers at once",
            VoiceError::RateUnsupported => {
                "ERR_RATE_UNSUPPORTED: sample rate must be 8000..=192000 Hz and 16000/gcd(16000, rate) <= 1024"
            }
            VoiceError::HopUnsupported => "ERR_HOP_UNSUPPORTED: hop must be 256 or 512 samples",
            VoiceError::BlockTooLarge => "ERR_BLOCK_TOO_LARGE: at most 8192 samples per push",
            VoiceError::BadPointer => "ERR_BAD_POINTER: null pointer or impossible length",
            VoiceError::WeightsTooShort => "ERR_WEIGHTS_TOO_SHORT: shorter than the 20-byte header",
            VoiceError::WeightsMagic => "ERR_WEIGHTS_MAGIC: weights must start with 'VOXW'",
            VoiceError::WeightsVersion => "ERR_WEIGHTS_VERSION: only weights format versions 1 (paper network) and 2 (speaker model) are supported",
            VoiceError::WeightsShape => {
                "ERR_WEIGHTS_SHAPE: expected 20 inputs, 20 hidden, 13 outputs, 6 keys, LPC order 16, frame 512"
            }
            VoiceError::WeightsLength => "ERR_WEIGHTS_LENGTH: byte length differs from the header's",
            VoiceError::WeightsChecksum => "ERR_WEIGHTS_CHECKSUM: CRC-32 trailer does not match the content",
            VoiceError::WeightsNonFinite => "ERR_WEIGHTS_NON_FINITE: a weight is NaN or infinite",
            VoiceError::WeightsCount => "ERR_WEIGHTS_COUNT: set count must be 1..=255",
            VoiceError::SpeakerShape => {
                "ERR_SPEAKER_SHAPE: expected 8 classes, 20 cepstra, 5 frames of context, hop 256, LPC order 16, frame 512, a mel all-pass coefficient of at most 0.9 (detail x1000)"
            }
            VoiceError::NoWeights => "ERR_NO_WEIGHTS: load weights before analysing",
            VoiceError::SetIndex => "ERR_SET_INDEX: weight-set index out of range",
            VoiceError::EnrolSegments => "ERR_ENROL_SEGMENTS: expected 5 voiced segments (a i u e o)",
            VoiceError::EnrolFrames => "ERR_ENROL_FRAMES: each vowel needs at least 4 voiced frames",
            VoiceError::VowelIndex => "ERR_VOWEL_INDEX: vowel must be 0..=4 (a i u e o) or -1",
            VoiceError::EnrolConfused => {
                "ERR_ENROL_CONFUSED: two enrolment vowels sound alike: redo the vowel named first"
            }
            VoiceError::BufferTooSmall => "ERR_BUFFER_TOO_SMALL: output buffer too small",
        }
    }

    /// Records the expected and actual value of the last error, for messages like
    /// "expected 8192 samples, got 9000" built by the caller.
    pub fn with_detail(self, expected: u32, got: u32) -> Self {
        set_detail(expected, got);
        self
    }

    /// Maps a numeric code back to the error.
    pub fn from_code(code: i32) -> Option<Self> {
        use VoiceError::*;
        [
            BadHandle,
            TooManyInstances,
            RateUnsupported,
            HopUnsupported,
            BlockTooLarge,
            BadPointer,
            WeightsTooShort,
            WeightsMagic,
            WeightsVersion,
            WeightsShape,
            WeightsLength,
            WeightsChecksum,
            WeightsNonFinite,
            WeightsCount,
            SpeakerShape,
            NoWeights,
            SetIndex,
            EnrolSegments,
            EnrolFrames,
            VowelIndex,
            EnrolConfused,
            BufferTooSmall,
        ]
        .into_iter()
        .find(|e| e.code() == code)
    }
}

/// (expected, got) recorded by the last [`VoiceError::with_detail`].
pub fn last_detail() -> (u32, u32) {
    #[cfg(target_arch = "wasm32")]
    return (
        DETAIL_EXPECTED.load(Ordering::Relaxed),
        DETAIL_GOT.load(Ordering::Relaxed),
    );
    #[cfg(not(target_arch = "wasm32"))]
    DETAIL.with(|d| d.get())
}

impl core::fmt::Display for VoiceError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.message())
    }
}

#[cfg(not(target_arch = "wasm32"))]
impl std::error::Error for VoiceError {}
