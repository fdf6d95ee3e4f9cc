//! The progress bar on stderr (indicatif), drawn only when asked for and stderr is a terminal; without
//! the `progress` feature a no-op.

/// Samples done out of a total, shown with rate and ETA.
pub(super) struct Progress {
    #[cfg(feature = "progress")]
    bar: indicatif::ProgressBar,
}

impl Progress {
    /// A bar for `total` samples, visible when `enabled` (indicatif hides it when stderr is not a
    /// terminal).
    pub(super) fn new(total: u64, enabled: bool) -> Progress {
        #[cfg(feature = "progress")]
        {
            use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
            let bar = if enabled {
                let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
                if let Ok(style) = ProgressStyle::with_template(
                    "{elapsed_precise} [{wide_bar}] {percent:>3}% {human_pos}/{human_len} samples, ETA {eta}",
                ) {
                    bar.set_style(style.progress_chars("=> "));
                }
                bar
            } else {
                ProgressBar::hidden()
            };
            Progress { bar }
        }
        #[cfg(not(feature = "progress"))]
        {
            let _ = (total, enabled);
            Progress {}
        }
    }

    /// `n` more samples done.
    #[inline]
    pub(super) fn inc(&self, n: u64) {
        #[cfg(feature = "progress")]
        self.bar.inc(n);
        #[cfg(not(feature = "progress"))]
        let _ = n;
    }

    /// Removes the bar.
    pub(super) fn finish(&self) {
        #[cfg(feature = "progress")]
        self.bar.finish_and_clear();
    }
}
