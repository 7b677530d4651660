//! The columns of `timeseries.csv`, each defined once: its name (unit suffix included), its
//! unit, what it means, how it is computed, and the accessor that gives its value at a
//! frame. The CSV writer (`output::write_timeseries`), docs/OUTPUTS.md (`markdown`) and the
//! report (`column`) all take them from `COLUMNS`.

use handstand::analysis::{Analysis, FrameValue};
use handstand::inverse_dynamics::{HIP, SHOULDER, WRIST};
use handstand::strength::{utilisation_series, Capacities, Direction};
use handstand::study::over_normalized_time;
use handstand::uncertainty::SERIES;

/// One cell of `timeseries.csv`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cell {
    /// Written with `output::DECIMALS` decimals; empty when not finite.
    Number(f64),
    Text(&'static str),
}

/// One column of `timeseries.csv`.
#[derive(Clone, Copy, Debug)]
pub struct Column {
    /// The header, its unit as the suffix (`T_shoulder_Nm`).
    pub name: &'static str,
    /// The unit, as people write it (`N m`); empty for a name.
    pub unit: &'static str,
    /// What it is, for a label or a legend.
    pub meaning: &'static str,
    /// How it is computed: one sentence naming the equation or the module.
    pub computed: &'static str,
    /// Its value at frame `k` of an analysis.
    pub value: fn(&Analysis, usize) -> Cell,
}

fn num(v: f64) -> Cell {
    Cell::Number(v)
}

/// The wrist angle that balances the frame, degrees; NaN where the CM is on the wrist.
fn balance_deg(a: &Analysis, k: usize) -> f64 {
    a.frames[k]
        .balance_theta1_rad
        .map_or(f64::NAN, f64::to_degrees)
}

const JOINT: &str = "Joint centre, filtered (Winter's zero-lag Butterworth, `handstand::filter`) and mirrored if the trial faced -x; origin at the wrist.";
const THETA: &str = "Unwrapped atan2 of the link from its chain-proximal to its distal joint, counterclockwise from the right horizontal (docs/MODEL.md §2, `handstand::kinematics`).";
const OMEGA: &str = "Central difference of theta over time (`handstand::differentiation`).";
const ALPHA: &str = "Second central difference of theta over time (`handstand::differentiation`).";
const CM: &str = "Whole-body CM relative to the wrist, c = sum m_i c_i / M over the three links (docs/MODEL.md §5, `handstand::center_of_mass`).";
const FORCE: &str = "Newton-Euler from the legs inward, F_i = m_i (a_i - g) + F_{i+1} (the paper's Appendix, docs/MODEL.md §4, `handstand::inverse_dynamics`).";
const TORQUE: &str = "Newton-Euler from the legs inward, T_i = I_i alpha_i + T_{i+1} + (c_i - P_i) x F_i + (D_i - c_i) x F_{i+1} (the paper's Appendix, docs/MODEL.md §4, `handstand::inverse_dynamics`).";

/// The columns of `timeseries.csv`, in order.
pub const COLUMNS: [Column; 37] = [
    Column {
        name: "time_s",
        unit: "s",
        meaning: "Time of the frame",
        computed: "As read from the trial, or rebuilt from the frame rate when the clock was rounded (`handstand::clock`).",
        value: |a, k| num(a.frames[k].time_s),
    },
    Column {
        name: "wrist_x_m",
        unit: "m",
        meaning: "Wrist x",
        computed: JOINT,
        value: |a, k| num(a.frames[k].posture.wrist.x),
    },
    Column {
        name: "wrist_y_m",
        unit: "m",
        meaning: "Wrist y",
        computed: JOINT,
        value: |a, k| num(a.frames[k].posture.wrist.y),
    },
    Column {
        name: "shoulder_x_m",
        unit: "m",
        meaning: "Shoulder x",
        computed: JOINT,
        value: |a, k| num(a.frames[k].posture.shoulder.x),
    },
    Column {
        name: "shoulder_y_m",
        unit: "m",
        meaning: "Shoulder y",
        computed: JOINT,
        value: |a, k| num(a.frames[k].posture.shoulder.y),
    },
    Column {
        name: "hip_x_m",
        unit: "m",
        meaning: "Hip x",
        computed: JOINT,
        value: |a, k| num(a.frames[k].posture.hip.x),
    },
    Column {
        name: "hip_y_m",
        unit: "m",
        meaning: "Hip y",
        computed: JOINT,
        value: |a, k| num(a.frames[k].posture.hip.y),
    },
    Column {
        name: "ankle_x_m",
        unit: "m",
        meaning: "Ankle x",
        computed: JOINT,
        value: |a, k| num(a.frames[k].posture.ankle.x),
    },
    Column {
        name: "ankle_y_m",
        unit: "m",
        meaning: "Ankle y",
        computed: JOINT,
        value: |a, k| num(a.frames[k].posture.ankle.y),
    },
    Column {
        name: "theta1_deg",
        unit: "deg",
        meaning: "Arms angle theta1 (wrist to shoulder)",
        computed: THETA,
        value: |a, k| num(a.frames[k].theta_rad[0].to_degrees()),
    },
    Column {
        name: "theta2_deg",
        unit: "deg",
        meaning: "Trunk angle theta2 (shoulder to hip)",
        computed: THETA,
        value: |a, k| num(a.frames[k].theta_rad[1].to_degrees()),
    },
    Column {
        name: "theta3_deg",
        unit: "deg",
        meaning: "Legs angle theta3 (hip to ankle)",
        computed: THETA,
        value: |a, k| num(a.frames[k].theta_rad[2].to_degrees()),
    },
    Column {
        name: "shoulder_angle_deg",
        unit: "deg",
        meaning: "Shoulder joint angle S (0 arms along the trunk, 180 overhead)",
        computed: "S = theta1 + 180 - theta2, continuous (docs/MODEL.md §2, `handstand::kinematics`).",
        value: |a, k| num(a.frames[k].shoulder_angle_rad.to_degrees()),
    },
    Column {
        name: "hip_angle_deg",
        unit: "deg",
        meaning: "Hip joint angle H (180 straight, small when piked)",
        computed: "H = theta2 + 180 - theta3, continuous (docs/MODEL.md §2, `handstand::kinematics`).",
        value: |a, k| num(a.frames[k].hip_angle_rad.to_degrees()),
    },
    Column {
        name: "omega1_rad_s",
        unit: "rad/s",
        meaning: "Angular velocity of the arms",
        computed: OMEGA,
        value: |a, k| num(a.frames[k].omega_rad_s[0]),
    },
    Column {
        name: "omega2_rad_s",
        unit: "rad/s",
        meaning: "Angular velocity of the trunk",
        computed: OMEGA,
        value: |a, k| num(a.frames[k].omega_rad_s[1]),
    },
    Column {
        name: "omega3_rad_s",
        unit: "rad/s",
        meaning: "Angular velocity of the legs",
        computed: OMEGA,
        value: |a, k| num(a.frames[k].omega_rad_s[2]),
    },
    Column {
        name: "alpha1_rad_s2",
        unit: "rad/s²",
        meaning: "Angular acceleration of the arms",
        computed: ALPHA,
        value: |a, k| num(a.frames[k].alpha_rad_s2[0]),
    },
    Column {
        name: "alpha2_rad_s2",
        unit: "rad/s²",
        meaning: "Angular acceleration of the trunk",
        computed: ALPHA,
        value: |a, k| num(a.frames[k].alpha_rad_s2[1]),
    },
    Column {
        name: "alpha3_rad_s2",
        unit: "rad/s²",
        meaning: "Angular acceleration of the legs",
        computed: ALPHA,
        value: |a, k| num(a.frames[k].alpha_rad_s2[2]),
    },
    Column {
        name: "cm_x_m",
        unit: "m",
        meaning: "Whole-body CM x (0: above the wrist)",
        computed: CM,
        value: |a, k| num(a.frames[k].cm.x),
    },
    Column {
        name: "cm_y_m",
        unit: "m",
        meaning: "Whole-body CM y",
        computed: CM,
        value: |a, k| num(a.frames[k].cm.y),
    },
    Column {
        name: "cm_angle_deg",
        unit: "deg",
        meaning: "CM position: the angle of the wrist-to-CM vector (90 straight above the wrist), as in Table 1",
        computed: "atan2 of the CM relative to the wrist, counterclockwise from the right horizontal (docs/MODEL.md §2).",
        value: |a, k| num(a.frames[k].cm_angle_rad.to_degrees()),
    },
    Column {
        name: "F_wrist_x_N",
        unit: "N",
        meaning: "Horizontal force of the bar on the arms",
        computed: FORCE,
        value: |a, k| num(a.frames[k].loads[WRIST].force_n.x),
    },
    Column {
        name: "F_wrist_y_N",
        unit: "N",
        meaning: "Vertical force of the bar on the arms",
        computed: FORCE,
        value: |a, k| num(a.frames[k].loads[WRIST].force_n.y),
    },
    Column {
        name: "T_wrist_Nm",
        unit: "N m",
        meaning: "Wrist torque on the arms (counterclockwise positive)",
        computed: TORQUE,
        value: |a, k| num(a.frames[k].loads[WRIST].torque_nm),
    },
    Column {
        name: "F_shoulder_x_N",
        unit: "N",
        meaning: "Horizontal force on the trunk by the arms at the shoulder",
        computed: FORCE,
        value: |a, k| num(a.frames[k].loads[SHOULDER].force_n.x),
    },
    Column {
        name: "F_shoulder_y_N",
        unit: "N",
        meaning: "Vertical force on the trunk by the arms at the shoulder",
        computed: FORCE,
        value: |a, k| num(a.frames[k].loads[SHOULDER].force_n.y),
    },
    Column {
        name: "T_shoulder_Nm",
        unit: "N m",
        meaning: "Shoulder torque on the trunk (counterclockwise positive; flexion that lifts the legs is negative)",
        computed: TORQUE,
        value: |a, k| num(a.frames[k].loads[SHOULDER].torque_nm),
    },
    Column {
        name: "F_hip_x_N",
        unit: "N",
        meaning: "Horizontal force on the legs by the trunk at the hip",
        computed: FORCE,
        value: |a, k| num(a.frames[k].loads[HIP].force_n.x),
    },
    Column {
        name: "F_hip_y_N",
        unit: "N",
        meaning: "Vertical force on the legs by the trunk at the hip",
        computed: FORCE,
        value: |a, k| num(a.frames[k].loads[HIP].force_n.y),
    },
    Column {
        name: "T_hip_Nm",
        unit: "N m",
        meaning: "Hip torque on the legs (counterclockwise positive)",
        computed: TORQUE,
        value: |a, k| num(a.frames[k].loads[HIP].torque_nm),
    },
    Column {
        name: "T_shoulder_pct_planche",
        unit: "%",
        meaning: "Shoulder torque as a share of the planche's (+100: a planche's effort)",
        computed: "100 T_shoulder / T_planche, T_planche = -g (m2 r2 + m3 (l2 + r3)) (docs/MODEL.md §5, `handstand::balance`).",
        value: |a, k| num(a.frames[k].shoulder_pct_planche),
    },
    Column {
        name: "balance_theta1_deg",
        unit: "deg",
        meaning: "The arms angle that would put the CM straight above the wrist, S and H as they are; empty when the CM is on the wrist",
        computed: "Closed form: the body turned rigidly about the wrist until the wrist-to-CM vector points up (docs/MODEL.md §5, `handstand::balance`).",
        value: |a, k| num(balance_deg(a, k)),
    },
    Column {
        name: "wrist_correction_deg",
        unit: "deg",
        meaning: "How far the arms are from balance: balance_theta1_deg - theta1_deg; empty with it",
        computed: "balance_theta1_deg minus theta1_deg.",
        value: |a, k| num(balance_deg(a, k) - a.frames[k].theta_rad[0].to_degrees()),
    },
    Column {
        name: "phase",
        unit: "",
        meaning: "The movement phase of the frame: rest_before, ip_to_ghjf, ghjf_to_fp, rest_after; movement between IP and FP without GHJF; empty when no event was found",
        computed: "From the phase events of `handstand::phases` (docs/PHASES.md); IP, GHJF and FP frames start their phase (`output::phase_name`).",
        value: |a, k| Cell::Text(crate::output::phase_name(a, k)),
    },
    Column {
        name: "T_wrist_pct_body_weight_m",
        unit: "m",
        meaning: "Wrist torque per body weight: the horizontal offset of the CM from the wrist that gravity alone would need for this torque",
        computed: "T_wrist / (M g), M the body mass, g = 9.81 m/s² (at rest it equals cm_x_m, docs/MODEL.md §4).",
        value: |a, k| num(a.frames[k].loads[WRIST].torque_nm / (a.model.total_mass_kg() * handstand::vec2::G_M_S2)),
    },
];

/// The column named `name`: one of `COLUMNS`.
pub fn column(name: &str) -> Option<&'static Column> {
    COLUMNS.iter().find(|c| c.name == name)
}

/// The two band columns of `analyze --uncertainty` for one of `handstand::uncertainty::SERIES`.
pub fn band_columns(series: &str) -> [String; 2] {
    [format!("{series}_p05"), format!("{series}_p95")]
}

/// `strength`'s column of each frame's time from the film's IP (its first frame where IP was
/// not found), the one time base of its film and its best press (which starts there).
pub const TIME_FROM_IP_COLUMN: &str = "time_from_ip_s";

/// The utilisation column of `strength` for one joint and direction.
pub fn utilisation_column(d: Direction) -> String {
    format!("{}_utilisation", d.name())
}

/// A column a command appends to `timeseries.csv`: its name and a value per frame.
#[derive(Clone, Debug, PartialEq)]
pub struct ExtraColumn {
    pub name: String,
    pub values: Vec<f64>,
}

/// The columns `strength` appends to a motion's timeseries: `TIME_FROM_IP_COLUMN` (the
/// frame's time less `t0_s`, the film's start on `a`'s clock) and a `utilisation_column`
/// per joint and direction.
pub fn utilisation_columns(a: &Analysis, caps: &Capacities, t0_s: f64) -> Vec<ExtraColumn> {
    let u = utilisation_series(a, caps);
    let mut out = vec![ExtraColumn {
        name: TIME_FROM_IP_COLUMN.to_string(),
        values: a.frames.iter().map(|f| f.time_s - t0_s).collect(),
    }];
    out.extend(
        Direction::ALL
            .iter()
            .enumerate()
            .map(|(j, &d)| ExtraColumn {
                name: utilisation_column(d),
                values: u.iter().map(|row| row[j]).collect(),
            }),
    );
    out
}

/// The quantities `comparison.csv` (`simulate --like`) sets side by side, film then
/// simulation: name (with its unit), meaning, and the value of a frame.
pub const COMPARISON_SERIES: [(&str, &str, FrameValue); 4] = [
    ("omega2_rad_s", "trunk angular velocity", |f| {
        f.omega_rad_s[1]
    }),
    ("omega3_rad_s", "legs angular velocity", |f| {
        f.omega_rad_s[2]
    }),
    ("shoulder_angle_deg", "shoulder angle S", |f| {
        f.shoulder_angle_rad.to_degrees()
    }),
    (
        "T_shoulder_pct_planche",
        "shoulder torque as a percentage of the planche torque",
        |f| f.shoulder_pct_planche,
    ),
];

/// Points of normalized time in `comparison.csv`: 0, 1, ..., 100 % of the press.
pub const COMPARISON_POINTS: usize = 101;

/// `comparison.csv`: film and simulation at `COMPARISON_POINTS` points of normalized time,
/// IP to FP (`handstand::study::over_normalized_time`), `film_<name>` then `sim_<name>` for
/// each of `COMPARISON_SERIES`.
pub fn comparison_csv(film: &Analysis, sim: &Analysis) -> String {
    let n = COMPARISON_POINTS;
    let series: Vec<(Vec<f64>, Vec<f64>)> = COMPARISON_SERIES
        .iter()
        .map(|(_, _, g)| {
            (
                over_normalized_time(film, n, g),
                over_normalized_time(sim, n, g),
            )
        })
        .collect();
    let mut out = String::from("pct_of_press");
    for (name, _, _) in &COMPARISON_SERIES {
        out.push_str(&format!(",film_{name},sim_{name}"));
    }
    out.push('\n');
    for i in 0..n {
        out.push_str(&format!("{i}"));
        for (f, s) in &series {
            out.push_str(&format!(",{:.6},{:.6}", f[i], s[i]));
        }
        out.push('\n');
    }
    out
}

/// The table of docs/OUTPUTS.md that describes `comparison.csv`.
pub fn comparison_markdown() -> String {
    let mut out = String::from(
        "| column | meaning |\n|---|---|\n| `pct_of_press` | normalized time, % of the press from IP (0) to FP (100) |\n",
    );
    for (name, meaning, _) in &COMPARISON_SERIES {
        for (who, whose) in [("film", "the film's"), ("sim", "the simulation's")] {
            out.push_str(&format!(
                "| `{who}_{name}` | {whose} {meaning}, linearly interpolated at that time |\n"
            ));
        }
    }
    out
}

/// Escapes a table cell of Markdown.
fn md(s: &str) -> String {
    s.replace('|', "\\|")
}

/// The tables of docs/OUTPUTS.md that describe `timeseries.csv`: every column of
/// `COLUMNS`, then the band columns (`band_columns`) and the utilisation columns
/// (`utilisation_column`) that some commands append.
pub fn markdown() -> String {
    let mut out =
        String::from("| column | unit | meaning | how it is computed |\n|---|---|---|---|\n");
    for c in &COLUMNS {
        out.push_str(&format!(
            "| `{}` | {} | {} | {} |\n",
            c.name,
            c.unit,
            md(c.meaning),
            md(c.computed)
        ));
    }
    out.push_str("\nWith `analyze --uncertainty N`, after those, two columns per banded quantity:\n\n| column | unit | meaning |\n|---|---|---|\n");
    for (name, _) in SERIES {
        let unit = column(name).map_or("", |c| c.unit);
        let [p05, p95] = band_columns(name);
        out.push_str(&format!(
            "| `{p05}`, `{p95}` | {unit} | 5th and 95th percentiles of `{name}` over the draws at this frame (`handstand::uncertainty`) |\n"
        ));
    }
    out.push_str("\n`strength` appends to `film/timeseries.csv` and `optimal/timeseries.csv`:\n\n| column | unit | meaning |\n|---|---|---|\n");
    out.push_str(&format!(
        "| `{TIME_FROM_IP_COLUMN}` | s | time from the film's IP (its first frame where IP was not found), where the best press starts: the one time base of both files and of `summary.json` (`time_s` is the file's clock in `film/`) |\n"
    ));
    for d in Direction::ALL {
        out.push_str(&format!(
            "| `{}` | 1 | {} demand over capacity at this frame's angle and speed (`handstand::strength`); above 1 it exceeds the capacity |\n",
            utilisation_column(d),
            d.name().replace('_', " ")
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_column_has_a_unit_suffix_a_meaning_and_a_way_to_compute_it() {
        for c in &COLUMNS {
            assert!(
                !c.meaning.is_empty() && c.computed.ends_with('.'),
                "{}",
                c.name
            );
            assert_eq!(COLUMNS.iter().filter(|d| d.name == c.name).count(), 1);
        }
        assert_eq!(column("T_shoulder_Nm").map(|c| c.unit), Some("N m"));
        assert_eq!(column("time_s").map(|c| c.unit), Some("s"));
        assert!(column("T_shoulder").is_none());
    }

    #[test]
    fn every_banded_series_is_a_column() {
        for (name, _) in SERIES {
            assert!(column(name).is_some(), "{name}");
        }
    }
}
