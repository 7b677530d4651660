//! `handstand make-examples`: regenerates the SYNTHETIC example presses of `examples/`.

use crate::error::{io_error, Error};
use crate::example_presses::GYMNASTS;
use crate::outputs::write_text;
use clap::Args;
use handstand_io::trial_csv::trial_to_csv;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct MakeExamplesArgs {
    /// Folder to write subjectN.csv and subjectN.toml into.
    #[arg(long, short, default_value = "examples")]
    pub out: PathBuf,
}

/// What `make-examples` wrote: how many presses.
pub struct MakeExamplesOutput {
    pub presses: usize,
}

pub fn run(args: &MakeExamplesArgs) -> Result<MakeExamplesOutput, Error> {
    std::fs::create_dir_all(&args.out).map_err(|e| io_error(&args.out, "create the folder", e))?;
    for g in &GYMNASTS {
        let trial = g
            .trial()
            .map_err(|e| Error::refused(format!("example press {}", g.id), e))?;
        let comments = g.header_comments();
        let csv = trial_to_csv(
            &trial,
            &comments.iter().map(String::as_str).collect::<Vec<_>>(),
        );
        write_text(&args.out.join(format!("{}.csv", g.id)), &csv)?;
        write_text(&args.out.join(format!("{}.toml", g.id)), &g.subject_toml())?;
    }
    Ok(MakeExamplesOutput {
        presses: GYMNASTS.len(),
    })
}
