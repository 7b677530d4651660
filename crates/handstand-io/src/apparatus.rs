//! What a press is on (`handstand::apparatus`), as the files declare it: `apparatus = "floor"`
//! in the subject's TOML, or `# apparatus: floor` among a trial file's leading comment lines,
//! the trial's word over the subject's, the paper's parallel bars when neither says.

use crate::error::InputError;
use crate::subject_toml::LoadedSubject;
use handstand::apparatus::{Apparatus, APPARATUS_NAMES};
use std::io::Read;
use std::path::Path;

/// An apparatus by its name in `file`, or an error listing the names.
pub fn parse(file: &Path, name: &str) -> Result<Apparatus, InputError> {
    Apparatus::from_name(name).ok_or_else(|| {
        InputError::new(
            file,
            format!(
                "unknown apparatus '{name}' (known: {})",
                APPARATUS_NAMES.join(", ")
            ),
        )
    })
}

/// The apparatus a trial's leading `#` comment lines declare (`# apparatus: floor`), if any.
pub fn declared(file: &Path, text: &str) -> Result<Option<Apparatus>, InputError> {
    for (i, line) in text
        .lines()
        .enumerate()
        .take_while(|(_, l)| l.starts_with('#'))
    {
        let Some((key, value)) = line.trim_start_matches('#').split_once(':') else {
            continue;
        };
        if key.trim().eq_ignore_ascii_case("apparatus") {
            return parse(file, value.trim())
                .map(Some)
                .map_err(|e| e.at_line(i + 1).at_key("apparatus"));
        }
    }
    Ok(None)
}

/// The apparatus of a press read from `trial` (a file, or a folder of frames that declares
/// nothing) by `subject`.
pub fn of_trial(trial: &Path, subject: &LoadedSubject) -> Result<Apparatus, InputError> {
    // Only the leading comment lines matter: the first 4 KiB, not a whole trial.
    let mut head = Vec::with_capacity(4096);
    if trial.is_file() {
        std::fs::File::open(trial)
            .and_then(|f| f.take(4096).read_to_end(&mut head))
            .map_err(|e| InputError::new(trial, format!("cannot read the file: {e}")))?;
    }
    let from_trial = declared(trial, &String::from_utf8_lossy(&head))?;
    Ok(from_trial.or(subject.apparatus).unwrap_or_default())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_trial_declares_its_apparatus_in_a_leading_comment() {
        let f = Path::new("t.csv");
        let head = "# SYNTHETIC press\n# apparatus: Floor\ntime,wrist_x\n";
        assert_eq!(declared(f, head).unwrap(), Some(Apparatus::Floor));
        assert_eq!(
            declared(f, "# a press\ntime\n# apparatus: floor\n").unwrap(),
            None
        );
        let e = declared(f, "#\n# apparatus: beam\ntime\n").unwrap_err();
        assert_eq!(
            e.to_string(),
            "t.csv:2: key 'apparatus': unknown apparatus 'beam' (known: parallel-bars, floor)"
        );
    }
}
