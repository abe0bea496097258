//! `extern "C"` exports over linear memory (no wasm-bindgen). The caller allocates with
//! [`face_alloc`], copies the rig blob in, builds a rig with [`face_rig_new`], asks for fields or
//! weights into buffers it allocated, and frees everything. Functions return 0 or a negative
//! [`FaceError`] code; [`face_last_error_message`] gives the message of the last failure.

use crate::blob;
use crate::error::FaceError;
use crate::rig::Rig;
use std::cell::RefCell;

thread_local! {
    static LAST_ERROR: RefCell<Option<FaceError>> = const { RefCell::new(None) };
}

fn fail(e: FaceError) -> i32 {
    let code = e.code();
    LAST_ERROR.with(|l| *l.borrow_mut() = Some(e));
    code
}

/// Version of the blob layout this module reads.
#[no_mangle]
pub extern "C" fn face_blob_version() -> u32 {
    crate::BLOB_VERSION
}

/// Allocates `len` bytes (4-byte aligned) in linear memory; returns null when `len` is 0.
#[no_mangle]
pub extern "C" fn face_alloc(len: usize) -> *mut u8 {
    if len == 0 {
        return core::ptr::null_mut();
    }
    let words = len.div_ceil(4);
    let mut v: Vec<u32> = Vec::with_capacity(words);
    let p = v.as_mut_ptr() as *mut u8;
    core::mem::forget(v);
    p
}

/// Frees memory from [`face_alloc`] with the same `len`.
///
/// # Safety
/// `ptr` must come from `face_alloc(len)` and not have been freed.
#[no_mangle]
pub unsafe extern "C" fn face_free(ptr: *mut u8, len: usize) {
    if !ptr.is_null() && len > 0 {
        drop(Vec::from_raw_parts(ptr as *mut u32, 0, len.div_ceil(4)));
    }
}

/// Builds a rig from a blob; returns a handle, or null on error (see [`face_last_error_code`]).
///
/// # Safety
/// `ptr..ptr+len` must be readable memory.
#[no_mangle]
pub unsafe extern "C" fn face_rig_new(ptr: *const u8, len: usize) -> *mut Rig {
    if ptr.is_null() {
        fail(FaceError::BadPointer { expected: blob::HEADER_BYTES, got: 0 });
        return core::ptr::null_mut();
    }
    let bytes = core::slice::from_raw_parts(ptr, len);
    match blob::parse(bytes).and_then(Rig::new) {
        Ok(rig) => Box::into_raw(Box::new(rig)),
        Err(e) => {
            fail(e);
            core::ptr::null_mut()
        }
    }
}

/// Frees a rig.
///
/// # Safety
/// `rig` must come from [`face_rig_new`] and not have been freed.
#[no_mangle]
pub unsafe extern "C" fn face_rig_free(rig: *mut Rig) {
    if !rig.is_null() {
        drop(Box::from_raw(rig));
    }
}

/// Vertex count of a rig (0 for null).
///
/// # Safety
/// `rig` must be null or a live handle.
#[no_mangle]
pub unsafe extern "C" fn face_rig_vertex_count(rig: *const Rig) -> u32 {
    rig.as_ref().map_or(0, |r| r.vertex_count() as u32)
}

/// Channel count of a rig (0 for null).
///
/// # Safety
/// `rig` must be null or a live handle.
#[no_mangle]
pub unsafe extern "C" fn face_rig_channel_count(rig: *const Rig) -> u32 {
    rig.as_ref().map_or(0, |r| r.channel_count() as u32)
}

/// Writes all fields (`channels x vertices x 3` f32, mm, channel-major) to `out`, whose length
/// `out_len` is counted in floats and must match exactly.
///
/// # Safety
/// `rig` must be a live handle; `out..out+out_len` must be writable f32s.
#[no_mangle]
pub unsafe extern "C" fn face_rig_fields(rig: *const Rig, out: *mut f32, out_len: usize) -> i32 {
    let Some(rig) = rig.as_ref() else {
        return fail(FaceError::BadPointer { expected: 1, got: 0 });
    };
    let need = rig.channel_count() * rig.vertex_count() * 3;
    if out.is_null() || out_len != need {
        return fail(FaceError::BadPointer { expected: need, got: if out.is_null() { 0 } else { out_len } });
    }
    let dst = core::slice::from_raw_parts_mut(out, out_len);
    dst.copy_from_slice(&rig.fields());
    0
}

/// Writes each vertex's three marker indices (u32) and weights (f32); both buffers hold
/// `vertices x 3` elements and `len` must equal that.
///
/// # Safety
/// `rig` must be a live handle; both buffers must be writable for `len` elements.
#[no_mangle]
pub unsafe extern "C" fn face_rig_weights(rig: *const Rig, markers_out: *mut u32, weights_out: *mut f32, len: usize) -> i32 {
    let Some(rig) = rig.as_ref() else {
        return fail(FaceError::BadPointer { expected: 1, got: 0 });
    };
    let need = rig.vertex_count() * 3;
    if markers_out.is_null() || weights_out.is_null() || len != need {
        return fail(FaceError::BadPointer { expected: need, got: len });
    }
    let mi = core::slice::from_raw_parts_mut(markers_out, len);
    let wi = core::slice::from_raw_parts_mut(weights_out, len);
    for (v, w) in rig.weights().iter().enumerate() {
        mi[v * 3..v * 3 + 3].copy_from_slice(&w.markers);
        wi[v * 3..v * 3 + 3].copy_from_slice(&w.weights);
    }
    0
}

/// Code of the last error (0 if none).
#[no_mangle]
pub extern "C" fn face_last_error_code() -> i32 {
    LAST_ERROR.with(|l| l.borrow().as_ref().map_or(0, |e| e.code()))
}

/// Copies the last error's UTF-8 message into `out` (up to `cap` bytes); returns the full length.
///
/// # Safety
/// `out..out+cap` must be writable (or `cap` 0).
#[no_mangle]
pub unsafe extern "C" fn face_last_error_message(out: *mut u8, cap: usize) -> usize {
    let msg = LAST_ERROR.with(|l| l.borrow().as_ref().map(|e| e.to_string()).unwrap_or_default());
    if !out.is_null() && cap > 0 {
        let k = msg.len().min(cap);
        core::ptr::copy_nonoverlapping(msg.as_ptr(), out, k);
    }
    msg.len()
}
