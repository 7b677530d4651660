//! File formats of handstand: reading trials and subjects, writing results. The model
//! itself lives in the `handstand` crate and does no I/O.

pub mod apparatus;
pub mod capacity_toml;
pub mod chain_columns;
pub mod columns;
pub mod csv_table;
pub mod error;
pub mod formats;
pub mod opensim;
pub mod output;
pub mod plan_toml;
pub mod read;
pub mod subject_toml;
pub mod summary;
pub mod trial_csv;

pub use error::{Hint, InputError, Unit};
pub use read::{read_trial, Format, LoadedTrial, ReadOptions};
