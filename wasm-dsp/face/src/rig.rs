//! A face rig: one face model (standard or personal), one marker set, and the marker displacements of
//! each channel (an Action Unit or a mouth parameter). Building it computes every vertex's marker
//! weights once; [`Rig::fields`] then produces one displacement field per channel.

use crate::cylinder::CylinderDomain;
use crate::error::FaceError;
use crate::interp::{MarkerTriangulation, Weights};
use glam::Vec3;

/// Upper limit on vertices and markers (keeps every size computation far from overflow).
pub const MAX_VERTICES: usize = 1 << 20;
/// Upper limit on markers per rig.
pub const MAX_MARKERS: usize = 4096;
/// Upper limit on channels per rig.
pub const MAX_CHANNELS: usize = 4096;

/// How a vertex moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VertexLayer {
    /// Skin above the mouth slit: interpolated from markers.
    Upper,
    /// Skin below the mouth slit (lower lip, chin, jaw): interpolated, shifted in the domain.
    Lower,
    /// A rigid part (teeth, tongue, cavity, eyeballs): follows the jaw by its jaw weight.
    Rigid,
}

impl VertexLayer {
    /// Decodes the blob's per-vertex layer code.
    pub fn from_code(vertex: usize, code: u32) -> Result<Self, FaceError> {
        match code {
            0 => Ok(VertexLayer::Upper),
            1 => Ok(VertexLayer::Lower),
            2 => Ok(VertexLayer::Rigid),
            got => Err(FaceError::BadLayer { vertex, got }),
        }
    }
}

/// Geometry of the rules, in mm of the **standard** face; scaled to the face being rigged.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigParams {
    /// Cylinder axis x, z and radius (mm).
    pub cylinder: [f32; 3],
    /// Mouth-slit shift of the lower layer (mm).
    pub gap_mm: f32,
    /// Half-width of the mouth slit as arc length on the cylinder (mm).
    pub corner_half_width_mm: f32,
    /// Taper of the shift beyond the corners (mm).
    pub gap_taper_mm: f32,
    /// Falloff distance outside the markers' hull (mm).
    pub falloff_mm: f32,
    /// Jaw hinge (virtual rotation axis parallel to x): y, z (mm).
    pub jaw_hinge: [f32; 2],
    /// Standard face width and height (mm) the marker displacements were authored on.
    pub standard_size_mm: [f32; 2],
    /// Chin vertex: its vertical motion drives the rigid jaw parts.
    pub chin_vertex: u32,
    /// Size landmarks: subject's right cheek, left cheek, top of the forehead, chin.
    pub size_landmarks: [u32; 4],
}

/// Everything a rig is built from.
#[derive(Debug, Clone, PartialEq)]
pub struct RigInput {
    /// Rule geometry.
    pub params: RigParams,
    /// Vertex positions of the face being rigged (mm).
    pub positions: Vec<Vec3>,
    /// Layer of each vertex.
    pub layers: Vec<VertexLayer>,
    /// Jaw weight of each vertex (used for rigid vertices; 0 = skull, 1 = jaw).
    pub jaw_weights: Vec<f32>,
    /// Marker vertices.
    pub markers: Vec<u32>,
    /// Marker displacements on the standard face (mm), `channels x markers`.
    pub displacements: Vec<Vec<Vec3>>,
}

/// A built rig: per-vertex marker weights plus what is needed to evaluate fields.
pub struct Rig {
    input: RigInput,
    weights: Vec<Weights>,
    scale: Vec3,
    hinge: [f32; 2],
    triangles: usize,
}

impl Rig {
    /// Validates the input and computes all interpolation weights.
    pub fn new(input: RigInput) -> Result<Self, FaceError> {
        let n = input.positions.len();
        if n == 0 || n > MAX_VERTICES {
            return Err(FaceError::BadCount { what: "vertex", got: n });
        }
        if input.layers.len() != n || input.jaw_weights.len() != n {
            return Err(FaceError::BadCount { what: "per-vertex attribute", got: input.layers.len().min(input.jaw_weights.len()) });
        }
        let m = input.markers.len();
        if !(3..=MAX_MARKERS).contains(&m) {
            return Err(FaceError::BadCount { what: "marker", got: m });
        }
        if input.displacements.len() > MAX_CHANNELS {
            return Err(FaceError::BadCount { what: "channel", got: input.displacements.len() });
        }
        for (i, p) in input.positions.iter().enumerate() {
            if !p.is_finite() {
                return Err(FaceError::NonFinite { what: "position", index: i });
            }
        }
        for (i, w) in input.jaw_weights.iter().enumerate() {
            if !w.is_finite() {
                return Err(FaceError::NonFinite { what: "jaw_weight", index: i });
            }
        }
        for (c, ch) in input.displacements.iter().enumerate() {
            if ch.len() != m {
                return Err(FaceError::BadCount { what: "channel marker", got: ch.len() });
            }
            if let Some(i) = ch.iter().position(|d| !d.is_finite()) {
                return Err(FaceError::NonFinite { what: "displacement", index: c * m + i });
            }
        }
        let p = input.params;
        let check = |what: &'static str, index: u32| {
            if (index as usize) < n {
                Ok(index as usize)
            } else {
                Err(FaceError::IndexOutOfRange { what, index: index as usize, vertex_count: n })
            }
        };
        let chin = check("chin", p.chin_vertex)?;
        let [r, l, t, b] = p.size_landmarks;
        let (r, l, t, b) = (check("size landmark", r)?, check("size landmark", l)?, check("size landmark", t)?, check("size landmark", b)?);
        let width = input.positions[l].x - input.positions[r].x;
        let height = input.positions[t].y - input.positions[b].y;
        if !(width > 0.0 && height > 0.0 && p.standard_size_mm[0] > 0.0 && p.standard_size_mm[1] > 0.0) {
            return Err(FaceError::BadFaceSize { width_mm: width, height_mm: height });
        }
        // Normalisation by face size: x displacements scale with face width, y with height, z with
        // their mean; lengths of the rule geometry with the geometric mean.
        let sx = width / p.standard_size_mm[0];
        let sy = height / p.standard_size_mm[1];
        let scale = Vec3::new(sx, sy, 0.5 * (sx + sy));
        let s = (sx * sy).sqrt() as f64;
        let domain = CylinderDomain {
            cx: (p.cylinder[0] * sx) as f64,
            cz: (p.cylinder[1] * scale.z) as f64,
            radius: (p.cylinder[2] as f64) * s,
            gap_mm: p.gap_mm as f64 * s,
            corner_half_width_mm: p.corner_half_width_mm as f64 * s,
            taper_mm: p.gap_taper_mm as f64 * s,
        };
        let hinge = [p.jaw_hinge[0] * sy, p.jaw_hinge[1] * scale.z];
        if (input.positions[chin].z - hinge[1]).abs() < 1e-3 {
            return Err(FaceError::BadJawHinge);
        }
        let mut points = Vec::with_capacity(m);
        for (i, &v) in input.markers.iter().enumerate() {
            let v = check("marker", v)?;
            let lower = match input.layers[v] {
                VertexLayer::Upper => false,
                VertexLayer::Lower => true,
                VertexLayer::Rigid => return Err(FaceError::MarkerOnRigid { marker: i, vertex: v }),
            };
            points.push(domain.project(input.positions[v], lower));
        }
        let tri = MarkerTriangulation::new(&points, p.falloff_mm as f64 * s)?;
        let none = Weights { markers: [0; 3], weights: [0.0; 3], inside: false };
        let mut weights: Vec<Weights> = input
            .positions
            .iter()
            .zip(&input.layers)
            .map(|(&pos, &layer)| match layer {
                VertexLayer::Rigid => none,
                _ => tri.weights(domain.project(pos, layer == VertexLayer::Lower)),
            })
            .collect();
        // A marker vertex moves exactly with its marker, whatever rounding the locate step saw.
        for (i, &v) in input.markers.iter().enumerate() {
            weights[v as usize] = Weights { markers: [i as u32; 3], weights: [1.0, 0.0, 0.0], inside: true };
        }
        Ok(Self { triangles: tri.triangle_count(), input, weights, scale, hinge })
    }

    /// Number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.input.positions.len()
    }

    /// Number of channels (fields).
    pub fn channel_count(&self) -> usize {
        self.input.displacements.len()
    }

    /// Number of Delaunay triangles between the markers.
    pub fn marker_triangle_count(&self) -> usize {
        self.triangles
    }

    /// Per-axis displacement scale of this face relative to the standard face.
    pub fn scale(&self) -> Vec3 {
        self.scale
    }

    /// Interpolation weights of every vertex (rigid vertices have all-zero weights).
    pub fn weights(&self) -> &[Weights] {
        &self.weights
    }

    /// Linearised jaw rotation about the hinge, normalised so the chin drops 1 mm.
    fn jaw_open(&self, p: Vec3) -> Vec3 {
        let [hy, hz] = self.hinge;
        let chin = self.input.positions[self.input.params.chin_vertex as usize];
        let k = 1.0 / (chin.z - hz);
        Vec3::new(0.0, -(p.z - hz) * k, (p.y - hy) * k)
    }

    /// Writes the displacement field of one channel (mm, `vertex_count` entries).
    pub fn field_into(&self, channel: usize, out: &mut [Vec3]) -> Result<(), FaceError> {
        let n = self.vertex_count();
        if out.len() != n {
            return Err(FaceError::BadPointer { expected: n, got: out.len() });
        }
        let disp = self
            .input
            .displacements
            .get(channel)
            .ok_or(FaceError::BadCount { what: "channel index", got: channel })?;
        for (o, w) in out.iter_mut().zip(&self.weights) {
            let mut d = Vec3::ZERO;
            for k in 0..3 {
                if w.weights[k] != 0.0 {
                    d += disp[w.markers[k] as usize] * w.weights[k];
                }
            }
            *o = d * self.scale;
        }
        // Rigid parts follow the jaw: the chin's drop in this field sets the jaw rotation.
        let chin_drop = -out[self.input.params.chin_vertex as usize].y;
        for (i, layer) in self.input.layers.iter().enumerate() {
            if *layer == VertexLayer::Rigid {
                let jw = self.input.jaw_weights[i];
                out[i] = if jw != 0.0 { self.jaw_open(self.input.positions[i]) * (jw * chin_drop) } else { Vec3::ZERO };
            }
        }
        Ok(())
    }

    /// All fields, channel-major: `channels x vertices x 3` floats (mm).
    pub fn fields(&self) -> Vec<f32> {
        let n = self.vertex_count();
        let mut out = vec![0.0f32; self.channel_count() * n * 3];
        let mut tmp = vec![Vec3::ZERO; n];
        for c in 0..self.channel_count() {
            // channel index and buffer length are valid by construction
            if self.field_into(c, &mut tmp).is_ok() {
                for (v, d) in tmp.iter().enumerate() {
                    out[(c * n + v) * 3..(c * n + v) * 3 + 3].copy_from_slice(&d.to_array());
                }
            }
        }
        out
    }
}
