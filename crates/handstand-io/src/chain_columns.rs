//! The columns of `timeseries.csv` for a press variation's chain (docs/VARIATIONS.md): the
//! pike press's [`COLUMNS`](crate::columns::COLUMNS) in their order, with every joint and link
//! of the chain where the pike press has its four joints and three links. A bent-arm press
//! adds `elbow_x_m`, `elbow_y_m`, `theta4_deg`, `elbow_angle_deg`, `omega4_rad_s`,
//! `alpha4_rad_s2`, `F_elbow_x_N`, `F_elbow_y_N`, `T_elbow_Nm` and `T_elbow_pct_planche`; its
//! theta1..4 are the forearms, upper arms, trunk and legs. For the pike press the columns
//! are `COLUMNS`, name for name (a test keeps them so).

use crate::columns::{Cell, Column, COLUMNS};
use crate::output::push_fixed;
use handstand::analysis::Analysis;
use handstand::chain_analysis::ChainAnalysis;
use handstand::variation::Variation;
use std::io::{self, Write};

/// Where a column's value comes from.
#[derive(Clone, Copy, Debug)]
enum Source {
    /// A pike column, read off the chain's three-link view (the same quantity).
    Shared(&'static Column),
    /// Joint `0`'s coordinate `1` (0 x, 1 y).
    Joint(usize, usize),
    Theta(usize),
    Omega(usize),
    Alpha(usize),
    /// Inner joint `0`'s angle.
    JointAngle(usize),
    /// The force at joint `0`, axis `1`.
    Force(usize, usize),
    Torque(usize),
    /// Inner joint `0`'s torque as a percentage of its planche-style torque.
    PctPlanche(usize),
}

/// One column of a chain's `timeseries.csv`.
#[derive(Clone, Debug)]
pub struct ChainColumn {
    pub name: String,
    pub unit: &'static str,
    pub meaning: String,
    pub computed: &'static str,
    source: Source,
}

impl ChainColumn {
    /// Its value at frame `k` of `a`, whose three-link view is `view`.
    pub fn value(&self, a: &ChainAnalysis, view: &Analysis, k: usize) -> Cell {
        let f = &a.frames[k];
        Cell::Number(match self.source {
            Source::Shared(c) => return (c.value)(view, k),
            Source::Joint(j, axis) => f.joints[j].coordinate(axis),
            Source::Theta(i) => f.theta_rad[i].to_degrees(),
            Source::Omega(i) => f.omega_rad_s[i],
            Source::Alpha(i) => f.alpha_rad_s2[i],
            Source::JointAngle(q) => f.joint_angles_rad[q].to_degrees(),
            Source::Force(j, axis) => f.loads[j].force_n.coordinate(axis),
            Source::Torque(j) => f.loads[j].torque_nm,
            Source::PctPlanche(q) => f.pct_planche[q],
        })
    }
}

fn capitalized(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map(|first| first.to_uppercase().chain(c).collect())
        .unwrap_or_default()
}

const JOINT: &str = "Joint centre, filtered (Winter's zero-lag Butterworth, `handstand::filter`) and mirrored if the trial faced -x; origin at the wrist.";
const THETA: &str = "Unwrapped atan2 of the link from its chain-proximal to its distal joint, counterclockwise from the right horizontal (docs/CHAIN.md, `handstand::kinematics`).";
const JOINT_ANGLE: &str =
    "q_j = theta_{j-1} + 180 - theta_j (docs/CHAIN.md), first value in [-90, 270).";
const FLEXION_SIDE_ANGLE: &str = "360 - q_j, q_j = theta_{j-1} + 180 - theta_j: measured on the side the joint flexes to (docs/CHAIN.md), first value in [-90, 270).";
const OMEGA: &str = "Central difference of theta over time (`handstand::differentiation`).";
const ALPHA: &str = "Second central difference of theta over time (`handstand::differentiation`).";
const FORCE: &str = "Newton-Euler from the free end inward, F_i = m_i (a_i - g) + F_{i+1} (docs/CHAIN.md, `handstand::inverse_dynamics::newton_euler`).";
const TORQUE: &str = "Newton-Euler from the free end inward, T_i = I_i alpha_i + T_{i+1} + (c_i - P_i) x F_i + (P_{i+1} - c_i) x F_{i+1} (docs/CHAIN.md, `handstand::inverse_dynamics::newton_euler`).";
const PCT_PLANCHE: &str = "100 T_j / T_planche,j, T_planche,j = -g sum_{k >= j} m_k (l_j + ... + l_{k-1} + r_k): the torque that holds the body beyond the joint horizontal (docs/CHAIN.md, `handstand::balance::chain_planche_torque_nm`).";

/// Whether pike column `name` is one of a group the chain writes in full at the group's first
/// column: the joint coordinates, the segment angles, velocities and accelerations, the
/// joint angles, and the joint loads.
fn replaced_by_the_chain(name: &str) -> bool {
    let joint = name
        .strip_suffix("_x_m")
        .or_else(|| name.strip_suffix("_y_m"))
        .is_some_and(|j| Variation::Pike.joint_index(j).is_some());
    let load = name.starts_with("F_") || (name.starts_with("T_") && name.ends_with("_Nm"));
    joint
        || load
        || name == "hip_angle_deg"
        || ["theta", "omega", "alpha"]
            .iter()
            .any(|p| name.starts_with(p))
}

/// The columns of `variation`'s `timeseries.csv`, in order.
pub fn chain_columns(variation: Variation) -> Vec<ChainColumn> {
    let joints = variation.joints();
    let links = variation.link_names();
    let inner = variation.inner_joints();
    let pike = Variation::Pike;
    let column = |name: String, unit, meaning: String, computed, source| ChainColumn {
        name,
        unit,
        meaning,
        computed,
        source,
    };
    let mut out = Vec::new();
    for c in &COLUMNS {
        match c.name {
            "wrist_x_m" => {
                for (j, joint) in joints.iter().enumerate() {
                    for (axis, a) in ["x", "y"].into_iter().enumerate() {
                        out.push(column(
                            format!("{joint}_{a}_m"),
                            "m",
                            format!("{} {a}", capitalized(joint)),
                            JOINT,
                            Source::Joint(j, axis),
                        ));
                    }
                }
            }
            "theta1_deg" => {
                for (i, link) in links.iter().enumerate() {
                    out.push(column(
                        format!("theta{}_deg", i + 1),
                        "deg",
                        format!(
                            "{} angle theta{} ({} to {})",
                            capitalized(&link.replace('_', " ")),
                            i + 1,
                            joints[i],
                            joints[i + 1]
                        ),
                        THETA,
                        Source::Theta(i),
                    ));
                }
            }
            "shoulder_angle_deg" => {
                for (q, joint) in inner.iter().enumerate() {
                    let flexion_side = Variation::measured_on_the_flexion_side(joint);
                    out.push(column(
                        format!("{joint}_angle_deg"),
                        "deg",
                        format!(
                            "{} joint angle (180 with the {} and the {} in line{})",
                            capitalized(joint),
                            links[q].replace('_', " "),
                            links[q + 1].replace('_', " "),
                            if flexion_side {
                                ", smaller as it flexes"
                            } else {
                                ""
                            }
                        ),
                        if flexion_side {
                            FLEXION_SIDE_ANGLE
                        } else {
                            JOINT_ANGLE
                        },
                        Source::JointAngle(q),
                    ));
                }
            }
            "omega1_rad_s" | "alpha1_rad_s2" => {
                let omega = c.name.starts_with("omega");
                for (i, link) in links.iter().enumerate() {
                    out.push(if omega {
                        column(
                            format!("omega{}_rad_s", i + 1),
                            "rad/s",
                            format!("Angular velocity of the {}", link.replace('_', " ")),
                            OMEGA,
                            Source::Omega(i),
                        )
                    } else {
                        column(
                            format!("alpha{}_rad_s2", i + 1),
                            "rad/s²",
                            format!("Angular acceleration of the {}", link.replace('_', " ")),
                            ALPHA,
                            Source::Alpha(i),
                        )
                    });
                }
            }
            "F_wrist_x_N" => {
                for (j, link) in links.iter().enumerate() {
                    let joint = joints[j];
                    let by = match j {
                        0 => "the apparatus".to_string(),
                        _ => format!("the {}", links[j - 1].replace('_', " ")),
                    };
                    let on = link.replace('_', " ");
                    for (axis, (a, way)) in [("x", "Horizontal"), ("y", "Vertical")]
                        .into_iter()
                        .enumerate()
                    {
                        out.push(column(
                            format!("F_{joint}_{a}_N"),
                            "N",
                            format!("{way} force on the {on} by {by} at the {joint}"),
                            FORCE,
                            Source::Force(j, axis),
                        ));
                    }
                    out.push(column(
                        format!("T_{joint}_Nm"),
                        "N m",
                        format!(
                            "{} torque on the {on} (counterclockwise positive)",
                            capitalized(joint)
                        ),
                        TORQUE,
                        Source::Torque(j),
                    ));
                }
            }
            "T_shoulder_pct_planche" => {
                // The shoulder's first, where the pike press has it; then the joints the pike
                // press does not have.
                let order = inner
                    .iter()
                    .enumerate()
                    .filter(|(_, j)| **j == "shoulder")
                    .chain(
                        inner
                            .iter()
                            .enumerate()
                            .filter(|(_, j)| !pike.inner_joints().contains(j)),
                    );
                for (q, joint) in order {
                    out.push(column(
                        format!("T_{joint}_pct_planche"),
                        "%",
                        format!(
                            "{} torque as a share of its planche-style torque (+100: a planche's effort)",
                            capitalized(joint)
                        ),
                        PCT_PLANCHE,
                        Source::PctPlanche(q),
                    ));
                }
            }
            name if replaced_by_the_chain(name) => {}
            _ => out.push(column(
                c.name.to_string(),
                c.unit,
                c.meaning.to_string(),
                c.computed,
                Source::Shared(c),
            )),
        }
    }
    out
}

/// Writes a chain's `timeseries.csv` to `w`: the columns of [`chain_columns`], numbers as
/// `output::write_timeseries` writes them.
pub fn write_chain_timeseries<W: Write>(w: &mut W, a: &ChainAnalysis) -> io::Result<()> {
    let columns = chain_columns(a.variation);
    let view = a.three_link_view();
    let header: Vec<&str> = columns.iter().map(|c| c.name.as_str()).collect();
    w.write_all(header.join(",").as_bytes())?;
    w.write_all(b"\n")?;
    let mut buf = ryu::Buffer::new();
    let mut line = Vec::with_capacity(640);
    for k in 0..a.frames.len() {
        line.clear();
        for (i, c) in columns.iter().enumerate() {
            if i > 0 {
                line.push(b',');
            }
            match c.value(a, &view, k) {
                Cell::Number(v) if v.is_finite() => push_fixed(&mut line, v, &mut buf),
                Cell::Number(_) => {}
                Cell::Text(t) => line.extend_from_slice(t.as_bytes()),
            }
        }
        line.push(b'\n');
        w.write_all(&line)?;
    }
    Ok(())
}

/// The table of docs/OUTPUTS.md for `variation`'s columns that the pike press does not
/// have, or has with another meaning.
pub fn chain_markdown(variation: Variation) -> String {
    let mut out =
        String::from("| column | unit | meaning | how it is computed |\n|---|---|---|---|\n");
    for c in chain_columns(variation) {
        let same = COLUMNS
            .iter()
            .any(|p| p.name == c.name && p.meaning == c.meaning);
        if !same {
            out.push_str(&format!(
                "| `{}` | {} | {} | {} |\n",
                c.name,
                c.unit,
                c.meaning.replace('|', "\\|"),
                c.computed.replace('|', "\\|")
            ));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pike_chain_has_the_pike_columns() {
        let names: Vec<String> = chain_columns(Variation::Pike)
            .into_iter()
            .map(|c| c.name)
            .collect();
        let pike: Vec<&str> = COLUMNS.iter().map(|c| c.name).collect();
        assert_eq!(names, pike);
    }

    #[test]
    fn the_bent_arm_columns_name_the_elbow_beside_the_others() {
        let names: Vec<String> = chain_columns(Variation::BentArm)
            .into_iter()
            .map(|c| c.name)
            .collect();
        let at = |n: &str| {
            names
                .iter()
                .position(|c| c == n)
                .unwrap_or_else(|| panic!("{n}"))
        };
        assert_eq!(names.len(), COLUMNS.len() + 10);
        assert!(at("wrist_y_m") < at("elbow_x_m") && at("elbow_y_m") < at("shoulder_x_m"));
        assert_eq!(at("theta4_deg"), at("theta1_deg") + 3);
        assert!(at("theta4_deg") < at("elbow_angle_deg"));
        assert_eq!(at("shoulder_angle_deg"), at("elbow_angle_deg") + 1);
        assert_eq!(at("T_elbow_Nm"), at("F_elbow_x_N") + 2);
        assert!(at("T_wrist_Nm") < at("F_elbow_x_N") && at("T_elbow_Nm") < at("F_shoulder_x_N"));
        assert_eq!(at("T_elbow_pct_planche"), at("T_shoulder_pct_planche") + 1);
        for n in [
            "omega4_rad_s",
            "alpha4_rad_s2",
            "phase",
            "cm_x_m",
            "balance_theta1_deg",
        ] {
            at(n);
        }
        let md = chain_markdown(Variation::BentArm);
        assert!(md.contains("| `theta2_deg` | deg | Upper arms angle theta2 (elbow to shoulder) |"));
        assert!(md.contains("`T_elbow_Nm`") && !md.contains("`cm_x_m`"));
    }
}
