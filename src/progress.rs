//! The one progress callback every long step reports through: planning,
//! sweeps, simulations, generators and the jobs above them.

/// How far a long step has got, for progress displays.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Progress<'a> {
    /// What is running.
    pub step: &'a str,
    /// Units done.
    pub done: u64,
    /// Units in all (0 when unknown).
    pub total: u64,
}

/// A progress callback; called from worker threads too.
pub type ProgressFn<'a> = &'a (dyn Fn(Progress<'_>) + Sync);

/// A callback that ignores progress.
pub fn no_progress(_: Progress<'_>) {}
