//! Barycentric interpolation over a Delaunay triangulation of the markers (spade), with the rule for
//! points outside the markers' convex hull.

use crate::error::FaceError;
use glam::DVec2;
use spade::handles::FixedVertexHandle;
use spade::{DelaunayTriangulation, Point2, PositionInTriangulation, Triangulation};

/// Interpolation weights of one point: up to three markers and their weights.
///
/// Inside the hull the weights are barycentric (non-negative, sum to 1). Outside, they are the
/// linear weights along the nearest hull edge times an attenuation in `[0, 1]` that falls smoothly
/// to 0 at the falloff distance, so displacements there are bounded by those on the hull.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Weights {
    /// Marker indices (unused slots repeat the first index with weight 0).
    pub markers: [u32; 3],
    /// Weights of `markers`.
    pub weights: [f32; 3],
    /// True when the point lies inside (or on) the markers' convex hull.
    pub inside: bool,
}

/// Markers triangulated in the cylinder domain.
pub struct MarkerTriangulation {
    tri: DelaunayTriangulation<Point2<f64>>,
    /// spade vertex index -> marker index
    marker_of: Vec<u32>,
    falloff_mm: f64,
}

impl MarkerTriangulation {
    /// Triangulates marker points (cylinder domain, mm). `falloff_mm` is the distance outside the hull
    /// over which the outside weights fade to 0.
    pub fn new(points: &[DVec2], falloff_mm: f64) -> Result<Self, FaceError> {
        let mut tri: DelaunayTriangulation<Point2<f64>> = DelaunayTriangulation::new();
        let mut marker_of = Vec::with_capacity(points.len());
        for (i, p) in points.iter().enumerate() {
            if !p.x.is_finite() || !p.y.is_finite() {
                return Err(FaceError::NonFinite { what: "marker", index: i });
            }
            let before = tri.num_vertices();
            let h = tri
                .insert(Point2::new(p.x, p.y))
                .map_err(|_| FaceError::NonFinite { what: "marker", index: i })?;
            if tri.num_vertices() == before {
                return Err(FaceError::DuplicateMarker { marker: i });
            }
            if h.index() != marker_of.len() {
                // spade hands out indices in insertion order; anything else would break the map
                return Err(FaceError::DuplicateMarker { marker: i });
            }
            marker_of.push(i as u32);
        }
        if tri.num_inner_faces() == 0 {
            return Err(FaceError::DegenerateMarkers);
        }
        Ok(Self { tri, marker_of, falloff_mm })
    }

    /// Number of Delaunay triangles between the markers.
    pub fn triangle_count(&self) -> usize {
        self.tri.num_inner_faces()
    }

    fn marker(&self, h: FixedVertexHandle) -> u32 {
        self.marker_of[h.index()]
    }

    /// Weights of a point of the cylinder domain.
    pub fn weights(&self, p: DVec2) -> Weights {
        if !p.x.is_finite() || !p.y.is_finite() {
            return Weights { markers: [0; 3], weights: [0.0; 3], inside: false };
        }
        let q = Point2::new(p.x, p.y);
        match self.tri.locate(q) {
            PositionInTriangulation::OnVertex(v) => {
                let m = self.marker(v);
                Weights { markers: [m, m, m], weights: [1.0, 0.0, 0.0], inside: true }
            }
            PositionInTriangulation::OnEdge(e) => {
                let [a, b] = self.tri.directed_edge(e).vertices();
                let (t, _) = segment_param(to_d(a.position()), to_d(b.position()), p);
                let (ma, mb) = (self.marker(a.fix()), self.marker(b.fix()));
                Weights { markers: [ma, mb, ma], weights: [(1.0 - t) as f32, t as f32, 0.0], inside: true }
            }
            PositionInTriangulation::OnFace(f) => {
                let vs = self.tri.face(f).vertices();
                let w = barycentric(to_d(vs[0].position()), to_d(vs[1].position()), to_d(vs[2].position()), p);
                Weights {
                    markers: [self.marker(vs[0].fix()), self.marker(vs[1].fix()), self.marker(vs[2].fix())],
                    weights: [w[0] as f32, w[1] as f32, w[2] as f32],
                    inside: true,
                }
            }
            PositionInTriangulation::OutsideOfConvexHull(_) | PositionInTriangulation::NoTriangulation => {
                self.outside_weights(p)
            }
        }
    }

    /// Nearest convex-hull edge, linear weights along it, attenuated by distance.
    fn outside_weights(&self, p: DVec2) -> Weights {
        let mut best: Option<(f64, f64, u32, u32)> = None;
        for e in self.tri.convex_hull() {
            let [a, b] = e.vertices();
            let (t, d) = segment_param(to_d(a.position()), to_d(b.position()), p);
            if best.is_none_or(|(bd, ..)| d < bd) {
                best = Some((d, t, self.marker(a.fix()), self.marker(b.fix())));
            }
        }
        let Some((d, t, ma, mb)) = best else {
            return Weights { markers: [0; 3], weights: [0.0; 3], inside: false };
        };
        let att = attenuation(d, self.falloff_mm);
        Weights {
            markers: [ma, mb, ma],
            weights: [((1.0 - t) * att) as f32, (t * att) as f32, 0.0],
            inside: false,
        }
    }
}

fn to_d(p: Point2<f64>) -> DVec2 {
    DVec2::new(p.x, p.y)
}

/// 1 at the hull, smoothly to 0 at `falloff` (smoothstep), 0 beyond.
pub fn attenuation(distance: f64, falloff: f64) -> f64 {
    if falloff <= 0.0 {
        return 0.0;
    }
    let t = (distance / falloff).clamp(0.0, 1.0);
    1.0 - t * t * (3.0 - 2.0 * t)
}

/// Parameter `t` in `[0, 1]` of the point of segment `a-b` nearest to `p`, and the distance to it.
pub fn segment_param(a: DVec2, b: DVec2, p: DVec2) -> (f64, f64) {
    let ab = b - a;
    let len2 = ab.length_squared();
    let t = if len2 > 0.0 { ((p - a).dot(ab) / len2).clamp(0.0, 1.0) } else { 0.0 };
    (t, (a + ab * t - p).length())
}

/// Barycentric coordinates of `p` in triangle `a b c` (clamped to be non-negative and renormalised,
/// which only matters for points a rounding error outside the triangle).
pub fn barycentric(a: DVec2, b: DVec2, c: DVec2, p: DVec2) -> [f64; 3] {
    let v0 = b - a;
    let v1 = c - a;
    let v2 = p - a;
    let den = v0.x * v1.y - v1.x * v0.y;
    if den.abs() < 1e-300 {
        return [1.0, 0.0, 0.0];
    }
    let wb = (v2.x * v1.y - v1.x * v2.y) / den;
    let wc = (v0.x * v2.y - v2.x * v0.y) / den;
    let mut w = [1.0 - wb - wc, wb, wc];
    for x in &mut w {
        *x = x.max(0.0);
    }
    let s = w[0] + w[1] + w[2];
    [w[0] / s, w[1] / s, w[2] / s]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> MarkerTriangulation {
        let pts = [DVec2::new(0.0, 0.0), DVec2::new(10.0, 0.0), DVec2::new(10.0, 10.0), DVec2::new(0.0, 10.0)];
        MarkerTriangulation::new(&pts, 5.0).unwrap()
    }

    #[test]
    fn barycentric_reproduces_the_point() {
        let (a, b, c) = (DVec2::new(0.0, 0.0), DVec2::new(4.0, 0.0), DVec2::new(0.0, 3.0));
        let p = DVec2::new(1.0, 1.0);
        let w = barycentric(a, b, c, p);
        let q = a * w[0] + b * w[1] + c * w[2];
        assert!((q - p).length() < 1e-12);
        assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn inside_weights_sum_to_one_and_reproduce_position() {
        let t = square();
        let pts = [DVec2::new(0.0, 0.0), DVec2::new(10.0, 0.0), DVec2::new(10.0, 10.0), DVec2::new(0.0, 10.0)];
        for &(x, y) in &[(2.0, 3.0), (7.5, 1.0), (5.0, 5.0), (10.0, 4.0), (0.0, 0.0)] {
            let w = t.weights(DVec2::new(x, y));
            assert!(w.inside);
            let s: f32 = w.weights.iter().sum();
            assert!((s - 1.0).abs() < 1e-6, "sum {s} at ({x},{y})");
            let mut q = DVec2::ZERO;
            for k in 0..3 {
                q += pts[w.markers[k] as usize] * w.weights[k] as f64;
            }
            assert!((q - DVec2::new(x, y)).length() < 1e-5, "{q:?} != ({x},{y})");
        }
    }

    #[test]
    fn outside_weights_fade_with_distance() {
        let t = square();
        let near = t.weights(DVec2::new(5.0, -1.0));
        let far = t.weights(DVec2::new(5.0, -6.0));
        assert!(!near.inside);
        let s_near: f32 = near.weights.iter().sum();
        let s_far: f32 = far.weights.iter().sum();
        assert!((s_near as f64 - attenuation(1.0, 5.0)).abs() < 1e-6, "{s_near}");
        assert_eq!(s_far, 0.0);
    }

    #[test]
    fn duplicate_and_degenerate_markers_are_errors() {
        let dup = [DVec2::new(0.0, 0.0), DVec2::new(1.0, 0.0), DVec2::new(0.0, 0.0), DVec2::new(0.0, 1.0)];
        assert_eq!(MarkerTriangulation::new(&dup, 1.0).err(), Some(FaceError::DuplicateMarker { marker: 2 }));
        let line = [DVec2::new(0.0, 0.0), DVec2::new(1.0, 0.0), DVec2::new(2.0, 0.0)];
        assert_eq!(MarkerTriangulation::new(&line, 1.0).err(), Some(FaceError::DegenerateMarkers));
    }
}
