//! How far a run is, for a caller that shows it (the CLI on a terminal): the frame loops count
//! the frames they solve into a [`Progress`] that the caller reads from another thread. The
//! default counts nothing, at no cost: the service and the tests run without one.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

#[derive(Default)]
struct Counts {
    done: AtomicUsize,
    total: AtomicUsize,
}

/// Frames solved so far, of how many a run has (runs after another add theirs).
#[derive(Clone, Default)]
pub struct Progress(Option<Arc<Counts>>);

impl Progress {
    /// A progress that counts (clones count into the same).
    pub fn counting() -> Progress {
        Progress(Some(Arc::default()))
    }

    /// A run of `n` frames starts.
    pub fn add_frames(&self, n: usize) {
        if let Some(c) = &self.0 {
            c.total.fetch_add(n, Ordering::Relaxed);
        }
    }

    /// A frame is solved.
    pub fn frame_done(&self) {
        if let Some(c) = &self.0 {
            c.done.fetch_add(1, Ordering::Relaxed);
        }
    }

    /// (frames solved, frames of the runs started).
    pub fn get(&self) -> (usize, usize) {
        self.0.as_ref().map_or((0, 0), |c| {
            (
                c.done.load(Ordering::Relaxed),
                c.total.load(Ordering::Relaxed),
            )
        })
    }
}

/// Not a setting of the analysis: options compare equal whatever they count into.
impl PartialEq for Progress {
    fn eq(&self, _: &Progress) -> bool {
        true
    }
}

impl std::fmt::Debug for Progress {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (done, total) = self.get();
        write!(f, "Progress({done}/{total})")
    }
}

#[cfg(test)]
mod tests {
    use super::Progress;

    #[test]
    fn clones_count_into_one_and_the_default_counts_nothing() {
        let p = Progress::counting();
        let q = p.clone();
        q.add_frames(3);
        q.frame_done();
        assert_eq!(p.get(), (1, 3));
        let none = Progress::default();
        none.add_frames(3);
        none.frame_done();
        assert_eq!(none.get(), (0, 0));
    }
}
