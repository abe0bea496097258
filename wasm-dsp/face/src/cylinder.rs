//! Projection of face points onto a vertical cylinder around the head, the 2D domain in which the
//! markers are triangulated (the paper's rule), plus the mouth-slit shift that separates the lips.

use glam::{DVec2, Vec3};

/// A vertical cylinder (axis parallel to y through `(cx, cz)`) and the mouth-gap rule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CylinderDomain {
    /// Axis position, x (mm).
    pub cx: f64,
    /// Axis position, z (mm).
    pub cz: f64,
    /// Radius (mm): the arc-length scale of the angular coordinate.
    pub radius: f64,
    /// How far the lower layer is shifted down in the domain at the mouth (mm).
    pub gap_mm: f64,
    /// Angular half-width (as arc length, mm) of the mouth slit: full shift inside it.
    pub corner_half_width_mm: f64,
    /// Arc length (mm) over which the shift tapers to zero beyond the corners.
    pub taper_mm: f64,
}

impl CylinderDomain {
    /// Cylinder coordinates `(u, h)`: `u` = radius x angle from the front (mm of arc, + to the
    /// subject's left), `h` = height y (mm). Points of the lower layer are shifted down by the gap,
    /// fully within the mouth's width and tapering smoothly to zero beyond the corners.
    pub fn project(&self, p: Vec3, lower: bool) -> DVec2 {
        let u = self.radius * (p.x as f64 - self.cx).atan2(p.z as f64 - self.cz);
        let mut h = p.y as f64;
        if lower {
            h -= self.gap_mm * self.taper(u.abs());
        }
        DVec2::new(u, h)
    }

    /// 1 within the mouth's half-width, smoothly down to 0 over `taper_mm` beyond it.
    fn taper(&self, au: f64) -> f64 {
        if au <= self.corner_half_width_mm {
            return 1.0;
        }
        let t = ((au - self.corner_half_width_mm) / self.taper_mm.max(1e-9)).min(1.0);
        1.0 - t * t * (3.0 - 2.0 * t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dom() -> CylinderDomain {
        CylinderDomain { cx: 0.0, cz: -17.0, radius: 77.0, gap_mm: 20.0, corner_half_width_mm: 30.0, taper_mm: 15.0 }
    }

    #[test]
    fn front_point_maps_to_zero_angle() {
        let p = dom().project(Vec3::new(0.0, 12.5, 60.0), false);
        assert_eq!(p, DVec2::new(0.0, 12.5));
    }

    #[test]
    fn angle_is_arc_length_on_the_cylinder() {
        // a point at 90 degrees to the right of the axis: u = -radius * pi/2
        let p = dom().project(Vec3::new(-50.0, 0.0, -17.0), false);
        assert!((p.x + 77.0 * core::f64::consts::FRAC_PI_2).abs() < 1e-9, "{p:?}");
    }

    #[test]
    fn lower_layer_shift_tapers_beyond_corners() {
        let d = dom();
        let centre = d.project(Vec3::new(0.0, -50.0, 50.0), true);
        assert_eq!(centre.y, -70.0);
        // far to the side the shift is gone
        let side = d.project(Vec3::new(-70.0, -50.0, 0.0), true);
        assert!((side.y + 50.0).abs() < 1e-9, "{side:?}");
    }
}
