//! The four states of Table 1 and the events that switch between them (Section 3.2).

/// The four states of Table 1. The discriminant is the integer the outputs carry.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum ToolState {
    /// dPhi = 0, dPhi_dot = 0: the two parts move as a rigid body (Eq 15).
    #[default]
    NonActivated = 0,
    /// dPhi_dot > 0: the bit lags the top and retracts (Eq 16).
    Compression = 1,
    /// dPhi_dot = 0 with dPhi > 0: the instant of a turn, or a lasting equilibrium (a stick of the
    /// screw model, or the tool riding its end stop).
    TransientEquilibrium = 2,
    /// dPhi_dot < 0: the bit leads the top and the spring extends the tool again.
    Expansion = 3,
}

impl ToolState {
    /// The state code of the outputs: 0 non-activated, 1 compression, 2 transient equilibrium,
    /// 3 expansion.
    pub const fn code(self) -> i32 {
        self as i32
    }

    pub const fn name(self) -> &'static str {
        match self {
            Self::NonActivated => "non-activated",
            Self::Compression => "compression",
            Self::TransientEquilibrium => "transient equilibrium",
            Self::Expansion => "expansion",
        }
    }
}

/// What happened at an event.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EventKind {
    /// Non-activated to compression: T_e rose above T_a (Eqs 11, 13).
    Activation,
    /// dPhi_dot changed sign with dPhi > 0: the tool passed through transient equilibrium
    /// (compression to expansion, or expansion to compression as in Figure 9).
    Turn,
    /// dPhi reached 0 while expanding: plastic stop, the tool is non-activated again.
    Return,
    /// T_e > T_a at the instant of a return: the tool activates again from rest at once.
    Reactivation,
    /// dPhi_dot reached 0 with the torque inside the stick band of the screw model: the tool holds
    /// its stroke (a lasting transient equilibrium).
    Stick,
    /// The torque left the stick band: the held tool slides again (into compression or expansion).
    Slip,
    /// The axial load on the spline changed sign while sliding: the other flank carries it and
    /// the screw model's r_c and r_e swap.
    Flank,
    /// dU reached the stroke: impact at the end stop (with `e_stroke` = 0 the tool rides it; a
    /// sequence of bounces ends here at its accumulation point).
    StrokeEnd,
    /// dPhi reached 0 while expanding with `e_return` > 0: the tool bounces off the return stop.
    Bounce,
}

impl EventKind {
    pub const fn name(self) -> &'static str {
        match self {
            Self::Activation => "activation",
            Self::Turn => "turn",
            Self::Return => "return",
            Self::Reactivation => "reactivation",
            Self::Stick => "stick",
            Self::Slip => "slip",
            Self::Flank => "flank",
            Self::StrokeEnd => "stroke end",
            Self::Bounce => "bounce",
        }
    }
}

/// One located switch of state.
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Event {
    /// Exact time of the event \[s\].
    pub t: f64,
    pub kind: EventKind,
    pub from: ToolState,
    pub to: ToolState,
    /// dPhi at the event \[rad\] (for a turn: the extreme deflection reached).
    pub dPhi: f64,
    /// dPhi_dot just before the event [rad/s] (for a return: the speed the plastic stop removes).
    pub dPhi_dot: f64,
}

/// One line: `t = 0.123 s: turn (compression -> expansion), dPhi = 0.4 rad, dPhi_dot = 0 rad/s`,
/// every number in the shortest form that reads back the same f64 (the FMU's logEvents lines, the
/// benches' dumps).
impl std::fmt::Display for Event {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "t = {:?} s: {} ({} -> {}), dPhi = {:?} rad, dPhi_dot = {:?} rad/s",
            self.t,
            self.kind.name(),
            self.from.name(),
            self.to.name(),
            self.dPhi,
            self.dPhi_dot
        )
    }
}

/// Counters of events since the start; a master at any step size sees every event through them.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EventCounts {
    pub activations: u64,
    pub turns: u64,
    pub returns: u64,
    pub reactivations: u64,
    pub sticks: u64,
    pub slips: u64,
    pub flanks: u64,
    pub stroke_ends: u64,
    pub bounces: u64,
}

impl EventCounts {
    /// Counts one event (saturating: a restored state may hold any count).
    pub fn record(&mut self, kind: EventKind) {
        match kind {
            EventKind::Activation => self.activations = self.activations.saturating_add(1),
            EventKind::Turn => self.turns = self.turns.saturating_add(1),
            EventKind::Return => self.returns = self.returns.saturating_add(1),
            EventKind::Reactivation => self.reactivations = self.reactivations.saturating_add(1),
            EventKind::Stick => self.sticks = self.sticks.saturating_add(1),
            EventKind::Slip => self.slips = self.slips.saturating_add(1),
            EventKind::Flank => self.flanks = self.flanks.saturating_add(1),
            EventKind::StrokeEnd => self.stroke_ends = self.stroke_ends.saturating_add(1),
            EventKind::Bounce => self.bounces = self.bounces.saturating_add(1),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A restored FMU state may carry any count (a finding of the fuzz target deserialize_state):
    /// counting on saturates instead of overflowing.
    #[test]
    fn counts_saturate() {
        let mut c = EventCounts {
            activations: u64::MAX,
            bounces: u64::MAX,
            ..EventCounts::default()
        };
        c.record(EventKind::Activation);
        c.record(EventKind::Bounce);
        c.record(EventKind::Turn);
        assert_eq!((c.activations, c.bounces, c.turns), (u64::MAX, u64::MAX, 1));
    }
}
