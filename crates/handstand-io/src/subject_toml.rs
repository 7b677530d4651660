//! Subject files: body mass, segment table and per-link overrides, in TOML.
//!
//! ```toml
//! name = "Subject 1"          # optional label
//! mass_kg = 68.0              # required
//! table = "dempster"          # optional: dempster (default), de_leva_male, de_leva_female
//! apparatus = "floor"         # optional: parallel-bars (default, the paper's) or floor
//! [trunk]                     # optional, as are [arms] and [legs]; every key optional
//! length_m = 0.52
//! mass_kg = 39.0
//! inertia_kgm2 = 1.4          # about the link's own CM
//! com_from_shoulder_m = 0.18  # com_from_wrist_m for [arms], com_from_hip_m for [legs]
//! ```

use crate::error::InputError;
use handstand::apparatus::Apparatus;
use handstand::plausibility::{
    body_mass_plausible, KG_PER_POUND, PLAUSIBLE_BODY_MASS_KG, PLAUSIBLE_STATURE_M,
};
use handstand::segments::{table_by_name, LinkOverrides, Subject, TABLE_NAMES};
use serde::Deserialize;
use std::path::Path;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SubjectFile {
    name: Option<String>,
    mass_kg: f64,
    stature_m: Option<f64>,
    table: Option<String>,
    apparatus: Option<String>,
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
    /// The file it came from, for errors the analysis finds later.
    pub file: std::path::PathBuf,
    pub name: Option<String>,
    pub subject: Subject,
    /// What the subject's presses are on, if the file says (a trial may say otherwise).
    pub apparatus: Option<Apparatus>,
    /// The subject's stature, m, if the file gives it: the trial's link lengths are checked
    /// against it (the lengths still come from the trial).
    pub stature_m: Option<f64>,
    /// What looks wrong but may be right (a body mass outside the plausible range), each
    /// naming the file and the key.
    pub warnings: Vec<String>,
}

/// The warning for a body mass outside `PLAUSIBLE_BODY_MASS_KG`, naming the key and, where
/// the number read as pounds or grams would be plausible, that unit.
fn body_mass_warning(file: &Path, mass_kg: f64) -> Option<String> {
    if body_mass_plausible(mass_kg) {
        return None;
    }
    let (lo, hi) = PLAUSIBLE_BODY_MASS_KG;
    let as_pounds = mass_kg * KG_PER_POUND;
    let as_grams = mass_kg / 1000.0;
    let unit = if body_mass_plausible(as_pounds) {
        format!(" If it is in pounds, give mass_kg = {as_pounds:.1}.")
    } else if body_mass_plausible(as_grams) {
        format!(" If it is in grams, give mass_kg = {as_grams:.1}.")
    } else {
        String::new()
    };
    Some(format!(
        "{}: key 'mass_kg': {mass_kg} kg is outside {lo}-{hi} kg, the body masses of people who press to a handstand; the torques scale with it.{unit}",
        file.display()
    ))
}

/// Parses a subject from the text of `file` (named in errors), and checks it
/// (`Subject::check`): the body mass and every link value given positive and finite, a CM
/// distance strictly inside its link where `length_m` is given too (else the model checks it
/// against the length measured from the trial), and the link masses given no more than the
/// body mass in total. Every error names the key.
pub fn parse_subject(file: &Path, text: &str) -> Result<LoadedSubject, InputError> {
    let parsed: SubjectFile = crate::error::from_toml(file, text)?;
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
    let subject = Subject {
        mass_kg: parsed.mass_kg,
        table,
        overrides: [
            parsed.arms.unwrap_or_default().overrides(),
            parsed.trunk.unwrap_or_default().overrides(),
            parsed.legs.unwrap_or_default().overrides(),
        ],
    };
    subject
        .check()
        .map_err(|e| InputError::new(file, e.problem()).at_key(e.key()))?;
    let apparatus = parsed
        .apparatus
        .as_deref()
        .map(|name| crate::apparatus::parse(file, name).map_err(|e| e.at_key("apparatus")))
        .transpose()?;
    if let Some(h) = parsed.stature_m {
        let (lo, hi) = PLAUSIBLE_STATURE_M;
        if !(lo..=hi).contains(&h) {
            return Err(InputError::new(
                file,
                format!("{h} m is no stature: give metres, {lo} to {hi} (e.g. stature_m = 1.70)"),
            )
            .at_key("stature_m"));
        }
    }
    Ok(LoadedSubject {
        file: file.to_path_buf(),
        name: parsed.name,
        stature_m: parsed.stature_m,
        warnings: body_mass_warning(file, subject.mass_kg)
            .into_iter()
            .collect(),
        subject,
        apparatus,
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
    fn a_stature_in_centimetres_is_an_error_naming_the_key() {
        assert_eq!(
            parse("mass_kg = 68\nstature_m = 1.7").unwrap().stature_m,
            Some(1.7)
        );
        let e = parse("mass_kg = 68\nstature_m = 170").unwrap_err();
        assert_eq!(
            e.to_string(),
            "s.toml: key 'stature_m': 170 m is no stature: give metres, 0.8 to 2.5 (e.g. stature_m = 1.70)"
        );
    }

    #[test]
    fn an_implausible_body_mass_is_a_warning_naming_the_key_and_the_likely_unit() {
        assert!(parse("mass_kg = 68").unwrap().warnings.is_empty());
        assert_eq!(
            parse("mass_kg = 158").unwrap().warnings,
            ["s.toml: key 'mass_kg': 158 kg is outside 20-150 kg, the body masses of people who press to a handstand; the torques scale with it. If it is in pounds, give mass_kg = 71.7."]
        );
        let grams = parse("mass_kg = 65000").unwrap().warnings;
        assert!(
            grams[0].ends_with("If it is in grams, give mass_kg = 65.0."),
            "{grams:?}"
        );
        let small = parse("mass_kg = 12").unwrap().warnings;
        assert!(
            small[0].ends_with("the torques scale with it."),
            "{small:?}"
        );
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
    fn the_apparatus_is_read_and_an_unknown_one_named_with_the_allowed() {
        assert_eq!(parse("mass_kg = 70").unwrap().apparatus, None);
        assert_eq!(
            parse("mass_kg = 70\napparatus = \"floor\"")
                .unwrap()
                .apparatus,
            Some(Apparatus::Floor)
        );
        assert_eq!(
            message("mass_kg = 70\napparatus = \"rings\""),
            "s.toml: key 'apparatus': unknown apparatus 'rings' (known: parallel-bars, floor)"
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

    fn message(t: &str) -> String {
        parse(t).unwrap_err().to_string()
    }

    #[test]
    fn toml_type_errors_name_the_key_the_line_and_the_types() {
        assert_eq!(
            message("mass_kg = \"68\""),
            "s.toml:1: key 'mass_kg': expected a number, found the string \"68\""
        );
        assert_eq!(
            message("mass_kg = 70\n[legs]\ninertia_kgm2 = true\n"),
            "s.toml:3: key 'legs.inertia_kgm2': expected a number, found true"
        );
        assert_eq!(
            message("mass_kg = 70\ntable = 2"),
            "s.toml:2: key 'table': expected a string (in quotes), found the number 2"
        );
        assert_eq!(
            message("mass_kg = 70\narms = 0.6"),
            "s.toml:2: key 'arms': expected a table, found the number 0.6"
        );
        assert_eq!(
            message("mass_kg = 70\n\n[trunk]\nlength_m = [0.5]"),
            "s.toml:4: key 'trunk.length_m': expected a number, found an array"
        );
        assert_eq!(
            message("mass_kg = 1979-05-27"),
            "s.toml:1: key 'mass_kg': expected a number, found the date or time 1979-05-27"
        );
        assert_eq!(
            message("table = \"dempster\""),
            "s.toml: key 'mass_kg': is required but missing"
        );
        assert_eq!(
            message("mass_kg = 70\n[trunk]\nlenght_m = 0.5\n"),
            "s.toml:3: key 'trunk.lenght_m': unknown key (the keys here are length_m, mass_kg, inertia_kgm2, com_from_shoulder_m)"
        );
        // A syntax error has a line and no key.
        assert_eq!(
            message("mass_kg = = 60"),
            "s.toml:1: invalid string, expected `\"`, `'`"
        );
    }

    #[test]
    fn a_cm_outside_a_given_link_length_is_refused_at_once() {
        assert_eq!(
            message("mass_kg = 70\n[legs]\nlength_m = 0.92\ncom_from_hip_m = 2.0\n"),
            "s.toml: key 'legs.com_from_hip_m': 2 m lies outside the 0.92 m legs link: its CM must lie between the hip (0 m) and the ankle (0.92 m)"
        );
        assert_eq!(
            message("mass_kg = 70\n[trunk]\nlength_m = 0.5\ncom_from_shoulder_m = 0\n"),
            "s.toml: key 'trunk.com_from_shoulder_m': 0 m lies outside the 0.5 m trunk link: its CM must lie between the shoulder (0 m) and the hip (0.5 m)"
        );
        // Without length_m the trial's length decides, when the model is built.
        let s = parse("mass_kg = 70\n[legs]\ncom_from_hip_m = 2.0\n").unwrap();
        assert_eq!(s.subject.overrides[2].com_m, Some(2.0));
    }

    #[test]
    fn inertia_and_masses_must_be_possible() {
        assert_eq!(
            message("mass_kg = 70\n[arms]\ninertia_kgm2 = 0\n"),
            "s.toml: key 'arms.inertia_kgm2': must be a positive number (got 0)"
        );
        assert_eq!(
            message("mass_kg = 70\n[legs]\nmass_kg = nan\n"),
            "s.toml: key 'legs.mass_kg': must be a positive number (got NaN)"
        );
        assert_eq!(
            message("mass_kg = 60\n[arms]\nmass_kg = 10\n[trunk]\nmass_kg = 51\n"),
            "s.toml: key 'trunk.mass_kg': the link masses given add up to 61 kg, more than the body mass (mass_kg = 60 kg)"
        );
        // Tiny, but positive: accepted as given.
        let s = parse("mass_kg = 70\n[arms]\ninertia_kgm2 = 0.001\n").unwrap();
        assert_eq!(s.subject.overrides[0].inertia_kgm2, Some(0.001));
    }
}
