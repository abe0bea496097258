//! The rig blob: the one binary input of the wasm module, built by `protocol/rig-blob.js`.
//!
//! Little-endian, 4-byte aligned, version 1:
//!
//! | offset | type | field |
//! |---|---|---|
//! | 0 | u32 | magic `FRIG` |
//! | 4 | u32 | version (1) |
//! | 8 | u32 | vertex count N |
//! | 12 | u32 | marker count M |
//! | 16 | u32 | channel count C |
//! | 20 | u32 | chin vertex |
//! | 24 | u32 x 4 | size landmarks: right cheek, left cheek, top, chin |
//! | 40 | f32 x 12 | cylinder cx, cz, radius; gap, corner half-width, taper, falloff; hinge y, z; standard width, height; reserved |
//! | 88 | f32 x 3N | positions (mm) |
//! | .. | u32 x N | layers (0 upper skin, 1 lower skin, 2 rigid) |
//! | .. | f32 x N | jaw weights |
//! | .. | u32 x M | marker vertices |
//! | .. | f32 x 3MC | marker displacements (mm), channel-major |

use crate::error::FaceError;
use crate::rig::{RigInput, RigParams, VertexLayer, MAX_CHANNELS, MAX_MARKERS, MAX_VERTICES};
use crate::{BLOB_MAGIC, BLOB_VERSION};
use glam::Vec3;

/// Size of the fixed header in bytes.
pub const HEADER_BYTES: usize = 88;

/// Byte length of a blob with these counts.
pub fn blob_len(n: usize, m: usize, c: usize) -> usize {
    HEADER_BYTES + 4 * (3 * n + n + n + m + 3 * m * c)
}

struct Reader<'a> {
    b: &'a [u8],
    pos: usize,
}

impl Reader<'_> {
    fn u32(&mut self) -> u32 {
        // callers check the total length first, so the slice is always 4 bytes
        let mut w = [0u8; 4];
        w.copy_from_slice(&self.b[self.pos..self.pos + 4]);
        self.pos += 4;
        u32::from_le_bytes(w)
    }
    fn f32(&mut self) -> f32 {
        f32::from_bits(self.u32())
    }
}

/// Parses a rig blob.
pub fn parse(bytes: &[u8]) -> Result<RigInput, FaceError> {
    if bytes.len() < HEADER_BYTES {
        return Err(FaceError::BlobLength { expected: HEADER_BYTES, got: bytes.len() });
    }
    let mut r = Reader { b: bytes, pos: 0 };
    let magic = r.u32();
    if magic != BLOB_MAGIC {
        return Err(FaceError::BlobMagic { got: magic });
    }
    let version = r.u32();
    if version != BLOB_VERSION {
        return Err(FaceError::BlobVersion { expected: BLOB_VERSION, got: version });
    }
    let n = r.u32() as usize;
    let m = r.u32() as usize;
    let c = r.u32() as usize;
    if n == 0 || n > MAX_VERTICES {
        return Err(FaceError::BadCount { what: "vertex", got: n });
    }
    if m > MAX_MARKERS {
        return Err(FaceError::BadCount { what: "marker", got: m });
    }
    if c > MAX_CHANNELS {
        return Err(FaceError::BadCount { what: "channel", got: c });
    }
    let expected = blob_len(n, m, c);
    if bytes.len() != expected {
        return Err(FaceError::BlobLength { expected, got: bytes.len() });
    }
    let chin_vertex = r.u32();
    let size_landmarks = [r.u32(), r.u32(), r.u32(), r.u32()];
    let mut f = [0f32; 12];
    for (i, x) in f.iter_mut().enumerate() {
        *x = r.f32();
        if !x.is_finite() {
            return Err(FaceError::NonFinite { what: "param", index: i });
        }
    }
    let params = RigParams {
        cylinder: [f[0], f[1], f[2]],
        gap_mm: f[3],
        corner_half_width_mm: f[4],
        gap_taper_mm: f[5],
        falloff_mm: f[6],
        jaw_hinge: [f[7], f[8]],
        standard_size_mm: [f[9], f[10]],
        chin_vertex,
        size_landmarks,
    };
    let positions = (0..n).map(|_| Vec3::new(r.f32(), r.f32(), r.f32())).collect();
    let mut layers = Vec::with_capacity(n);
    for v in 0..n {
        layers.push(VertexLayer::from_code(v, r.u32())?);
    }
    let jaw_weights = (0..n).map(|_| r.f32()).collect();
    let markers = (0..m).map(|_| r.u32()).collect();
    let displacements = (0..c).map(|_| (0..m).map(|_| Vec3::new(r.f32(), r.f32(), r.f32())).collect()).collect();
    Ok(RigInput { params, positions, layers, jaw_weights, markers, displacements })
}

/// Encodes a rig input as a blob (the inverse of [`parse`]; used by tests and native tools).
pub fn encode(input: &RigInput) -> Vec<u8> {
    let p = &input.params;
    let (n, m, c) = (input.positions.len(), input.markers.len(), input.displacements.len());
    let mut out = Vec::with_capacity(blob_len(n, m, c));
    let u = |x: u32, out: &mut Vec<u8>| out.extend_from_slice(&x.to_le_bytes());
    for x in [BLOB_MAGIC, BLOB_VERSION, n as u32, m as u32, c as u32, p.chin_vertex] {
        u(x, &mut out);
    }
    for x in p.size_landmarks {
        u(x, &mut out);
    }
    let params = [
        p.cylinder[0], p.cylinder[1], p.cylinder[2], p.gap_mm, p.corner_half_width_mm, p.gap_taper_mm,
        p.falloff_mm, p.jaw_hinge[0], p.jaw_hinge[1], p.standard_size_mm[0], p.standard_size_mm[1], 0.0,
    ];
    for x in params {
        u(x.to_bits(), &mut out);
    }
    for q in &input.positions {
        for x in q.to_array() {
            u(x.to_bits(), &mut out);
        }
    }
    for l in &input.layers {
        u(*l as u32, &mut out);
    }
    for w in &input.jaw_weights {
        u(w.to_bits(), &mut out);
    }
    for v in &input.markers {
        u(*v, &mut out);
    }
    for ch in &input.displacements {
        for d in ch {
            for x in d.to_array() {
                u(x.to_bits(), &mut out);
            }
        }
    }
    out
}
