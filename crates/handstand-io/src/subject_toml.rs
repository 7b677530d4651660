//! Subject files: body mass, segment table and per-link overrides, in TOML.
//!
//! ```toml
//! name = "Subject 1"          # optional label
//! mass_kg = 68.0              # required
//! table = "dempster"          # optional: dempster (default), de_leva_male, de_leva_female
//! [trunk]                     # optional, as are [arms] and [legs]; every key optional
//! length_m = 0.52
//! mass_kg = 39.0
//! inertia_kgm2 = 1.4          # about the link's own CM
//! com_from_shoulder_m = 0.18  # com_from_wrist_m for [arms], com_from_hip_m for [legs]
//! ```

use crate::error::InputError;
use handstand::segments::{table_by_name, LinkOverrides, Subject, TABLE_NAMES};
use serde::Deserialize;
use std::path::Path;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SubjectFile {
    name: Option<String>,
    mass_kg: f64,
    table: Option<String>,
    arms: Option<ArmsFile>,
    trunk: Option<TrunkFile>,
    legs: Option<LegsFile>,
}

macro_rules! link_file {
    ($name:ident, $com:ident) => {
        #[derive(Deserialize, Default)]
        #[serde(deny_unknown_fields)]
        struct $name {
            length_m: Option<f64>,
            mass_kg: Option<f64>,
            inertia_kgm2: Option<f64>,
            $com: Option<f64>,
        }

        impl $name {
            fn overrides(&self) -> LinkOverrides {
                LinkOverrides {
                    length_m: self.length_m,
                    mass_kg: self.mass_kg,
                    com_m: self.$com,
                    inertia_kgm2: self.inertia_kgm2,
                }
            }
        }
    };
}

link_file!(ArmsFile, com_from_wrist_m);
link_file!(TrunkFile, com_from_shoulder_m);
link_file!(LegsFile, com_from_hip_m);

/// A subject as read, with its optional label.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedSubject {
    pub name: Option<String>,
    pub subject: Subject,
}

/// Parses a subject from the text of `file` (named in errors).
pub fn parse_subject(file: &Path, text: &str) -> Result<LoadedSubject, InputError> {
    let parsed: SubjectFile = crate::error::from_toml(file, text)?;
    let positive = |key: &str, v: Option<f64>| -> Result<(), InputError> {
        match v {
            Some(x) if !(x.is_finite() && x > 0.0) => Err(InputError::new(
                file,
                format!("must be a positive number (got {x})"),
            )
            .at_key(key)),
            _ => Ok(()),
        }
    };
    positive("mass_kg", Some(parsed.mass_kg))?;
    let table_name = parsed.table.as_deref().unwrap_or("dempster");
    let table = table_by_name(table_name).ok_or_else(|| {
        InputError::new(
            file,
            format!(
                "unknown segment table '{table_name}' (known: {})",
                TABLE_NAMES.join(", ")
            ),
        )
        .at_key("table")
    })?;
    let overrides = [
        parsed.arms.unwrap_or_default().overrides(),
        parsed.trunk.unwrap_or_default().overrides(),
        parsed.legs.unwrap_or_default().overrides(),
    ];
    for ((link, joint), o) in [("arms", "wrist"), ("trunk", "shoulder"), ("legs", "hip")]
        .iter()
        .zip(&overrides)
    {
        positive(&format!("{link}.length_m"), o.length_m)?;
        positive(&format!("{link}.mass_kg"), o.mass_kg)?;
        positive(&format!("{link}.inertia_kgm2"), o.inertia_kgm2)?;
        if let Some(c) = o.com_m.filter(|c| !c.is_finite() || *c < 0.0) {
            return Err(InputError::new(
                file,
                format!("must be a distance of zero or more (got {c})"),
            )
            .at_key(format!("{link}.com_from_{joint}_m")));
        }
    }
    Ok(LoadedSubject {
        name: parsed.name,
        subject: Subject {
            mass_kg: parsed.mass_kg,
            table,
            overrides,
        },
    })
}

pub fn read_subject(file: &Path) -> Result<LoadedSubject, InputError> {
    let text = std::fs::read_to_string(file)
        .map_err(|e| InputError::new(file, format!("cannot read the file: {e}")))?;
    parse_subject(file, &text)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(t: &str) -> Result<LoadedSubject, InputError> {
        parse_subject(Path::new("s.toml"), t)
    }

    #[test]
    fn reads_mass_table_and_overrides() {
        let s = parse("mass_kg = 61.5\ntable = \"de_leva_female\"\n[legs]\ncom_from_hip_m = 0.4\n")
            .unwrap();
        assert_eq!(s.subject.mass_kg, 61.5);
        assert_eq!(s.subject.table.name, "de_leva_female");
        assert_eq!(s.subject.overrides[2].com_m, Some(0.4));
        assert_eq!(
            parse("mass_kg = 70").unwrap().subject.table.name,
            "dempster"
        );
    }

    #[test]
    fn bad_subjects_name_the_key() {
        let e = parse("mass_kg = 70\n[trunk]\nlenght_m = 0.5\n").unwrap_err();
        assert!(
            e.to_string().contains("lenght_m") && e.line == Some(3),
            "{e}"
        );
        let e = parse("mass_kg = -3").unwrap_err();
        assert_eq!(
            e.to_string(),
            "s.toml: key 'mass_kg': must be a positive number (got -3)"
        );
        let e = parse("mass_kg = 70\ntable = \"plagenhoef1971\"").unwrap_err();
        assert!(
            e.to_string().contains("key 'table'") && e.to_string().contains("de_leva_male"),
            "{e}"
        );
        assert!(parse("mass_kg = 70\n[arms]\nlength_m = 0")
            .unwrap_err()
            .to_string()
            .contains("arms.length_m"));
        assert!(parse("mass_kg = [").unwrap_err().line.is_some());
        assert!(parse("table = \"dempster\"")
            .unwrap_err()
            .to_string()
            .contains("mass_kg"));
        let e = parse("mass_kg = 70\n[legs]\ncom_from_hip_m = -1").unwrap_err();
        assert!(e.to_string().contains("legs.com_from_hip_m"), "{e}");
    }
}
