//! The raw exports: handles, typed error codes, malformed weights, records.

mod common;

use common::random_bank;
use voice::consts::*;
use voice::error::VoiceError;
use voice::ffi::*;

/// The exports share one handle table per process, as in the wasm module; tests run on parallel
/// threads, so each holds this lock (a handle destroyed by one test may be reused by another).
static TABLE: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn table() -> std::sync::MutexGuard<'static, ()> {
    TABLE.lock().unwrap_or_else(|e| e.into_inner())
}

fn load(h: i32, bytes: &[u8]) -> i32 {
    unsafe { voice_load_weights(h, bytes.as_ptr(), bytes.len()) }
}

#[test]
fn create_validates_rate_and_hop() {
    let _table = table();
    assert_eq!(voice_create(7_999, 512), VoiceError::RateUnsupported.code());
    assert_eq!(
        voice_create(44_057, 512),
        VoiceError::RateUnsupported.code()
    );
    assert_eq!(voice_create(48_000, 300), VoiceError::HopUnsupported.code());
    assert_eq!(voice_error_expected(), 512);
    let h = voice_create(44_100, 256);
    assert!(h > 0);
    assert_eq!(voice_destroy(h), 0);
    assert_eq!(voice_destroy(h), VoiceError::BadHandle.code());
}

#[test]
fn bad_handles_are_rejected() {
    let _table = table();
    for h in [0, -1, 9, 1000] {
        assert_eq!(voice_push(h, 10), VoiceError::BadHandle.code());
        assert_eq!(voice_reset(h), VoiceError::BadHandle.code());
        assert!(voice_input_ptr(h).is_null() || h > 0);
    }
}

#[test]
fn push_needs_weights_and_bounded_blocks() {
    let _table = table();
    let h = voice_create(16_000, 512);
    assert_eq!(voice_push(h, 100), VoiceError::NoWeights.code());
    assert_eq!(load(h, &random_bank(1).to_bytes()), 1);
    assert_eq!(
        voice_push(h, MAX_BLOCK as u32 + 1),
        VoiceError::BlockTooLarge.code()
    );
    assert_eq!(
        (voice_error_expected(), voice_error_got()),
        (MAX_BLOCK as u32, MAX_BLOCK as u32 + 1)
    );
    // 1024 samples of silence: two frames, closed, records readable.
    let input = voice_input_ptr(h);
    unsafe { std::slice::from_raw_parts_mut(input, 1024).fill(0.0) };
    assert_eq!(voice_push(h, 1024), 2);
    let rec = unsafe { std::slice::from_raw_parts(voice_records_ptr(h), 2 * RECORD_LEN) };
    assert_eq!(rec[2], KEY_CLOSED as f32);
    assert_eq!(voice_frames_total(h), 2.0);
    voice_destroy(h);
}

#[test]
fn malformed_weights_give_codes_and_keep_old_weights() {
    let _table = table();
    let h = voice_create(16_000, 512);
    let good = random_bank(2).to_bytes();
    assert_eq!(load(h, &good), 1);
    let mut bad = good.clone();
    bad[0] = b'Z';
    assert_eq!(load(h, &bad), VoiceError::WeightsMagic.code());
    assert_eq!(
        load(h, &good[..good.len() - 3]),
        VoiceError::WeightsLength.code()
    );
    assert_eq!(load(h, &[]), VoiceError::WeightsTooShort.code());
    assert_eq!(
        unsafe { voice_load_weights(h, std::ptr::null(), 10) },
        VoiceError::BadPointer.code()
    );
    // The earlier weights are still in use.
    assert_eq!(voice_set_count(h), 1);
    assert_eq!(voice_select(h, 1), VoiceError::SetIndex.code());
    assert_eq!(voice_select(h, -1), VoiceError::SetIndex.code());
    assert_eq!(voice_select(h, 0), 0);
    voice_destroy(h);
}

#[test]
fn error_messages_state_the_rule() {
    let _table = table();
    let msg = |c: i32| {
        let p = voice_error_message_ptr(c);
        let n = voice_error_message_len(c) as usize;
        String::from_utf8(unsafe { std::slice::from_raw_parts(p, n) }.to_vec()).unwrap()
    };
    assert_eq!(
        msg(-11),
        "ERR_WEIGHTS_MAGIC: weights must start with 'VOXW'"
    );
    assert!(msg(-5).contains("8192"));
    assert!(voice_error_message_ptr(-999).is_null());
    assert_eq!(voice_error_message_len(-999), 0);
    for code in -50..0 {
        if let Some(e) = VoiceError::from_code(code) {
            assert!(msg(code).starts_with("ERR_"), "{e:?}");
        }
    }
}

#[test]
fn constants_are_exported() {
    let _table = table();
    assert_eq!(voice_constant(0), 16_000);
    assert_eq!(voice_constant(1), 512);
    assert_eq!(voice_constant(8), RECORD_LEN as i32);
    assert_eq!(voice_constant(99), -1);
}

#[test]
fn export_round_trips_through_the_loader() {
    let _table = table();
    let h = voice_create(16_000, 512);
    load(h, &random_bank(4).to_bytes());
    let n = voice_export_active(h);
    assert!(n > 0);
    let bytes = unsafe { std::slice::from_raw_parts(voice_export_ptr(h), n as usize) }.to_vec();
    let h2 = voice_create(48_000, 512);
    assert_eq!(load(h2, &bytes), 1);
    voice_destroy(h);
    voice_destroy(h2);
}

#[test]
fn enrolment_errors() {
    let _table = table();
    let h = voice_create(16_000, 512);
    load(h, &random_bank(4).to_bytes());
    assert_eq!(voice_enroll_begin(h, 7), VoiceError::VowelIndex.code());
    assert_eq!(voice_enroll_begin(h, -2), 0);
    assert_eq!(voice_enroll_finish(h, 0), VoiceError::EnrolSegments.code());
    assert_eq!(voice_enroll_begin(h, 0), 0);
    assert_eq!(voice_enroll_finish(h, 0), VoiceError::EnrolFrames.code());
    voice_destroy(h);
}
