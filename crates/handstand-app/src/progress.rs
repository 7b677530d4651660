//! Progress of long work (a video's frames, a folder of trials), reported to whatever the
//! front end shows: a progress bar, or nothing.

/// What the steps of a task are.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Steps {
    /// A recording's frames, through the pose networks.
    Frames,
    /// Trials of a batch, analysed side by side.
    Trials,
}

/// A receiver of progress; every method may be called from several threads.
pub trait Progress: Sync {
    /// A task of `len` steps begins (0: not known yet).
    fn begin(&self, _steps: Steps, _len: u64) {}
    /// `done` steps are done; more than the `len` announced grows it.
    fn reached(&self, _done: u64) {}
    /// The task is over.
    fn end(&self) {}
}

/// No progress shown.
pub struct Silent;

impl Progress for Silent {}
