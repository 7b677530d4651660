//! The five SYNTHETIC example presses of `examples/`, built into the binary so that
//! `handstand study` runs from any folder.

pub struct EmbeddedPress {
    pub id: &'static str,
    pub trial_csv: &'static str,
    pub subject_toml: &'static str,
}

macro_rules! press {
    ($id:literal) => {
        EmbeddedPress {
            id: $id,
            trial_csv: include_str!(concat!("../../../examples/", $id, ".csv")),
            subject_toml: include_str!(concat!("../../../examples/", $id, ".toml")),
        }
    };
}

pub const PRESSES: [EmbeddedPress; 5] = [
    press!("subject1"),
    press!("subject2"),
    press!("subject3"),
    press!("subject4"),
    press!("subject5"),
];
