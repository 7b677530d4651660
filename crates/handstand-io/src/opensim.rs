//! Files for OpenSim: storage (.sto) files of joint angles and of joint loads with OpenSim's
//! inverse-dynamics column names, and a TRC of the filtered planar joint centres.

use crate::formats::trc;
use handstand::analysis::Analysis;

fn sto(
    name: &str,
    in_degrees: bool,
    columns: &[&str],
    rows: impl Iterator<Item = Vec<f64>>,
) -> String {
    let rows: Vec<Vec<f64>> = rows.collect();
    let mut out = format!(
        "{name}\nversion=1\nnRows={}\nnColumns={}\ninDegrees={}\nendheader\ntime",
        rows.len(),
        columns.len() + 1,
        if in_degrees { "yes" } else { "no" }
    );
    for c in columns {
        out.push('\t');
        out.push_str(c);
    }
    out.push('\n');
    for r in rows {
        let cells: Vec<String> = r
            .iter()
            .map(|v| {
                if v.is_finite() {
                    format!("{v}")
                } else {
                    "NaN".into()
                }
            })
            .collect();
        out.push_str(&cells.join("\t"));
        out.push('\n');
    }
    out
}

/// Column names of `angles.sto`.
pub const ANGLE_COLUMNS: [&str; 6] = [
    "wrist_angle",
    "shoulder_angle",
    "hip_angle",
    "trunk_angle",
    "legs_angle",
    "cm_angle",
];

/// Joint and segment angles in degrees (`inDegrees=yes`): the wrist angle theta1, shoulder
/// and hip joint angles, trunk and leg segment angles theta2 and theta3, and the CM angle.
pub fn angles_sto(a: &Analysis) -> String {
    sto(
        "handstand joint angles",
        true,
        &ANGLE_COLUMNS,
        a.frames.iter().map(|f| {
            vec![
                f.time_s,
                f.theta_rad[0].to_degrees(),
                f.shoulder_angle_rad.to_degrees(),
                f.hip_angle_rad.to_degrees(),
                f.theta_rad[1].to_degrees(),
                f.theta_rad[2].to_degrees(),
                f.cm_angle_rad.to_degrees(),
            ]
        }),
    )
}

/// Column names of `loads.sto`, in OpenSim's inverse-dynamics style: `<coordinate>_moment` for
/// the rotational coordinates, `<coordinate>_force` for the joints' translations.
pub const LOAD_COLUMNS: [&str; 9] = [
    "wrist_flexion_moment",
    "shoulder_flexion_moment",
    "hip_flexion_moment",
    "wrist_tx_force",
    "wrist_ty_force",
    "shoulder_tx_force",
    "shoulder_ty_force",
    "hip_tx_force",
    "hip_ty_force",
];

/// Joint moments (N m) and forces (N), as in `timeseries.csv`: on the distal link by the
/// proximal body, counterclockwise positive.
pub fn loads_sto(a: &Analysis) -> String {
    sto(
        "handstand inverse dynamics",
        false,
        &LOAD_COLUMNS,
        a.frames.iter().map(|f| {
            let l = &f.loads;
            vec![
                f.time_s,
                l[0].torque_nm,
                l[1].torque_nm,
                l[2].torque_nm,
                l[0].force_n.x,
                l[0].force_n.y,
                l[1].force_n.x,
                l[1].force_n.y,
                l[2].force_n.x,
                l[2].force_n.y,
            ]
        }),
    )
}

/// The filtered planar joint centres as a TRC (metres, Z = 0).
pub fn markers_trc(a: &Analysis) -> String {
    let time: Vec<f64> = a.frames.iter().map(|f| f.time_s).collect();
    let names = ["wrist", "shoulder", "hip", "ankle"];
    let markers: Vec<(&str, Vec<(f64, f64)>)> = names
        .iter()
        .enumerate()
        .map(|(j, n)| {
            (
                *n,
                a.frames
                    .iter()
                    .map(|f| {
                        let p = f.posture.joints()[j];
                        (p.x, p.y)
                    })
                    .collect(),
            )
        })
        .collect();
    trc::write("markers.trc", &time, &markers)
}
