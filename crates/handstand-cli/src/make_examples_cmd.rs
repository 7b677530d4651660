//! `handstand make-examples`: regenerates the SYNTHETIC example presses of `examples/`.

use crate::example_presses::GYMNASTS;
use crate::failure::{io_failure, Failure};
use clap::Args;
use handstand_io::trial_csv::trial_to_csv;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct MakeExamplesArgs {
    /// Folder to write subjectN.csv and subjectN.toml into.
    #[arg(long, short, default_value = "examples")]
    pub out: PathBuf,
}

pub fn run(args: &MakeExamplesArgs) -> Result<(), Failure> {
    std::fs::create_dir_all(&args.out)
        .map_err(|e| io_failure(&args.out, "create the folder", e))?;
    for g in &GYMNASTS {
        let trial = g.trial().map_err(Failure)?;
        let comments = g.header_comments();
        let csv = trial_to_csv(
            &trial,
            &comments.iter().map(String::as_str).collect::<Vec<_>>(),
        );
        let path = args.out.join(format!("{}.csv", g.id));
        std::fs::write(&path, csv).map_err(|e| io_failure(&path, "write", e))?;
        let path = args.out.join(format!("{}.toml", g.id));
        std::fs::write(&path, g.subject_toml()).map_err(|e| io_failure(&path, "write", e))?;
    }
    println!(
        "wrote {} SYNTHETIC presses to {}",
        GYMNASTS.len(),
        args.out.display()
    );
    Ok(())
}
