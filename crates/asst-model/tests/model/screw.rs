//! The screw friction model, the stick band, the stops and the energy accounting,
//! against truths computed here by hand: the power-screw radii r_c = r_s tan(theta + phi_mu) and
//! r_e = r_s tan(theta - phi_mu), the stick band r_e L0 <= T0 <= r_c L0 with the loads written out
//! from Eqs (6)-(7), the closed-form harmonic flights of the undamped tool under constant loads and
//! their sums (bounce chains and their accumulation points), and the work-energy balance.

use crate::common::{constant_inputs, hand, paper_params, run_stepped, table2_by_hand};
use asst_model::*;

/// The power-screw radii by hand: (r_c, r_e).
fn radii(p: &Params) -> (f64, f64) {
    let phi = p.mu.atan();
    (p.r_s * (p.theta + phi).tan(), p.r_s * (p.theta - phi).tan())
}

fn screw(mut p: Params) -> Params {
    p.friction_model = 1.0;
    p
}

/// The torque T0 = I_b Phi_t'' + T_b and load L0 = P + K_b alpha dPhi + M_b g - W_b - M_b U_t''
/// the spline carries when the lower part moves with the top (dPhi' = dPhi'' = 0), from the
/// outputs and the parameters only.
fn held_loads(p: &Params, o: &Outputs) -> (f64, f64) {
    let alpha = p.r_s * p.theta.tan();
    (o.T_b, p.P + p.K_b * alpha * o.dPhi + p.M_b * p.g - o.W_b)
}

#[test]
fn with_mu_zero_the_two_friction_models_are_one() {
    let mut p = paper_params("figure7");
    p.mu = 0.0;
    p.P = 5e4;
    let a = run_stepped(p, &HarmonicLoading::paper(), 5.0, 1e-3);
    let b = run_stepped(screw(p), &HarmonicLoading::paper(), 5.0, 1e-3);
    assert!(a.events.len() > 4, "the case must do something: {:?}", a.events);
    assert_eq!(a.events, b.events);
    assert_eq!(a.samples, b.samples);
    // With friction the two differ (a check that the comparison can fail).
    p.mu = 0.19;
    let c = run_stepped(p, &HarmonicLoading::paper(), 5.0, 1e-3);
    let d = run_stepped(screw(p), &HarmonicLoading::paper(), 5.0, 1e-3);
    assert_ne!(c.events, d.events);
}

#[test]
fn from_rest_the_screw_activates_only_above_r_c_times_the_axial_load() {
    let p = screw(table2_by_hand());
    let (r_c, r_e) = radii(&p);
    let w_b = 8e4;
    let threshold = r_c * (p.P + p.M_b * p.g - w_b);
    // The paper's threshold r_i (P + M_b g - W_b) is far lower: between the two only the paper's
    // model activates.
    let paper_threshold = r_e * (p.P + p.M_b * p.g - w_b);
    assert!(paper_threshold < 0.5 * threshold);
    for (t_b, activates) in [
        (threshold * (1.0 - 1e-9), false),
        (threshold * (1.0 + 1e-9), true),
        (0.5 * (threshold + paper_threshold), false),
    ] {
        let mut tool = Tool::new(p, 0.0, constant_inputs(0.0, 3.0, w_b, t_b)).unwrap();
        tool.advance_to(2.0).unwrap();
        let activations = tool.events().iter().filter(|e| e.kind == EventKind::Activation).count();
        assert_eq!(
            activations == 1,
            activates,
            "T_b = {t_b} against r_c threshold {threshold}"
        );
        let mut paper = p;
        paper.friction_model = 0.0;
        let mut tool = Tool::new(paper, 0.0, constant_inputs(0.0, 3.0, w_b, t_b)).unwrap();
        tool.advance_to(2.0).unwrap();
        assert!(
            !tool.events().is_empty(),
            "the paper's model activates above {paper_threshold}"
        );
    }
}

/// The Section 4 loading with P = 1e4 N: the tool activates, turns inside the stick band and holds
/// its stroke, then slips into expansion when T_b falls to r_e L0, sticks again, and so on.
#[test]
fn a_stick_lasts_while_the_torque_is_inside_the_band_and_ends_at_its_edge() {
    let mut p = screw(table2_by_hand());
    p.P = 1e4;
    let (r_c, r_e) = radii(&p);
    let loading = HarmonicLoading::paper();
    let run = run_stepped(p, &loading, 5.0, 1e-3);
    let sticks: Vec<&Event> = run.events.iter().filter(|e| e.kind == EventKind::Stick).collect();
    let slips: Vec<&Event> = run.events.iter().filter(|e| e.kind == EventKind::Slip).collect();
    assert!(sticks.len() >= 3 && slips.len() >= 3, "{:?}", run.events);
    for (stick, slip) in sticks.iter().zip(&slips) {
        assert!(slip.t - stick.t > 0.05, "a lasting stick: {stick:?} then {slip:?}");
        assert_eq!(slip.dPhi, stick.dPhi, "the stroke is held");
        // Every sample inside the stick is held, and inside the band by hand.
        let inside: Vec<&Outputs> = run
            .samples
            .iter()
            .filter(|o| o.t > stick.t + 1e-9 && o.t < slip.t - 1e-9)
            .collect();
        assert!(!inside.is_empty());
        for o in inside {
            assert_eq!(o.state, ToolState::TransientEquilibrium, "t = {}", o.t);
            assert_eq!((o.dPhi, o.dPhi_dot), (stick.dPhi, 0.0));
            let (t0, l0) = held_loads(&p, o);
            assert!(
                r_e * l0 <= t0 && t0 <= r_c * l0,
                "t = {}: {t0} outside [{}, {}]",
                o.t,
                r_e * l0,
                r_c * l0
            );
        }
        // The slip is where T0 reaches an edge of the band: r_e L0 here (into expansion).
        assert_eq!(slip.to, ToolState::Expansion);
        let mut tool = Tool::new(p, 0.0, loading.inputs_at(0.0)).unwrap();
        tool.advance_to(slip.t).unwrap();
        let o = tool.outputs();
        let (t0, l0) = held_loads(&p, &o);
        let edge = t0 - r_e * l0;
        // Measured: |edge| / T0 below 1e-15; the slip time errs by |edge| / |d(edge)/dt|.
        assert!(edge.abs() <= 1e-11 * t0, "T0 - r_e L0 = {edge} at the slip {}", slip.t);
    }
}

/// Undamped single-law flight from a stop under constant loads: the tool leaves at speed v against
/// the drive (the law's x'' = (G - k x) / M with G pushing back to the stop), and comes back by
/// symmetry at the same speed after 2 atan(v / (omega A)) / omega, A = |G| / k.
fn flight(v: f64, a: f64, omega: f64) -> f64 {
    2.0 * (v / (omega * a)).atan() / omega
}

/// Bounces at the return stop, paper's model: a chain of harmonic flights whose speeds fall by
/// e; the bounce times and the accumulation point against their sums.
#[test]
fn bounces_at_the_return_stop_end_at_the_accumulation_point_of_their_chain() {
    let mut p = table2_by_hand();
    p.e_return = 0.5;
    let h = hand(&p);
    let w_b = 8e4;
    let (t_hi, t_lo) = (h.T_a - h.r_i * w_b + 2000.0, h.T_a - h.r_i * w_b - 3000.0);
    let mut tool = Tool::new(p, 0.0, constant_inputs(0.0, 3.0, w_b, t_hi)).unwrap();
    tool.advance_to(0.2).unwrap();
    tool.set_inputs(constant_inputs(0.2, 3.0, w_b, t_lo), false).unwrap();
    tool.advance_to(3.0).unwrap();
    let events = tool.events().to_vec();
    let first = events
        .iter()
        .position(|e| e.kind == EventKind::Bounce)
        .expect("a bounce");
    let g = t_lo + h.r_i * w_b - h.T_a; // F = T_e - T_a < 0 at rest
    let a = -g / h.k;
    let mut v = -0.5 * events[first].dPhi_dot;
    let mut t = events[first].t;
    let mut bounces = 0;
    for e in &events[first + 1..] {
        if e.kind == EventKind::Bounce {
            t += flight(v, a, h.omega_n);
            // Each bounce time against the chain, and the speed it arrives with.
            assert!((e.t - t).abs() <= 1e-12 * (1.0 + t), "bounce {bounces}: {} vs {t}", e.t);
            // The speed to the acceleration times 1e-12 s: what an event time error of 1e-12 s
            // gives (measured: 1.6e-12 rad/s at v = 1.3e-3, a = 27 rad/s^2; the closed form
            // places x to ~1e-16 of the deflection scale, so a slow flight's root errs by more).
            assert!(
                (e.dPhi_dot + v).abs() <= 1e-12 * (-g / h.M_eq),
                "speed {} vs {v}",
                e.dPhi_dot
            );
            v *= 0.5;
            bounces += 1;
        }
    }
    assert!(bounces >= 20, "{bounces} bounces before the sum");
    // The rest of the chain, summed: its accumulation point is the Return event's time.
    let mut rest = 0.0;
    let mut w = v;
    for _ in 0..2000 {
        rest += flight(w, a, h.omega_n);
        w *= 0.5;
    }
    let ret = events
        .iter()
        .rfind(|e| e.kind == EventKind::Return)
        .expect("the accumulation point");
    assert_eq!(ret.dPhi_dot, 0.0);
    assert!(
        (ret.t - (t + rest)).abs() <= 1e-12,
        "accumulation at {} vs chain {}",
        ret.t,
        t + rest
    );
    assert_eq!(tool.state(), ToolState::NonActivated);
    assert_eq!(tool.outputs().dPhi, 0.0);
}

/// The end stop, paper's model: a plastic impact at the closed-form time of x(t) = x_max, then the
/// tool rides the stop (state 2) until the torque falls; with e_stroke > 0 a bounce chain ends at
/// its accumulation point on the stop.
#[test]
fn the_end_stop_is_met_at_its_closed_form_time_and_ridden_or_bounced_on() {
    let mut p = table2_by_hand();
    let h = hand(&p);
    let w_b = 8e4;
    let t_b = h.T_a - h.r_i * w_b + 4000.0;
    let g = 4000.0; // F = T_e - T_a
    let x_max = 0.5 * g / h.k; // a quarter of the free swing 2 G / k
    p.stroke = x_max * h.alpha;
    let t_hit = (1.0 - x_max * h.k / g).acos() / h.omega_n;
    let v_hit = g / h.k * h.omega_n * (h.omega_n * t_hit).sin();
    let mut tool = Tool::new(p, 0.0, constant_inputs(0.0, 3.0, w_b, t_b)).unwrap();
    tool.advance_to(1.0).unwrap();
    let e = *tool
        .events()
        .iter()
        .find(|e| e.kind == EventKind::StrokeEnd)
        .expect("stroke end");
    assert!((e.t - t_hit).abs() <= 1e-12, "{} vs {t_hit}", e.t);
    assert!((e.dPhi_dot - v_hit).abs() <= 1e-12 * v_hit);
    assert!((e.dPhi - p.stroke / h.alpha).abs() <= 1e-15);
    assert_eq!(tool.state(), ToolState::TransientEquilibrium);
    assert_eq!(tool.outputs().dPhi_dot, 0.0);
    // Lower the torque below k x_max + T_a: the tool leaves the stop at once, into expansion.
    tool.set_inputs(constant_inputs(1.0, 3.0, w_b, t_b - 3000.0), false)
        .unwrap();
    tool.advance_to(1.0 + 1e-3).unwrap();
    let slip = tool.events().iter().find(|e| e.kind == EventKind::Slip).expect("slip");
    assert_eq!((slip.t, slip.to), (1.0, ToolState::Expansion));

    // e_stroke = 0.5: flights about the equilibrium x* = G / k beyond the stop, A = x* - x_max.
    p.e_stroke = 0.5;
    let mut tool = Tool::new(p, 0.0, constant_inputs(0.0, 3.0, w_b, t_b)).unwrap();
    tool.advance_to(2.0).unwrap();
    let events = tool.events();
    let hits: Vec<&Event> = events.iter().filter(|e| e.kind == EventKind::StrokeEnd).collect();
    assert!(hits.len() > 20, "{}", hits.len());
    let a = g / h.k - x_max;
    let (mut t, mut v) = (hits[0].t, 0.5 * hits[0].dPhi_dot);
    for e in &hits[1..hits.len() - 1] {
        t += flight(v, a, h.omega_n);
        assert!((e.t - t).abs() <= 1e-12 * (1.0 + t), "{} vs {t}", e.t);
        v *= 0.5;
    }
    let mut rest = 0.0;
    for _ in 0..2000 {
        rest += flight(v, a, h.omega_n);
        v *= 0.5;
    }
    let last = hits[hits.len() - 1];
    assert_eq!(last.to, ToolState::TransientEquilibrium);
    assert!((last.t - (t + rest)).abs() <= 1e-12, "{} vs {}", last.t, t + rest);
}

/// Screw model bounces: compression flights under r_c and expansion flights under r_e, each a
/// harmonic arc in closed form; the bounce times and the accumulation point against the chain.
#[test]
fn screw_bounces_follow_the_two_law_chain() {
    let mut p = screw(table2_by_hand());
    p.e_return = 0.6;
    let (r_c, r_e) = radii(&p);
    let alpha = p.r_s * p.theta.tan();
    let law = |r: f64| {
        let m = p.M_b * alpha * r + p.I_b;
        let k = p.K_b * alpha * r;
        (m, k, (k / m).sqrt())
    };
    let ((_, k_c, w_c), (m_e, k_e, w_e)) = (law(r_c), law(r_e));
    let w_b = 8e4;
    let l0 = p.P + p.M_b * p.g - w_b;
    let (t_hi, t_lo) = (r_c * l0 + 3000.0, r_e * l0 - 2000.0);
    let mut tool = Tool::new(p, 0.0, constant_inputs(0.0, 3.0, w_b, t_hi)).unwrap();
    tool.advance_to(0.3).unwrap();
    tool.set_inputs(constant_inputs(0.3, 3.0, w_b, t_lo), false).unwrap();
    tool.advance_to(3.0).unwrap();
    let events = tool.events().to_vec();
    let first = events
        .iter()
        .position(|e| e.kind == EventKind::Bounce)
        .expect("a bounce");
    // Drives at x = 0: G_r = T0 - r L0 (both < 0), the equilibria x_r = G_r / k_r.
    let (x_c, x_e) = ((t_lo - r_c * l0) / k_c, (t_lo - r_e * l0) / k_e);
    assert!(x_c < 0.0 && x_e < 0.0);
    let a_e = -(t_lo - r_e * l0) / m_e;
    // One flight from the stop at speed v: (duration, return speed), in forms without
    // cancellation (the flights end up far smaller than the equilibria x_c, x_e).
    let fly = |v: f64| {
        // Up under r_c: x = x_c (1 - cos w_c s) + (v / w_c) sin w_c s, turning where x' = 0, at
        // tan(w_c s) = v / (-x_c w_c), with x_top = R + x_c = b^2 / (R - x_c), b = v / w_c,
        // R = sqrt(x_c^2 + b^2).
        let b = v / w_c;
        let s_up = (b / -x_c).atan() / w_c;
        let x_top = b * b / (x_c.hypot(b) - x_c);
        // Down under r_e from rest at x_top: x = x_e + (x_top - x_e) cos(w_e s) reaches 0 where
        // 1 - cos = 2 sin^2(w_e s / 2) = x_top / (x_top - x_e); the speed there follows from
        // energy, w_e^2 ((x_top - x_e)^2 - x_e^2) = w_e^2 x_top (x_top - 2 x_e).
        let s_down = 2.0 * (x_top / (2.0 * (x_top - x_e))).sqrt().asin() / w_e;
        (s_up + s_down, w_e * (x_top * (x_top - 2.0 * x_e)).sqrt())
    };
    let mut v = -0.6 * events[first].dPhi_dot;
    let mut t = events[first].t;
    let mut n = 0;
    for e in &events[first + 1..] {
        if e.kind == EventKind::Bounce {
            let (s, v_back) = fly(v);
            t += s;
            assert!((e.t - t).abs() <= 1e-12 * (1.0 + t), "bounce {n}: {} vs {t}", e.t);
            assert!(
                (-e.dPhi_dot - v_back).abs() <= 1e-12 * a_e,
                "speed {} vs {v_back}",
                -e.dPhi_dot
            );
            v = 0.6 * v_back;
            n += 1;
        }
    }
    assert!(n >= 10, "{n}");
    let mut rest = 0.0;
    for _ in 0..5000 {
        let (s, v_back) = fly(v);
        if s == 0.0 || !s.is_finite() {
            break;
        }
        rest += s;
        v = 0.6 * v_back;
    }
    let ret = events
        .iter()
        .rfind(|e| e.kind == EventKind::Return)
        .expect("accumulation point");
    assert!((ret.t - (t + rest)).abs() <= 1e-12, "{} vs {}", ret.t, t + rest);
    // Sticks never happen here (G_e < 0 at every turn), and the flank never changes (N > 0).
    assert!(
        events
            .iter()
            .all(|e| e.kind != EventKind::Stick && e.kind != EventKind::Flank)
    );
}

/// Every new event (stick, slip, flank, stroke end, bounce and the accumulation points) is placed
/// independently of how time is cut: steps of 1 ms, of 17.3 ms and one call over 6 s give the
/// same events, for an end stop at 0.02 m (rides, bounces, returns) and at 0.06 m (sticks).
/// Measured: 2e-13 s between the step sizes, 1.9e-12 s against one call (whose segments run
/// over seconds, where the closed form's rounding of some 1e-16 of the deflection scale moves the
/// slow flights of a bounce chain most); 1e-11 s allowed.
#[test]
fn the_new_events_do_not_depend_on_the_step() {
    let mut seen: Vec<&str> = Vec::new();
    for stroke in [0.02, 0.06] {
        let mut p = screw(table2_by_hand());
        p.P = 3e4;
        p.mu = 0.1;
        p.stroke = stroke;
        p.e_stroke = 0.5;
        p.e_return = 0.5;
        let loading = HarmonicLoading {
            T_1: 1.5e4,
            ..HarmonicLoading::paper()
        };
        let fine = run_stepped(p, &loading, 6.0, 1e-3).events;
        let coarse = run_stepped(p, &loading, 6.0 - 6.0 % 0.0173, 0.0173).events;
        let mut one = Tool::new(p, 0.0, loading.inputs_at(0.0)).unwrap();
        one.advance_to(6.0).unwrap();
        seen.extend(fine.iter().map(|e| e.kind.name()));
        let t_last = 6.0 - 6.0 % 0.0173;
        let compare = |other: &[Event], name: &str| {
            let other: Vec<&Event> = other.iter().filter(|e| e.t <= t_last).collect();
            let mine: Vec<&Event> = fine.iter().filter(|e| e.t <= t_last).collect();
            assert_eq!(mine.len(), other.len(), "stroke {stroke}, {name}: event counts");
            let mut worst = 0.0f64;
            for (a, b) in mine.iter().zip(&other) {
                assert_eq!((a.kind, a.from, a.to), (b.kind, b.from, b.to), "{name}: {a} vs {b}");
                worst = worst.max((a.t - b.t).abs());
                assert!((a.t - b.t).abs() <= 1e-11, "{name}: {a} vs {b}");
                assert!((a.dPhi - b.dPhi).abs() <= 1e-11, "{name}: {a} vs {b}");
            }
            eprintln!("stroke {stroke}, {name}: {} events, worst {worst:e} s", mine.len());
        };
        compare(&coarse, "17.3 ms steps");
        compare(one.events(), "one call");
    }
    for kind in ["stick", "slip", "flank", "stroke end", "bounce", "return", "turn"] {
        assert!(seen.contains(&kind), "no {kind}");
    }
}

/// The bit pushed up harder than the pre-load and the lower part's weight push down
/// (W_b > P + M_b g): at rest the stop cannot hold the spline's load, the tool activates at once
/// and, while the load on the spline is negative, the other flank carries it: compression runs
/// under r_e. The spring's growing force turns the load positive, a flank event, and compression
/// goes on under r_c. At every sample of a slide the torque the spline passes is T = r L with the
/// r of its flank (T from Eq 7 as T_top, L = F_A + M_b g - W_b - M_b U_b'' from Eq 6), and the
/// spline never does work.
#[test]
fn a_negative_load_on_the_spline_moves_it_to_the_other_flank() {
    let mut p = screw(table2_by_hand());
    p.P = 1e4;
    p.energy = 1.0;
    let (r_c, r_e) = radii(&p);
    let alpha = p.r_s * p.theta.tan();
    let (w_b, t_b) = (1.4e5, 1e3);
    assert!(w_b > p.P + p.M_b * p.g);
    let mut tool = Tool::new(p, 0.0, constant_inputs(0.0, 3.0, w_b, t_b)).unwrap();
    let mut checked = [0, 0];
    let mut friction = 0.0;
    for i in 1..=400 {
        tool.advance_to(i as f64 * 1e-3).unwrap();
        let o = tool.outputs();
        assert!(o.energy.D_friction >= friction - 1e-12, "friction did work at {}", o.t);
        friction = o.energy.D_friction;
        if o.dPhi_dot == 0.0 {
            continue;
        }
        let f_a = p.P + p.K_b * o.dU + p.D_b * o.dU_dot;
        let load = f_a - o.F_top; // F_top = M_b U_b'' - M_b g + W_b
        let r = if o.dPhi_dot * load > 0.0 { r_c } else { r_e };
        assert!(
            (o.T_top - r * load).abs() <= 1e-9 * (o.T_top.abs() + r * load.abs()),
            "t = {}: T = {} vs r L = {} (L = {load})",
            o.t,
            o.T_top,
            r * load
        );
        checked[(load > 0.0) as usize] += 1;
    }
    let ev = tool.events();
    assert_eq!((ev[0].kind, ev[0].t), (EventKind::Activation, 0.0));
    let flank = ev.iter().find(|e| e.kind == EventKind::Flank).expect("a flank event");
    assert!(checked[0] > 0 && checked[1] > 0, "both flanks sampled: {checked:?}");
    // At the flank the load on the spline is zero: N = I_b L0 + M_b alpha T0 = 0 by hand.
    let l0 = p.P + p.K_b * alpha * flank.dPhi + p.D_b * alpha * flank.dPhi_dot + p.M_b * p.g - w_b;
    let n = p.I_b * l0 + p.M_b * alpha * t_b;
    assert!(n.abs() <= 1e-9 * p.M_b * alpha * t_b, "N = {n} at the flank");
}

/// An end stop exactly at the equilibrium of constant loads (x_max = G / k): the tool arrives,
/// and the drive at the stop is zero to rounding. It rides the stop for good instead of
/// chattering between leaving and coming back without time passing (the solver's event bound
/// would refuse the step).
#[test]
fn an_end_stop_at_the_equilibrium_is_ridden_without_chatter() {
    let mut p = table2_by_hand();
    let h = hand(&p);
    let w_b = 8e4;
    let g = 4000.0;
    p.stroke = g / h.k * h.alpha;
    let mut tool = Tool::new(p, 0.0, constant_inputs(0.0, 3.0, w_b, h.T_a - h.r_i * w_b + g)).unwrap();
    for i in 1..=2000 {
        tool.advance_to(i as f64 * 1e-3).unwrap();
    }
    let kinds: Vec<EventKind> = tool.events().iter().map(|e| e.kind).collect();
    assert_eq!(kinds[..2], [EventKind::Activation, EventKind::StrokeEnd]);
    // Nothing but rounding-level slips and returns to the stop, if any, and the tool on the stop.
    assert!(kinds.len() <= 4, "{:?}", tool.events());
    assert_eq!(tool.state(), ToolState::TransientEquilibrium);
}
