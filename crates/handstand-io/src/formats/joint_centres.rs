//! Joint centres from skin markers (docs/INPUT.md, "Marker sets and joint centres"). No marker
//! sits on a joint centre: the hip's is inside the pelvis, the shoulder's below the acromion.
//! These are the published estimates, in metres, on one frame's 3D marker positions.

/// A point or a vector in the file's 3D axes, metres.
pub type P3 = [f64; 3];

fn sub(a: P3, b: P3) -> P3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn add(a: P3, b: P3) -> P3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn scale(a: P3, k: f64) -> P3 {
    [a[0] * k, a[1] * k, a[2] * k]
}

fn dot(a: P3, b: P3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: P3, b: P3) -> P3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn norm(a: P3) -> f64 {
    dot(a, a).sqrt()
}

/// `a` scaled to length 1 (NaN where `a` is zero or NaN, so a missing frame stays missing).
fn unit(a: P3) -> P3 {
    scale(a, 1.0 / norm(a))
}

/// The point halfway between `a` and `b`.
pub fn midpoint(a: P3, b: P3) -> P3 {
    scale(add(a, b), 0.5)
}

pub fn distance(a: P3, b: P3) -> f64 {
    norm(sub(a, b))
}

/// The pelvis of the ISB recommendation (Wu et al. 2002): origin halfway between the anterior
/// superior iliac spines (ASIS), Z from the left ASIS to the right, X anterior in the plane
/// of the ASIS and the posterior superior iliac spines (PSIS), Y = Z x X superior.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pelvis {
    pub origin: P3,
    pub x_anterior: P3,
    pub y_superior: P3,
    pub z_right: P3,
    /// Distance between the ASIS, m.
    pub width_m: f64,
    /// Distance between the midpoints of the ASIS and of the PSIS, m.
    pub depth_m: f64,
}

impl Pelvis {
    /// From both ASIS and the midpoint of the PSIS (or the sacral marker, which Plug-in Gait
    /// and the Helen Hayes set put there).
    pub fn from_markers(right_asis: P3, left_asis: P3, mid_psis: P3) -> Pelvis {
        let origin = midpoint(right_asis, left_asis);
        let z_right = unit(sub(right_asis, left_asis));
        let forward = sub(origin, mid_psis);
        let x_anterior = unit(sub(forward, scale(z_right, dot(forward, z_right))));
        Pelvis {
            origin,
            x_anterior,
            y_superior: cross(z_right, x_anterior),
            z_right,
            width_m: distance(right_asis, left_asis),
            depth_m: norm(forward),
        }
    }

    /// A point given in the pelvis axes (anterior, superior, right), in the file's axes.
    pub fn to_global(&self, local: P3) -> P3 {
        add(
            self.origin,
            add(
                scale(self.x_anterior, local[0]),
                add(
                    scale(self.y_superior, local[1]),
                    scale(self.z_right, local[2]),
                ),
            ),
        )
    }
}

/// The hip joint centre by Harrington et al. (2007), J. Biomech. 40:595-602, the regression
/// on pelvis width PW and depth PD (mm), in the pelvis axes from the ASIS midpoint:
///
/// ```text
/// x = -0.24 PD - 9.9    y = -0.30 PW - 10.9    z = ±(0.33 PW + 7.3)   (+ right)
/// ```
///
/// It needs no leg length and predicted the centres found by MRI with a smaller error than
/// Davis et al. (1991), in adults and children (Harrington et al. 2007; Sangeux et al. 2011),
/// hence the default.
pub fn harrington_hip(pelvis: &Pelvis, right: bool) -> P3 {
    let (pw_mm, pd_mm) = (pelvis.width_m * 1000.0, pelvis.depth_m * 1000.0);
    let side = if right { 1.0 } else { -1.0 };
    pelvis.to_global(scale(
        [
            -0.24 * pd_mm - 9.9,
            -0.30 * pw_mm - 10.9,
            side * (0.33 * pw_mm + 7.3),
        ],
        0.001,
    ))
}

/// The hip joint centre by Davis et al. (1991), Hum. Mov. Sci. 10:575-587, as Vicon's
/// Plug-in Gait computes it from the leg length LL (ASIS to medial malleolus, mm) and the
/// marker radius r (mm): with C = 0.115 LL - 15.3, d = 0.1288 LL - 48.56, θ = 28.4°, β = 18°
/// and half the ASIS distance a, in the pelvis axes (anterior, superior, right):
///
/// ```text
/// x = C cos θ sin β - (d + r) cos β
/// y = -C cos θ cos β - (d + r) sin β
/// z = ±(a - C sin θ)   (+ right)
/// ```
pub fn davis_hip(pelvis: &Pelvis, leg_length_m: f64, marker_radius_m: f64, right: bool) -> P3 {
    let (ll, r) = (leg_length_m * 1000.0, marker_radius_m * 1000.0);
    let c = 0.115 * ll - 15.3;
    let d = 0.1288 * ll - 48.56;
    let (theta, beta) = (28.4_f64.to_radians(), 18.0_f64.to_radians());
    let a = pelvis.width_m * 1000.0 / 2.0;
    let side = if right { 1.0 } else { -1.0 };
    pelvis.to_global(scale(
        [
            c * theta.cos() * beta.sin() - (d + r) * beta.cos(),
            -c * theta.cos() * beta.cos() - (d + r) * beta.sin(),
            side * (a - c * theta.sin()),
        ],
        0.001,
    ))
}

/// Share of the distance between the acromion markers by which the glenohumeral joint centre
/// lies below the acromion marker (Rab, Petuskey and Bagley 2002, Gait & Posture 15:113-119).
pub const RAB_SHOULDER_SHARE: f64 = 0.17;

/// The shoulder joint centre `offset_m` below the acromion marker along the trunk, towards
/// the hips: `down` is any vector pointing from the shoulders to the hips.
pub fn shoulder_below_acromion(acromion: P3, down: P3, offset_m: f64) -> P3 {
    add(acromion, scale(unit(down), offset_m))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A pelvis of known geometry (width 0.24 m, depth 0.16 m) turned and moved in the lab.
    fn placed_pelvis() -> (P3, P3, P3, Pelvis) {
        // Pelvis axes in the lab: a rotation about a skew axis, then a translation.
        let (a, b) = (0.7_f64, -0.4_f64);
        let x = [a.cos() * b.cos(), a.sin() * b.cos(), -b.sin()];
        let z0 = [-a.sin(), a.cos(), 0.0];
        let y = cross(z0, x);
        let z = cross(x, y);
        let o = [1.2, -0.3, 0.9];
        let at = |p: P3| add(o, add(scale(x, p[0]), add(scale(y, p[1]), scale(z, p[2]))));
        let rasi = at([0.0, 0.0, 0.12]);
        let lasi = at([0.0, 0.0, -0.12]);
        let psis = at([-0.16, 0.02, 0.0]);
        (x, y, z, Pelvis::from_markers(rasi, lasi, psis))
    }

    #[test]
    fn the_pelvis_frame_is_the_geometry_it_was_built_from() {
        let (x, y, z, p) = placed_pelvis();
        assert!((p.width_m - 0.24).abs() < 1e-12);
        assert!((p.depth_m - (0.16_f64.powi(2) + 0.02_f64.powi(2)).sqrt()).abs() < 1e-12);
        assert!(distance(p.z_right, z) < 1e-12);
        // X is the direction from the PSIS to the ASIS, perpendicular to Z: here the PSIS sit
        // 2 cm high, so X and Y turn from the built x and y by atan(0.02 / 0.16) about Z.
        let tilt = (0.02_f64 / 0.16).atan();
        let (c, s) = (tilt.cos(), tilt.sin());
        assert!(distance(p.x_anterior, sub(scale(x, c), scale(y, s))) < 1e-12);
        assert!(distance(p.y_superior, add(scale(y, c), scale(x, s))) < 1e-12);
    }

    #[test]
    fn harrington_on_a_known_pelvis_to_a_tenth_of_a_millimetre() {
        let (_, _, _, p) = placed_pelvis();
        let pd_mm = p.depth_m * 1000.0;
        for right in [true, false] {
            let hjc = harrington_hip(&p, right);
            let rel = sub(hjc, p.origin);
            let local = [
                dot(rel, p.x_anterior),
                dot(rel, p.y_superior),
                dot(rel, p.z_right),
            ];
            let side = if right { 1.0 } else { -1.0 };
            // PD = 161.2 mm, PW = 240 mm: x = -48.60, y = -82.9, z = ±86.5 mm.
            assert!((pd_mm - 161.245).abs() < 1e-3, "{pd_mm}");
            let want = [-0.048599, -0.0829, side * 0.0865];
            assert!(distance(local, want) < 1e-6, "{local:?} vs {want:?}");
        }
    }

    #[test]
    fn davis_for_a_900_mm_leg_matches_the_hand_computed_centre() {
        // ASIS 240 mm apart, level with the PSIS 160 mm behind: the pelvis axes are the lab's.
        let p = Pelvis::from_markers([0.0, 0.0, 0.12], [0.0, 0.0, -0.12], [-0.16, 0.0, 0.0]);
        let hjc = davis_hip(&p, 0.90, 0.007, true);
        // C = 88.2, d = 67.36 mm: x = -46.75, y = -96.77, z = 120 - 41.95 = 78.05 mm.
        let want = [-0.046745, -0.096766, 0.078050];
        assert!(distance(hjc, want) < 1e-6, "{hjc:?}");
        let left = davis_hip(&p, 0.90, 0.007, false);
        assert!((left[2] + 0.078050).abs() < 1e-6, "{left:?}");
    }

    #[test]
    fn the_shoulder_centre_is_below_the_acromion_along_the_trunk() {
        let c = shoulder_below_acromion([0.1, 1.4, 0.2], [0.0, -2.0, 0.0], 0.05);
        assert!(distance(c, [0.1, 1.35, 0.2]) < 1e-12);
        // Upside down, "below" is towards the hips, which are now above.
        let c = shoulder_below_acromion([0.1, 0.4, 0.2], [0.0, 0.5, 0.0], 0.05);
        assert!(distance(c, [0.1, 0.45, 0.2]) < 1e-12);
        assert!(shoulder_below_acromion([0.0; 3], [0.0; 3], 0.05)[0].is_nan());
    }
}
