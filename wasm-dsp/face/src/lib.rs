//! Face deformation rules of the paper (Yotsukura, Fujii & Morishima 1999), computed once per face
//! model and handed to the renderer as displacement fields (three.js morph targets).
//!
//! Pipeline: markers (vertices of the face model) and skin vertices are projected onto a vertical
//! cylinder around the head ([`cylinder`]); the lower layer (lower lip, chin, jaw) is shifted down in
//! that domain so the closed mouth slit separates the lips; markers are Delaunay-triangulated with
//! spade; every skin vertex gets the barycentric weights of the marker triangle that contains it,
//! or, outside the markers' hull, the weights of the nearest hull edge attenuated to zero over a
//! falloff distance ([`interp`]). A displacement field is the weighted sum of marker displacements,
//! scaled per axis by the face size relative to the standard face; teeth, tongue and the mouth
//! cavity follow the jaw rigidly, driven by how far the chin moved ([`rig`]).
//!
//! Input and output cross the wasm boundary as one binary blob and flat `f32` arrays ([`blob`],
//! [`ffi`]); no wasm-bindgen. Every failure is a [`FaceError`] with a stable code.

pub mod blob;
pub mod cylinder;
pub mod error;
pub mod ffi;
pub mod interp;
pub mod rig;

pub use error::FaceError;
pub use rig::{Rig, RigInput, RigParams, VertexLayer};

/// Version of the rig blob layout this build reads (`FRIG` header field 2).
pub const BLOB_VERSION: u32 = 1;
/// Magic number at the start of a rig blob: the bytes `F`,`R`,`I`,`G` read as a little-endian u32.
pub const BLOB_MAGIC: u32 = u32::from_le_bytes(*b"FRIG");
