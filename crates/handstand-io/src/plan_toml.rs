//! Plan files for simulated presses (`handstand simulate --plan`), in TOML. See the
//! commented example `examples/plan.toml`.
//!
//! A plan is checked before anything is simulated, and every error names its key:
//! `total_time_s` and `sample_rate_hz` positive, `pct_ip_to_ghjf` strictly between 0 and
//! 100, `edge_s` positive, the rest times zero or more; each `[[via]]` posture strictly
//! between IP and FP, not at GHJF, and no two postures at one time (via postures may be
//! listed in any order: they are sorted by `time_s`); every angle within its anatomical range
//! (`SHOULDER_RANGE`, `HIP_RANGE`, `WRIST_RANGE`), the hip angle at GHJF the smallest of the
//! plan (`check_ghjf_hip`), and every `cm_x_m` within `MAX_CM_OFFSET_M` of the wrist.

use crate::error::InputError;
use handstand::profiles::Profile;
use handstand::synthesis::{KeyPosture, PressPlan, WristControl};
use serde::Deserialize;
use std::path::Path;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PlanFile {
    total_time_s: f64,
    pct_ip_to_ghjf: f64,
    profile: Option<String>,
    edge_s: Option<f64>,
    wrist: Option<String>,
    rest_before_s: Option<f64>,
    rest_after_s: Option<f64>,
    sample_rate_hz: Option<f64>,
    ip: PostureFile,
    ghjf: PostureFile,
    fp: PostureFile,
    #[serde(default)]
    via: Vec<ViaFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PostureFile {
    shoulder_deg: f64,
    hip_deg: f64,
    wrist_deg: Option<f64>,
    cm_x_m: Option<f64>,
    elbow_deg: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ViaFile {
    time_s: f64,
    shoulder_deg: f64,
    hip_deg: f64,
    wrist_deg: Option<f64>,
    cm_x_m: Option<f64>,
    elbow_deg: Option<f64>,
}

/// Defaults of the optional plan keys.
pub const DEFAULT_EDGE_S: f64 = 0.5;
pub const DEFAULT_REST_S: f64 = 0.5;
pub const DEFAULT_SAMPLE_RATE_HZ: f64 = 100.0;

/// The range a plan angle must lie in, degrees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AngleRange {
    /// The joint, in messages.
    pub joint: &'static str,
    pub min_deg: f64,
    pub max_deg: f64,
    /// Whether `min_deg` and `max_deg` themselves are valid.
    pub ends_included: bool,
}

impl AngleRange {
    /// Why `rad` is not in the range (stated in degrees), or `None` if it is. Not-a-number is
    /// never in it.
    pub fn problem(&self, rad: f64) -> Option<String> {
        let (lo, hi) = (self.min_deg.to_radians(), self.max_deg.to_radians());
        let inside = if self.ends_included {
            lo <= rad && rad <= hi
        } else {
            lo < rad && rad < hi
        };
        let ends = if self.ends_included {
            ""
        } else {
            " (ends excluded)"
        };
        (!inside).then(|| {
            format!(
                "{}° is outside the {}'s range, {}° to {}°{ends}",
                deg(rad),
                self.joint,
                self.min_deg,
                self.max_deg
            )
        })
    }
}

/// `shoulder_deg`, the shoulder angle S (0 with the arms along the trunk, 180 overhead;
/// docs/MODEL.md §2): -60° to 200°. Shoulder flexion reaches 180° and a gymnast's shoulders go
/// about 20° further (the paper's angle plots span 0-200°); extension, the arms behind the
/// trunk, reaches about 60° (AAOS, *Joint Motion: Method of Measuring and Recording*, 1965).
pub const SHOULDER_RANGE: AngleRange = AngleRange {
    joint: "shoulder",
    min_deg: -60.0,
    max_deg: 200.0,
    ends_included: true,
};

/// `hip_deg`, the hip angle H (180 straight, 90 in an L, small when piked): 10° to 210°.
/// Legs folded flat on the trunk still leave about 10° between the trunk and leg lines
/// (soft tissue); hip extension reaches about 30° past straight (AAOS 1965).
pub const HIP_RANGE: AngleRange = AngleRange {
    joint: "hip",
    min_deg: 10.0,
    max_deg: 210.0,
    ends_included: true,
};

/// `elbow_deg`, the elbow angle of a bent-arm press (`--variation bent-arm`; 180 straight,
/// smaller as the elbow flexes; docs/CHAIN.md): 30° to 190°. The elbow flexes to about 150°
/// from straight (an angle of 30°) and extends up to about 10° past it (AAOS 1965; gymnasts'
/// elbows often hyperextend).
pub const ELBOW_RANGE: AngleRange = AngleRange {
    joint: "elbow",
    min_deg: 30.0,
    max_deg: 190.0,
    ends_included: true,
};

/// `wrist_deg` (with `wrist = "given"`) is theta1, the angle of the arms from the right
/// horizontal at the wrist (docs/MODEL.md §2), not a wrist joint angle: strictly between 0° and
/// 180°, the arms rising from the hands to shoulders above them. A balanced press is solved
/// in the same range.
pub const WRIST_RANGE: AngleRange = AngleRange {
    joint: "wrist",
    min_deg: 0.0,
    max_deg: 180.0,
    ends_included: false,
};

/// `cm_x_m`, the planned horizontal CM offset from the wrist, must be less than this in size,
/// m. A hand is about 0.2 m long, and an offset of 0.5 m already asks the wrists for about
/// half a body weight times a metre, far past what they hold: a larger value is a typing
/// error, not a press.
pub const MAX_CM_OFFSET_M: f64 = 0.5;

/// Degrees for messages: rounded to 0.001° so that a value read from a file (and turned into
/// radians) reads as written.
fn deg(rad: f64) -> f64 {
    (rad.to_degrees() * 1000.0).round() / 1000.0
}

/// Checks that the posture GHJF of `plan` is its greatest hip flexion: its hip angle within
/// `HIP_RANGE` and smaller than the hip angle of every other posture (IP, FP and any via
/// posture), as the phase of that name requires. `key_names` name the plan's postures
/// (`ip`, `via[0]`, ...) in its order. The error is about the key `ghjf.hip_deg`.
pub fn check_ghjf_hip(plan: &PressPlan, key_names: &[String]) -> Result<(), String> {
    let hip = plan.keys[plan.ghjf].hip_rad;
    if let Some(p) = HIP_RANGE.problem(hip) {
        return Err(p);
    }
    match plan
        .keys
        .iter()
        .enumerate()
        .find(|&(i, k)| i != plan.ghjf && !(hip < k.hip_rad))
    {
        Some((i, k)) => Err(format!(
            "{}° is not smaller than the hip angle at {} ({}°): GHJF is the press's greatest hip flexion, its smallest hip angle",
            deg(hip),
            key_names.get(i).map_or("another posture", String::as_str),
            deg(k.hip_rad)
        )),
        None => Ok(()),
    }
}

fn key(
    time_s: f64,
    shoulder_deg: f64,
    hip_deg: f64,
    wrist_deg: Option<f64>,
    cm_x_m: Option<f64>,
    elbow_deg: Option<f64>,
) -> KeyPosture {
    KeyPosture {
        time_s,
        shoulder_rad: shoulder_deg.to_radians(),
        hip_rad: hip_deg.to_radians(),
        wrist_rad: wrist_deg.map(f64::to_radians),
        cm_x_m: cm_x_m.unwrap_or(0.0),
        elbow_rad: elbow_deg.map(f64::to_radians),
    }
}

/// Parses a plan from the text of `file` (named in errors).
pub fn parse_plan(file: &Path, text: &str) -> Result<LoadedPlan, InputError> {
    let p: PlanFile = crate::error::from_toml(file, text)?;
    let bad = |k: &str, m: String| InputError::new(file, m).at_key(k);
    let positive = |k: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(bad(k, format!("must be a positive number (got {v})")))
        }
    };
    let total = positive("total_time_s", p.total_time_s)?;
    if !(p.pct_ip_to_ghjf > 0.0 && p.pct_ip_to_ghjf < 100.0) {
        return Err(bad(
            "pct_ip_to_ghjf",
            format!(
                "must lie strictly between 0 and 100 (got {})",
                p.pct_ip_to_ghjf
            ),
        ));
    }
    let profile = match p.profile.as_deref().unwrap_or("constant_velocity") {
        "constant_velocity" => Profile::ConstantVelocity {
            edge_s: p
                .edge_s
                .map_or(Ok(DEFAULT_EDGE_S), |e| positive("edge_s", e))?,
        },
        "minimum_jerk" => {
            if p.edge_s.is_some() {
                return Err(bad(
                    "edge_s",
                    "applies only to profile = \"constant_velocity\"".into(),
                ));
            }
            Profile::MinimumJerk
        }
        other => {
            return Err(bad(
                "profile",
                format!("unknown profile '{other}' (known: constant_velocity, minimum_jerk)"),
            ))
        }
    };
    let wrist = match p.wrist.as_deref().unwrap_or("balance") {
        "balance" => WristControl::Balance,
        "given" => WristControl::Given,
        other => {
            return Err(bad(
                "wrist",
                format!("unknown wrist control '{other}' (known: balance, given)"),
            ))
        }
    };
    let ghjf_time = total * p.pct_ip_to_ghjf / 100.0;
    let mut keys = vec![
        key(
            0.0,
            p.ip.shoulder_deg,
            p.ip.hip_deg,
            p.ip.wrist_deg,
            p.ip.cm_x_m,
            p.ip.elbow_deg,
        ),
        key(
            ghjf_time,
            p.ghjf.shoulder_deg,
            p.ghjf.hip_deg,
            p.ghjf.wrist_deg,
            p.ghjf.cm_x_m,
            p.ghjf.elbow_deg,
        ),
        key(
            total,
            p.fp.shoulder_deg,
            p.fp.hip_deg,
            p.fp.wrist_deg,
            p.fp.cm_x_m,
            p.fp.elbow_deg,
        ),
    ];
    let mut names = vec!["ip".to_string(), "ghjf".to_string(), "fp".to_string()];
    for (i, v) in p.via.iter().enumerate() {
        let name = format!("via[{i}]");
        if !(v.time_s > 0.0 && v.time_s < total) || (v.time_s - ghjf_time).abs() < 1e-9 {
            return Err(bad(&format!("{name}.time_s"), format!("must lie strictly between IP (0 s) and FP ({total} s), and not at GHJF ({ghjf_time} s) (got {})", v.time_s)));
        }
        keys.push(key(
            v.time_s,
            v.shoulder_deg,
            v.hip_deg,
            v.wrist_deg,
            v.cm_x_m,
            v.elbow_deg,
        ));
        names.push(name);
    }
    let mut order: Vec<usize> = (0..keys.len()).collect();
    order.sort_by(|&a, &b| keys[a].time_s.total_cmp(&keys[b].time_s));
    if let Some(w) = order
        .windows(2)
        .find(|w| keys[w[0]].time_s == keys[w[1]].time_s)
    {
        return Err(bad(
            &format!("{}.time_s", names[w[1]]),
            format!("two postures at the same time {} s", keys[w[1]].time_s),
        ));
    }
    for &i in &order {
        let (k, name) = (&keys[i], &names[i]);
        for (field, range, v) in [
            ("shoulder_deg", SHOULDER_RANGE, k.shoulder_rad),
            ("hip_deg", HIP_RANGE, k.hip_rad),
        ] {
            if let Some(problem) = range.problem(v) {
                return Err(bad(&format!("{name}.{field}"), problem));
            }
        }
        if let Some(problem) = k.elbow_rad.and_then(|e| ELBOW_RANGE.problem(e)) {
            return Err(bad(&format!("{name}.elbow_deg"), problem));
        }
        if wrist == WristControl::Given && k.wrist_rad.is_none() {
            return Err(bad(
                &format!("{name}.wrist_deg"),
                "is required when wrist = \"given\"".into(),
            ));
        }
        if wrist == WristControl::Balance && k.wrist_rad.is_some() {
            return Err(bad(
                &format!("{name}.wrist_deg"),
                "is only used with wrist = \"given\"; with wrist = \"balance\" it is solved".into(),
            ));
        }
        if let Some(problem) = k.wrist_rad.and_then(|w| WRIST_RANGE.problem(w)) {
            return Err(bad(&format!("{name}.wrist_deg"), problem));
        }
        if !(k.cm_x_m.abs() < MAX_CM_OFFSET_M) {
            return Err(bad(
                &format!("{name}.cm_x_m"),
                format!(
                    "must be an offset of less than {MAX_CM_OFFSET_M} m from the wrist (got {} m)",
                    k.cm_x_m
                ),
            ));
        }
    }
    let ghjf = order.iter().position(|&i| i == 1).unwrap_or(1);
    let rest = |k: &str, v: Option<f64>| match v {
        None => Ok(DEFAULT_REST_S),
        Some(x) if x.is_finite() && x >= 0.0 => Ok(x),
        Some(x) => Err(bad(k, format!("must be zero or more seconds (got {x})"))),
    };
    let plan = PressPlan {
        keys: order.iter().map(|&i| keys[i]).collect(),
        ghjf,
        profile,
        wrist,
        rest_before_s: rest("rest_before_s", p.rest_before_s)?,
        rest_after_s: rest("rest_after_s", p.rest_after_s)?,
        sample_rate_hz: p.sample_rate_hz.map_or(Ok(DEFAULT_SAMPLE_RATE_HZ), |r| {
            positive("sample_rate_hz", r)
        })?,
    };
    let key_names: Vec<String> = order.iter().map(|&i| names[i].clone()).collect();
    check_ghjf_hip(&plan, &key_names).map_err(|m| bad("ghjf.hip_deg", m))?;
    Ok(LoadedPlan { plan, key_names })
}

/// A plan as read, with the file's name for each key posture (`ip`, `via[0]`, `ghjf`, ...),
/// in the plan's time order, for errors about a posture.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedPlan {
    pub plan: PressPlan,
    pub key_names: Vec<String>,
}

pub fn read_plan(file: &Path) -> Result<LoadedPlan, InputError> {
    let text = std::fs::read_to_string(file)
        .map_err(|e| InputError::new(file, format!("cannot read the file: {e}")))?;
    parse_plan(file, &text)
}

#[cfg(test)]
mod tests {
    use super::*;

    const BASE: &str = "total_time_s = 6\npct_ip_to_ghjf = 37\n[ip]\nshoulder_deg = 10\nhip_deg = 90\n[ghjf]\nshoulder_deg = 140\nhip_deg = 35\n[fp]\nshoulder_deg = 180\nhip_deg = 180\n";

    fn parse(t: &str) -> Result<PressPlan, InputError> {
        parse_plan(Path::new("p.toml"), t).map(|l| l.plan)
    }

    #[test]
    fn reads_a_plan_with_via_postures_in_time_order() {
        let p = parse(&format!("{BASE}[[via]]\ntime_s = 4\nshoulder_deg = 150\nhip_deg = 80\n[[via]]\ntime_s = 1\nshoulder_deg = 50\nhip_deg = 60\ncm_x_m = -0.02\n")).unwrap();
        let times: Vec<f64> = p.keys.iter().map(|k| k.time_s).collect();
        assert_eq!(times, vec![0.0, 1.0, 6.0 * 37.0 / 100.0, 4.0, 6.0]);
        assert_eq!(p.ghjf, 2);
        assert_eq!(p.keys[1].cm_x_m, -0.02);
        assert_eq!(p.profile, Profile::ConstantVelocity { edge_s: 0.5 });
    }

    #[test]
    fn bad_plans_name_the_key() {
        let e = parse(&BASE.replace("pct_ip_to_ghjf = 37", "pct_ip_to_ghjf = 120")).unwrap_err();
        assert_eq!(e.key.as_deref(), Some("pct_ip_to_ghjf"));
        let e = parse(&format!(
            "{BASE}[[via]]\ntime_s = 7\nshoulder_deg = 1\nhip_deg = 1\n"
        ))
        .unwrap_err();
        assert_eq!(e.key.as_deref(), Some("via[0].time_s"));
        let e = parse(&format!("{BASE}speed = 3\n")).unwrap_err();
        assert!(e.to_string().contains("speed"), "{e}");
        let e = parse(&BASE.replace("[ip]\n", "wrist = \"given\"\n[ip]\n")).unwrap_err();
        assert_eq!(e.key.as_deref(), Some("ip.wrist_deg"));
        let e = parse(&BASE.replace("total_time_s = 6", "total_time_s = 0")).unwrap_err();
        assert_eq!(e.key.as_deref(), Some("total_time_s"));
        let e = parse(&BASE.replace(
            "pct_ip_to_ghjf = 37",
            "pct_ip_to_ghjf = 37\nprofile = \"bang_bang\"",
        ))
        .unwrap_err();
        assert_eq!(e.key.as_deref(), Some("profile"));
    }

    fn message(t: &str) -> String {
        parse(t).unwrap_err().to_string()
    }

    #[test]
    fn angles_outside_their_anatomical_range_are_refused() {
        assert_eq!(
            message(&BASE.replace("hip_deg = 35", "hip_deg = 400")),
            "p.toml: key 'ghjf.hip_deg': 400° is outside the hip's range, 10° to 210°"
        );
        assert_eq!(
            message(&BASE.replace("shoulder_deg = 10", "shoulder_deg = -90")),
            "p.toml: key 'ip.shoulder_deg': -90° is outside the shoulder's range, -60° to 200°"
        );
        assert_eq!(
            message(&BASE.replace("hip_deg = 35", "hip_deg = 5")),
            "p.toml: key 'ghjf.hip_deg': 5° is outside the hip's range, 10° to 210°"
        );
        assert_eq!(
            message(&BASE.replace("shoulder_deg = 180", "shoulder_deg = 200.5")),
            "p.toml: key 'fp.shoulder_deg': 200.5° is outside the shoulder's range, -60° to 200°"
        );
        assert_eq!(
            message(&BASE.replace("hip_deg = 90", "hip_deg = nan")),
            "p.toml: key 'ip.hip_deg': NaN° is outside the hip's range, 10° to 210°"
        );
        // The ends are in range.
        let p = parse(
            &BASE
                .replace("shoulder_deg = 10", "shoulder_deg = -60")
                .replace(
                    "shoulder_deg = 180\nhip_deg = 180",
                    "shoulder_deg = 200\nhip_deg = 210",
                )
                .replace("hip_deg = 35", "hip_deg = 10"),
        )
        .unwrap();
        assert_eq!(p.keys[0].shoulder_rad, (-60f64).to_radians());
        assert_eq!(p.keys[2].hip_rad, 210f64.to_radians());
    }

    #[test]
    fn a_given_wrist_angle_keeps_the_arms_above_the_hands() {
        let given = |ghjf_wrist: &str| {
            BASE.replace("[ip]\n", "wrist = \"given\"\n[ip]\nwrist_deg = 95\n")
                .replace("[ghjf]\n", &format!("[ghjf]\nwrist_deg = {ghjf_wrist}\n"))
                .replace("[fp]\n", "[fp]\nwrist_deg = 90\n")
        };
        assert_eq!(
            parse(&given("60")).unwrap().keys[1].wrist_rad,
            Some(60f64.to_radians())
        );
        assert_eq!(
            message(&given("180")),
            "p.toml: key 'ghjf.wrist_deg': 180° is outside the wrist's range, 0° to 180° (ends excluded)"
        );
        assert_eq!(
            message(&given("-20")),
            "p.toml: key 'ghjf.wrist_deg': -20° is outside the wrist's range, 0° to 180° (ends excluded)"
        );
    }

    #[test]
    fn ghjf_must_be_the_greatest_hip_flexion() {
        assert_eq!(
            message(&BASE.replace("hip_deg = 35", "hip_deg = 95")),
            "p.toml: key 'ghjf.hip_deg': 95° is not smaller than the hip angle at ip (90°): GHJF is the press's greatest hip flexion, its smallest hip angle"
        );
        assert_eq!(
            message(&format!(
                "{BASE}[[via]]\ntime_s = 3\nshoulder_deg = 150\nhip_deg = 30\n"
            )),
            "p.toml: key 'ghjf.hip_deg': 35° is not smaller than the hip angle at via[0] (30°): GHJF is the press's greatest hip flexion, its smallest hip angle"
        );
        // Equal is not smaller either.
        let e = parse(&BASE.replace("hip_deg = 35", "hip_deg = 90")).unwrap_err();
        assert_eq!(e.key.as_deref(), Some("ghjf.hip_deg"));
        // On a plan made in code, with a reduction as `simulate --hip-reduction` makes it.
        let plan = PressPlan::three_postures(
            (0.2, 90f64.to_radians()),
            (2.4, 35f64.to_radians()),
            (3.1, 180f64.to_radians()),
            6.0,
            0.37,
        );
        let names = ["ip", "ghjf", "fp"].map(String::from);
        assert_eq!(check_ghjf_hip(&plan, &names), Ok(()));
        assert_eq!(
            check_ghjf_hip(&plan.with_ghjf_hip_reduced(30f64.to_radians()), &names),
            Err("5° is outside the hip's range, 10° to 210°".into())
        );
        assert_eq!(
            check_ghjf_hip(&plan.with_ghjf_hip_reduced((-60f64).to_radians()), &names),
            Err("95° is not smaller than the hip angle at ip (90°): GHJF is the press's greatest hip flexion, its smallest hip angle".into())
        );
        assert_eq!(
            check_ghjf_hip(&plan.with_ghjf_hip_reduced((-50f64).to_radians()), &names),
            Ok(())
        );
    }

    #[test]
    fn cm_offsets_times_and_rates_are_checked() {
        let via = |line: &str| {
            format!("{BASE}[[via]]\ntime_s = 1\nshoulder_deg = 50\nhip_deg = 60\n{line}\n")
        };
        assert_eq!(
            message(&via("cm_x_m = 0.5")),
            "p.toml: key 'via[0].cm_x_m': must be an offset of less than 0.5 m from the wrist (got 0.5 m)"
        );
        assert_eq!(
            message(&via("cm_x_m = nan")),
            "p.toml: key 'via[0].cm_x_m': must be an offset of less than 0.5 m from the wrist (got NaN m)"
        );
        assert_eq!(parse(&via("cm_x_m = -0.49")).unwrap().keys[1].cm_x_m, -0.49);
        assert_eq!(
            message(&format!("{BASE}[[via]]\ntime_s = 0\nshoulder_deg = 50\nhip_deg = 60\n")),
            "p.toml: key 'via[0].time_s': must lie strictly between IP (0 s) and FP (6 s), and not at GHJF (2.22 s) (got 0)"
        );
        assert_eq!(
            message(&format!("{BASE}[[via]]\ntime_s = 1\nshoulder_deg = 50\nhip_deg = 60\n[[via]]\ntime_s = 1\nshoulder_deg = 55\nhip_deg = 61\n")),
            "p.toml: key 'via[1].time_s': two postures at the same time 1 s"
        );
        for (from, to, expected) in [
            (
                "total_time_s = 6",
                "total_time_s = -6",
                "p.toml: key 'total_time_s': must be a positive number (got -6)",
            ),
            (
                "pct_ip_to_ghjf = 37",
                "pct_ip_to_ghjf = nan",
                "p.toml: key 'pct_ip_to_ghjf': must lie strictly between 0 and 100 (got NaN)",
            ),
            (
                "pct_ip_to_ghjf = 37",
                "pct_ip_to_ghjf = 37\nsample_rate_hz = 0",
                "p.toml: key 'sample_rate_hz': must be a positive number (got 0)",
            ),
            (
                "pct_ip_to_ghjf = 37",
                "pct_ip_to_ghjf = 37\nedge_s = 0",
                "p.toml: key 'edge_s': must be a positive number (got 0)",
            ),
            (
                "pct_ip_to_ghjf = 37",
                "pct_ip_to_ghjf = 37\nrest_after_s = -0.1",
                "p.toml: key 'rest_after_s': must be zero or more seconds (got -0.1)",
            ),
        ] {
            assert_eq!(message(&BASE.replace(from, to)), expected);
        }
        let p = parse(&BASE.replace(
            "pct_ip_to_ghjf = 37",
            "pct_ip_to_ghjf = 37\nrest_before_s = 0",
        ))
        .unwrap();
        assert_eq!(p.rest_before_s, 0.0);
    }

    #[test]
    fn toml_type_errors_name_the_key_path() {
        assert_eq!(
            message(&format!("{BASE}[[via]]\ntime_s = 1\nshoulder_deg = 50\nhip_deg = 60\n[[via]]\ntime_s = \"4\"\nshoulder_deg = 150\nhip_deg = 80\n")),
            "p.toml:17: key 'via[1].time_s': expected a number, found the string \"4\""
        );
        assert_eq!(
            message(&BASE.replace("hip_deg = 35", "hip_deg = \"35\"")),
            "p.toml:8: key 'ghjf.hip_deg': expected a number, found the string \"35\""
        );
        assert_eq!(
            message(&BASE.replace("hip_deg = 35\n", "")),
            "p.toml:6: key 'ghjf.hip_deg': is required but missing"
        );
        assert_eq!(
            message(&format!(
                "{BASE}[via]\ntime_s = 1\nshoulder_deg = 50\nhip_deg = 60\n"
            )),
            "p.toml:12: key 'via': expected an array of tables ([[...]] headers), found a table"
        );
        assert_eq!(
            message(&format!("{BASE}[[via]]\ntime_s = 1\nshoulder_deg = 50\nhip_deg = 60\nknee_deg = 3\n")),
            "p.toml:16: key 'via[0].knee_deg': unknown key (the keys here are time_s, shoulder_deg, hip_deg, wrist_deg, cm_x_m, elbow_deg)"
        );
    }
}
