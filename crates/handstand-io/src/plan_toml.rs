//! Plan files for simulated presses (`handstand simulate --plan`), in TOML. See the
//! commented example `examples/plan.toml`.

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
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ViaFile {
    time_s: f64,
    shoulder_deg: f64,
    hip_deg: f64,
    wrist_deg: Option<f64>,
    cm_x_m: Option<f64>,
}

/// Defaults of the optional plan keys.
pub const DEFAULT_EDGE_S: f64 = 0.5;
pub const DEFAULT_REST_S: f64 = 0.5;
pub const DEFAULT_SAMPLE_RATE_HZ: f64 = 100.0;

fn key(
    time_s: f64,
    shoulder_deg: f64,
    hip_deg: f64,
    wrist_deg: Option<f64>,
    cm_x_m: Option<f64>,
) -> KeyPosture {
    KeyPosture {
        time_s,
        shoulder_rad: shoulder_deg.to_radians(),
        hip_rad: hip_deg.to_radians(),
        wrist_rad: wrist_deg.map(f64::to_radians),
        cm_x_m: cm_x_m.unwrap_or(0.0),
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
        ),
        key(
            ghjf_time,
            p.ghjf.shoulder_deg,
            p.ghjf.hip_deg,
            p.ghjf.wrist_deg,
            p.ghjf.cm_x_m,
        ),
        key(
            total,
            p.fp.shoulder_deg,
            p.fp.hip_deg,
            p.fp.wrist_deg,
            p.fp.cm_x_m,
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
    for (k, name) in keys.iter().zip(&names) {
        for (field, v) in [
            ("shoulder_deg", k.shoulder_rad),
            ("hip_deg", k.hip_rad),
            ("cm_x_m", k.cm_x_m),
        ] {
            if !v.is_finite() {
                return Err(bad(
                    &format!("{name}.{field}"),
                    "must be a finite number".into(),
                ));
            }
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
    Ok(LoadedPlan {
        plan,
        key_names: order.iter().map(|&i| names[i].clone()).collect(),
    })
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
}
