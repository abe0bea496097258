//! Typed errors. Each has a stable negative code returned across the wasm boundary and a message
//! that states the rule; the table is repeated in `docs/face-model.md`.

use core::fmt;

/// Everything that can go wrong while building a rig or computing fields.
#[derive(Debug, Clone, PartialEq)]
pub enum FaceError {
    /// A null pointer, or an output buffer of the wrong length.
    BadPointer { expected: usize, got: usize },
    /// The blob is shorter than its header or than the sizes in the header imply.
    BlobLength { expected: usize, got: usize },
    /// The blob does not start with `FRIG`.
    BlobMagic { got: u32 },
    /// The blob layout version is not the one this build reads.
    BlobVersion { expected: u32, got: u32 },
    /// A vertex or marker count is zero or too large.
    BadCount { what: &'static str, got: usize },
    /// A vertex index (marker, chin or size landmark) is out of range.
    IndexOutOfRange { what: &'static str, index: usize, vertex_count: usize },
    /// A per-vertex layer is not 0 (upper skin), 1 (lower skin) or 2 (rigid part).
    BadLayer { vertex: usize, got: u32 },
    /// A marker sits on a rigid (non-skin) vertex.
    MarkerOnRigid { marker: usize, vertex: usize },
    /// A number is NaN or infinite.
    NonFinite { what: &'static str, index: usize },
    /// Two markers project onto the same cylinder point.
    DuplicateMarker { marker: usize },
    /// The markers do not span a triangle (fewer than 3, or all collinear).
    DegenerateMarkers,
    /// The face size (from the size landmarks) is not positive.
    BadFaceSize { width_mm: f32, height_mm: f32 },
    /// The chin vertex does not move vertically in the jaw-opening field (hinge at chin height).
    BadJawHinge,
}

impl FaceError {
    /// Stable code returned across the wasm boundary (always negative).
    pub fn code(&self) -> i32 {
        match self {
            FaceError::BadPointer { .. } => -1,
            FaceError::BlobLength { .. } => -2,
            FaceError::BlobMagic { .. } => -3,
            FaceError::BlobVersion { .. } => -4,
            FaceError::BadCount { .. } => -5,
            FaceError::IndexOutOfRange { .. } => -6,
            FaceError::BadLayer { .. } => -7,
            FaceError::MarkerOnRigid { .. } => -8,
            FaceError::NonFinite { .. } => -9,
            FaceError::DuplicateMarker { .. } => -10,
            FaceError::DegenerateMarkers => -11,
            FaceError::BadFaceSize { .. } => -12,
            FaceError::BadJawHinge => -13,
        }
    }
}

impl fmt::Display for FaceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FaceError::BadPointer { expected, got } => {
                write!(f, "null pointer or wrong buffer length: expected {expected} elements, got {got}")
            }
            FaceError::BlobLength { expected, got } => {
                write!(f, "rig blob must be {expected} bytes, got {got}")
            }
            FaceError::BlobMagic { got } => write!(f, "rig blob must start with FRIG, got 0x{got:08x}"),
            FaceError::BlobVersion { expected, got } => {
                write!(f, "rig blob version must be {expected}, got {got}")
            }
            FaceError::BadCount { what, got } => write!(f, "{what} count out of range: {got}"),
            FaceError::IndexOutOfRange { what, index, vertex_count } => {
                write!(f, "{what} vertex index {index} out of range (vertex count {vertex_count})")
            }
            FaceError::BadLayer { vertex, got } => {
                write!(f, "vertex {vertex}: layer must be 0, 1 or 2, got {got}")
            }
            FaceError::MarkerOnRigid { marker, vertex } => {
                write!(f, "marker {marker} is on vertex {vertex}, which is rigid (layer 2); markers must be on skin")
            }
            FaceError::NonFinite { what, index } => write!(f, "{what}[{index}] is NaN or infinite"),
            FaceError::DuplicateMarker { marker } => {
                write!(f, "marker {marker} projects onto the same cylinder point as an earlier marker")
            }
            FaceError::DegenerateMarkers => write!(f, "markers must span a triangle (3 or more, not collinear)"),
            FaceError::BadFaceSize { width_mm, height_mm } => {
                write!(f, "face size must be positive, got {width_mm} x {height_mm} mm")
            }
            FaceError::BadJawHinge => write!(f, "jaw hinge must lie behind the chin so the chin moves vertically"),
        }
    }
}

impl std::error::Error for FaceError {}
