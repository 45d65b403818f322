//! The time of an instance. With a constant step the time is anchor + n h (no accumulated
//! rounding); a master's `currentCommunicationPoint` is accepted within a tolerance of it
//! (pitfall 6). A clock read from a serialized FMU state is checked before it is used.

/// The tolerance on communication times near t: the rounding noise of a master that sums its
/// steps or multiplies them (far below any step a master would take). Two communication points
/// closer than this are the same instant to the layer; a model that estimates rates from the
/// samples of successive communication points does not divide by a step shorter than it.
pub fn time_tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

/// Time bookkeeping. With a constant step the time is anchor + n h (no accumulated rounding);
/// a master's `currentCommunicationPoint` is accepted within a tolerance of it (pitfall 6).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Clock {
    pub(crate) start: f64,
    pub(crate) stop: Option<f64>,
    pub(crate) now: f64,
    pub(crate) anchor: f64,
    pub(crate) h: f64,
    pub(crate) n: u64,
}

impl Clock {
    pub(crate) fn new(start: f64) -> Self {
        Self {
            start,
            stop: None,
            now: start,
            anchor: start,
            h: 0.0,
            n: 0,
        }
    }

    /// The tolerance on communication times near t ([`time_tolerance`]).
    pub(crate) fn tol(t: f64) -> f64 {
        time_tolerance(t)
    }

    /// The end of a step (tc, h), or why it is refused. Nothing changes until [`Clock::commit`].
    pub(crate) fn plan(&self, tc: f64, h: f64) -> Result<(f64, f64, u64), String> {
        if !(h.is_finite() && h > 0.0) {
            return Err(format!("communicationStepSize = {h} is not a finite positive number"));
        }
        if !tc.is_finite() || (tc - self.now).abs() > Self::tol(self.now) {
            return Err(format!(
                "currentCommunicationPoint = {tc:?} does not match the time of the FMU, {:?}",
                self.now
            ));
        }
        let (anchor, hh, n) = if self.n > 0 && (h - self.h).abs() <= 1e-12 * self.h {
            (self.anchor, self.h, self.n + 1)
        } else {
            (self.now, h, 1)
        };
        let mut end = anchor + n as f64 * hh;
        if let Some(stop) = self.stop {
            if end > stop + Self::tol(stop) {
                return Err(format!(
                    "the step from {tc:?} by {h:?} ends at {end:?}, past the stop time {stop:?}"
                ));
            }
            if (end - stop).abs() <= Self::tol(stop) {
                end = stop;
            }
        }
        if end <= self.now {
            return Err(format!(
                "communicationStepSize = {h:?} is too small to advance the time {tc:?}"
            ));
        }
        Ok((end, hh, n))
    }

    /// Why a clock read from a serialized FMU state could not have been written by this layer,
    /// if it could not: the time must lie between start and stop, and with a repeated step it
    /// must be its anchor plus n steps (so that the next step of h ends at now + h, not at some
    /// far-off time an absurd anchor would give).
    pub(crate) fn check(&self) -> Result<(), String> {
        let Self {
            start,
            stop,
            now,
            anchor,
            h,
            n,
        } = *self;
        if now < start {
            return Err(format!("FMU state: time {now:?} before the start time {start:?}"));
        }
        if let Some(stop) = stop
            && (stop < start || now > stop + Self::tol(stop))
        {
            return Err(format!(
                "FMU state: time {now:?} outside [start, stop] = [{start:?}, {stop:?}]"
            ));
        }
        if n == 0 {
            if now != start || anchor != start || h != 0.0 {
                return Err(format!(
                    "FMU state: no step taken, yet time {now:?}, anchor {anchor:?} and step {h:?} \
                     are not the start {start:?}, {start:?} and 0"
                ));
            }
            return Ok(());
        }
        if h <= 0.0 || anchor < start || (anchor + n as f64 * h - now).abs() > Self::tol(now) {
            return Err(format!(
                "FMU state: time {now:?} is not anchor {anchor:?} + {n} steps of {h:?} s"
            ));
        }
        Ok(())
    }

    pub(crate) fn commit(&mut self, plan: (f64, f64, u64)) {
        let (end, h, n) = plan;
        if n == 1 {
            self.anchor = self.now;
        }
        self.h = h;
        self.n = n;
        self.now = end;
    }
}
