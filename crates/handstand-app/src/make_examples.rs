//! `handstand make-examples`: regenerates the SYNTHETIC example presses of `examples/`.

use crate::error::{io_error, Error};
use crate::example_presses::{BentArmExample, GYMNASTS};
use crate::outputs::write_text;
use clap::Args;
use handstand::variation::Variation;
use handstand_io::trial_csv::{chain_trial_to_csv, trial_to_csv};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct MakeExamplesArgs {
    /// Folder to write subjectN.csv and subjectN.toml into, and bent-arm/press.csv and
    /// press.toml (a bent-arm press, for --variation bent-arm).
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
    let bent = BentArmExample::trial().map_err(|e| Error::refused("the bent-arm example", e))?;
    let folder = args.out.join(BentArmExample::FOLDER);
    std::fs::create_dir_all(&folder).map_err(|e| io_error(&folder, "create the folder", e))?;
    let comments = BentArmExample::header_comments();
    let csv = chain_trial_to_csv(
        &bent,
        Variation::BentArm,
        &comments.iter().map(String::as_str).collect::<Vec<_>>(),
    );
    write_text(&folder.join(format!("{}.csv", BentArmExample::ID)), &csv)?;
    write_text(
        &folder.join(format!("{}.toml", BentArmExample::ID)),
        &BentArmExample::subject_toml(),
    )?;
    Ok(MakeExamplesOutput {
        presses: GYMNASTS.len() + 1,
    })
}
