//! Raw `extern "C"` exports over linear memory, for the AudioWorklet (no TextDecoder, no glue)
//! and the Node CLI. Functions return a non-negative value on success and a negative
//! [`VoiceError`] code on failure; nothing panics across the boundary.
//!
//! Typical use: `h = voice_create(48000, 512)`; copy a weights file to `voice_alloc(len)` and call
//! `voice_load_weights(h, ptr, len)`; per audio block write samples to `voice_input_ptr(h)` and
//! call `n = voice_push(h, count)`; read `n` records of `RECORD_LEN` floats at
//! `voice_records_ptr(h)`.

use alloc::boxed::Box;
use alloc::vec;
use alloc::vec::Vec;

use crate::adapt;
use crate::analyzer::Analyzer;
use crate::consts::*;
use crate::error::{last_detail, VoiceError};
use crate::speaker::SpeakerModel;
use crate::weights::{Bank, KEYS_LEN};

/// Most analyzers alive at once.
pub const MAX_INSTANCES: usize = 16;

struct Slot {
    an: Analyzer,
    /// Enrolment capture, shown the scheduled frames of `an` by [`voice_push`], and its last result.
    enrol: adapt::Enrolment,
    export: Vec<u8>,
}

type Slots = Vec<Option<Box<Slot>>>;

#[cfg(not(target_arch = "wasm32"))]
static SLOTS: std::sync::Mutex<Slots> = std::sync::Mutex::new(Vec::new());

#[cfg(not(target_arch = "wasm32"))]
fn slots<R>(f: impl FnOnce(&mut Slots) -> R) -> R {
    let mut g = SLOTS.lock().unwrap_or_else(|e| e.into_inner());
    f(&mut g)
}

#[cfg(target_arch = "wasm32")]
struct SingleThread(core::cell::UnsafeCell<Slots>);
// SAFETY: wasm32-unknown-unknown without the atomics feature has exactly one thread.
#[cfg(target_arch = "wasm32")]
unsafe impl Sync for SingleThread {}
#[cfg(target_arch = "wasm32")]
static SLOTS: SingleThread = SingleThread(core::cell::UnsafeCell::new(Vec::new()));

#[cfg(target_arch = "wasm32")]
fn slots<R>(f: impl FnOnce(&mut Slots) -> R) -> R {
    // SAFETY: single thread, and no export re-enters another while `f` runs.
    f(unsafe { &mut *SLOTS.0.get() })
}

/// The slot of handle `h`, or null. One non-inlined lookup shared by every export (code size).
/// The slot lives in a `Box`, so the pointer stays valid until `voice_destroy(h)` even if the
/// table grows; using one handle from two threads at once is the caller's error, as with any
/// handle API (wasm32 has one thread).
#[inline(never)]
fn slot_ptr(h: i32) -> *mut Slot {
    slots(|slots| {
        let idx = (h as usize).wrapping_sub(1);
        match slots.get_mut(idx) {
            Some(Some(s)) if h > 0 => &mut **s as *mut Slot,
            _ => core::ptr::null_mut(),
        }
    })
}

fn with<R>(h: i32, f: impl FnOnce(&mut Slot) -> Result<R, VoiceError>) -> Result<R, VoiceError> {
    let p = slot_ptr(h);
    if p.is_null() {
        return Err(VoiceError::BadHandle);
    }
    // SAFETY: non-null pointers from `slot_ptr` point into a live Box (see above).
    f(unsafe { &mut *p })
}

fn code<T: TryInto<i32>>(r: Result<T, VoiceError>) -> i32 {
    match r {
        Ok(v) => v.try_into().unwrap_or(i32::MAX),
        Err(e) => e.code(),
    }
}

/// Constants by id: 0 sample rate, 1 frame length, 2 default hop, 3 LPC order, 4 cepstrum length,
/// 5 hidden units, 6 mouth length, 7 key count, 8 record length, 9 max block, 10 max frames per
/// push, 11 weights version, 12 max instances, 13 enrolment result head length. Unknown id: -1.
#[no_mangle]
pub extern "C" fn voice_constant(id: i32) -> i32 {
    let v = match id {
        0 => SAMPLE_RATE_HZ as usize,
        1 => FRAME_LEN,
        2 => HOP_DEFAULT,
        3 => LPC_ORDER,
        4 => CEPSTRUM_LEN,
        5 => HIDDEN_LEN,
        6 => MOUTH_LEN,
        7 => KEY_COUNT,
        8 => RECORD_LEN,
        9 => MAX_BLOCK,
        10 => MAX_FRAMES_PER_PUSH,
        11 => crate::weights::VERSION as usize,
        12 => MAX_INSTANCES,
        13 => adapt::RESULT_HEAD,
        14 => crate::speaker::VERSION as usize,
        15 => crate::speaker::CLASSES,
        16 => crate::speaker::CONTEXT,
        17 => crate::speaker::HOP,
        _ => return -1,
    };
    v as i32
}

/// Allocates `len` bytes (8-byte aligned) for the caller to fill; null if impossible.
#[no_mangle]
pub extern "C" fn voice_alloc(len: usize) -> *mut u8 {
    match alloc::alloc::Layout::from_size_align(len.max(1), 8) {
        // SAFETY: the layout has non-zero size.
        Ok(l) => unsafe { alloc::alloc::alloc(l) },
        Err(_) => core::ptr::null_mut(),
    }
}

/// Frees memory from [`voice_alloc`] with the same `len`.
///
/// # Safety
/// `ptr` must come from `voice_alloc(len)` and not have been freed.
#[no_mangle]
pub unsafe extern "C" fn voice_free(ptr: *mut u8, len: usize) {
    if ptr.is_null() {
        return;
    }
    if let Ok(l) = alloc::alloc::Layout::from_size_align(len.max(1), 8) {
        alloc::alloc::dealloc(ptr, l);
    }
}

/// Creates an analyzer for input at `rate_hz` with hop 256 or 512; returns a handle >= 1.
#[no_mangle]
pub extern "C" fn voice_create(rate_hz: u32, hop: u32) -> i32 {
    let an = match Analyzer::new(rate_hz, hop as usize) {
        Ok(a) => a,
        Err(e) => return e.code(),
    };
    slots(|slots| {
        let slot = Some(Box::new(Slot {
            an,
            enrol: adapt::Enrolment::default(),
            export: Vec::new(),
        }));
        if let Some(i) = slots.iter().position(|s| s.is_none()) {
            slots[i] = slot;
            return i as i32 + 1;
        }
        if slots.len() >= MAX_INSTANCES {
            return VoiceError::TooManyInstances.code();
        }
        slots.push(slot);
        slots.len() as i32
    })
}

/// Destroys an analyzer; its pointers become invalid.
#[no_mangle]
pub extern "C" fn voice_destroy(h: i32) -> i32 {
    slots(|slots| {
        let idx = (h as usize).wrapping_sub(1);
        match slots.get_mut(idx) {
            Some(s @ Some(_)) if h > 0 => {
                *s = None;
                0
            }
            _ => VoiceError::BadHandle.code(),
        }
    })
}

/// Clears signal history (see `Analyzer::reset`).
#[no_mangle]
pub extern "C" fn voice_reset(h: i32) -> i32 {
    code(with(h, |s| {
        s.an.reset();
        Ok(0)
    }))
}

/// Loads a weights file from `len` bytes at `ptr`; returns the set count.
///
/// # Safety
/// `ptr..ptr+len` must be readable memory.
#[no_mangle]
pub unsafe extern "C" fn voice_load_weights(h: i32, ptr: *const u8, len: usize) -> i32 {
    if ptr.is_null() && len > 0 {
        return VoiceError::BadPointer.code();
    }
    let data: &[u8] = if len == 0 {
        &[]
    } else {
        core::slice::from_raw_parts(ptr, len)
    };
    code(with(h, |s| {
        // Version 2 is the speaker model; version 1 (and anything else, for its errors) the bank.
        if data.len() >= 6 && data[4..6] == crate::speaker::VERSION.to_le_bytes() {
            s.an.load_speaker(SpeakerModel::parse(data)?);
            // Its frames come every 16 ms: the enrolment's frame-count rules count double.
            s.enrol.set_scale(FRAME_LEN / crate::speaker::HOP);
            return Ok(1);
        }
        let bank = Bank::parse(data)?;
        let n = bank.sets.len();
        s.an.load(bank);
        Ok(n)
    }))
}

/// Format version of the loaded weights: 1 (the paper's network) or 2 (the speaker model).
#[no_mangle]
pub extern "C" fn voice_model_version(h: i32) -> i32 {
    code(with(h, |s| match (s.an.speaker(), s.an.bank()) {
        (Some(_), _) => Ok(crate::speaker::VERSION as usize),
        (None, Some(_)) => Ok(crate::weights::VERSION as usize),
        _ => Err(VoiceError::NoWeights),
    }))
}

/// Whether the loaded speaker model holds an enrolment (1) or not (0); 0 for the paper's network.
#[no_mangle]
pub extern "C" fn voice_enrolled(h: i32) -> i32 {
    code(with(h, |s| {
        Ok(s.an.speaker().is_some_and(|(m, _)| m.enrol.is_some()) as usize)
    }))
}

/// Number of loaded weight sets.
#[no_mangle]
pub extern "C" fn voice_set_count(h: i32) -> i32 {
    code(with(h, |s| match (s.an.speaker(), s.an.bank()) {
        (Some(_), _) => Ok(1),
        (None, Some(b)) => Ok(b.sets.len()),
        _ => Err(VoiceError::NoWeights),
    }))
}

/// Selects weight set `index` (also resets the speaker mean to that set's mean).
#[no_mangle]
pub extern "C" fn voice_select(h: i32, index: i32) -> i32 {
    code(with(h, |s| {
        if index < 0 {
            return Err(VoiceError::SetIndex);
        }
        if s.an.speaker().is_some() {
            // One model: set 0 is it, its enrolment kept.
            return if index == 0 {
                Ok(0)
            } else {
                Err(VoiceError::SetIndex.with_detail(1, index as u32))
            };
        }
        s.an.select(index as usize).map(|_| index as usize)
    }))
}

/// Index of the active weight set.
#[no_mangle]
pub extern "C" fn voice_active_index(h: i32) -> i32 {
    code(with(h, |s| Ok(s.an.active_index())))
}

/// Pointer to the 16-byte ASCII label of set `index` (zero-padded); null if out of range.
#[no_mangle]
pub extern "C" fn voice_label_ptr(h: i32, index: i32) -> *const u8 {
    with(h, |s| {
        if let Some((m, _)) = s.an.speaker() {
            return if index == 0 {
                Ok(m.label.as_ptr())
            } else {
                Err(VoiceError::SetIndex)
            };
        }
        let b = s.an.bank().ok_or(VoiceError::NoWeights)?;
        b.sets
            .get(index as usize)
            .map(|n| n.label.as_ptr())
            .ok_or(VoiceError::SetIndex)
    })
    .unwrap_or(core::ptr::null())
}

/// Pointer to the key shapes (6 x 13 f32: a i u e o closed) of the loaded weights; null if none.
#[no_mangle]
pub extern "C" fn voice_keys_ptr(h: i32) -> *const f32 {
    with(h, |s| {
        s.an.keys()
            .map(|k| k.as_ptr() as *const f32)
            .ok_or(VoiceError::NoWeights)
    })
    .unwrap_or(core::ptr::null())
}

/// Byte length of the key-shape table (for checks on the JS side).
#[no_mangle]
pub extern "C" fn voice_keys_len() -> i32 {
    KEYS_LEN as i32
}

/// Pointer to the input block buffer (`MAX_BLOCK` f32).
#[no_mangle]
pub extern "C" fn voice_input_ptr(h: i32) -> *mut f32 {
    with(h, |s| Ok(s.an.input.as_mut_ptr())).unwrap_or(core::ptr::null_mut())
}

/// Analyses the first `n` samples of the input buffer; returns the number of frame records.
#[no_mangle]
pub extern "C" fn voice_push(h: i32, n: u32) -> i32 {
    code(with(h, |s| {
        s.an.push_input_observed(n as usize, &mut s.enrol)
    }))
}

/// Pointer to the frame records of the last push (`RECORD_LEN` f32 each:
/// rms, gate, vowel, level dB, mouth x13, cepstrum x20).
#[no_mangle]
pub extern "C" fn voice_records_ptr(h: i32) -> *const f32 {
    with(h, |s| Ok(s.an.records.as_ptr())).unwrap_or(core::ptr::null())
}

/// Pointer to two f64 per frame record of the last push: the frame's window centre in 16 kHz
/// samples since creation or reset (its time is that / 16000 s of input time; frames are not
/// evenly spaced once onset frames occur), and flags (1 = onset frame).
#[no_mangle]
pub extern "C" fn voice_frame_info_ptr(h: i32) -> *const f64 {
    with(h, |s| Ok(s.an.frame_info.as_ptr())).unwrap_or(core::ptr::null())
}

/// Enables (1) or disables (0) onset frames (on by default; see `analyzer::ONSET_BLOCK`).
#[no_mangle]
pub extern "C" fn voice_set_onset(h: i32, enabled: i32) -> i32 {
    code(with(h, |s| {
        s.an.set_onset(enabled != 0);
        Ok(0)
    }))
}

/// Frames analysed since creation or reset (as f64 so that JS gets an exact integer).
#[no_mangle]
pub extern "C" fn voice_frames_total(h: i32) -> f64 {
    with(h, |s| Ok(s.an.frames_total as f64)).unwrap_or(-1.0)
}

/// Sets the smoothing coefficient (1 = none).
#[no_mangle]
pub extern "C" fn voice_set_smoothing(h: i32, alpha: f32) -> i32 {
    code(with(h, |s| {
        s.an.set_smoothing(alpha);
        Ok(0)
    }))
}

/// Sets the running cepstral-mean rate per voiced frame (0 freezes it).
#[no_mangle]
pub extern "C" fn voice_set_mean_rate(h: i32, rate: f32) -> i32 {
    code(with(h, |s| {
        s.an.set_mean_rate(rate);
        Ok(0)
    }))
}

/// Sets how many voiced frames the speaker mean stands for (slows the running update).
#[no_mangle]
pub extern "C" fn voice_set_mean_weight(h: i32, frames: f32) -> i32 {
    code(with(h, |s| {
        s.an.set_mean_weight(frames);
        Ok(0)
    }))
}

/// Pointer to the current speaker cepstral mean (20 f32).
#[no_mangle]
pub extern "C" fn voice_speaker_mean_ptr(h: i32) -> *const f32 {
    with(h, |s| Ok(s.an.speaker_mean().as_ptr())).unwrap_or(core::ptr::null())
}

/// Starts enrolment capture: 0..=4 one vowel (a i u e o), -2 one recording of all five, -1 stop.
#[no_mangle]
pub extern "C" fn voice_enroll_begin(h: i32, vowel: i32) -> i32 {
    code(with(h, |s| s.enrol.begin(vowel).map(|_| 0)))
}

/// Voiced frames captured for `vowel` (auto mode: in total).
#[no_mangle]
pub extern "C" fn voice_enroll_count(h: i32, vowel: i32) -> i32 {
    code(with(h, |s| Ok(s.enrol.count(vowel))))
}

/// Ends enrolment (see `adapt::Enrolment::finish`); returns the chosen set index.
#[no_mangle]
pub extern "C" fn voice_enroll_finish(h: i32, finetune_steps: u32) -> i32 {
    code(with(h, |s| {
        if s.an.speaker().is_some() {
            return s.enrol.finish_speaker(&mut s.an);
        }
        s.enrol.finish(&mut s.an, finetune_steps.min(10_000))
    }))
}

/// Pointer to the enrolment result (layout in `adapt::RESULT_HEAD`).
#[no_mangle]
pub extern "C" fn voice_enroll_result_ptr(h: i32) -> *const f32 {
    with(h, |s| Ok(s.enrol.result.as_ptr())).unwrap_or(core::ptr::null())
}

/// Length in f32 of the enrolment result (0 before the first finish).
#[no_mangle]
pub extern "C" fn voice_enroll_result_len(h: i32) -> i32 {
    code(with(h, |s| Ok(s.enrol.result.len())))
}

/// Serialises the active network (with the speaker mean as its `in_mean`) as a one-set weights
/// file; returns its byte length; the bytes are at [`voice_export_ptr`].
#[no_mangle]
pub extern "C" fn voice_export_active(h: i32) -> i32 {
    code(with(h, |s| {
        if let Some((m, _)) = s.an.speaker() {
            // The model with the speaker's enrolment (if any): a profile.
            s.export = m.to_bytes();
            return Ok(s.export.len());
        }
        let keys = s.an.bank().ok_or(VoiceError::NoWeights)?.keys;
        let mut net = s.an.active().clone();
        net.in_mean = *s.an.speaker_mean();
        s.export = Bank {
            keys,
            sets: vec![net],
        }
        .to_bytes();
        Ok(s.export.len())
    }))
}

/// Pointer to the bytes of the last [`voice_export_active`].
#[no_mangle]
pub extern "C" fn voice_export_ptr(h: i32) -> *const u8 {
    with(h, |s| Ok(s.export.as_ptr())).unwrap_or(core::ptr::null())
}

/// Pointer to the ASCII message of error `code` (length from [`voice_error_message_len`]).
#[no_mangle]
pub extern "C" fn voice_error_message_ptr(code: i32) -> *const u8 {
    VoiceError::from_code(code)
        .map(|e| e.message().as_ptr())
        .unwrap_or(core::ptr::null())
}

/// Byte length of the message of error `code` (0 if unknown).
#[no_mangle]
pub extern "C" fn voice_error_message_len(code: i32) -> i32 {
    VoiceError::from_code(code)
        .map(|e| e.message().len() as i32)
        .unwrap_or(0)
}

/// Expected value recorded with the last error (e.g. 8192 for a block too large).
#[no_mangle]
pub extern "C" fn voice_error_expected() -> u32 {
    last_detail().0
}

/// Actual value recorded with the last error.
#[no_mangle]
pub extern "C" fn voice_error_got() -> u32 {
    last_detail().1
}
