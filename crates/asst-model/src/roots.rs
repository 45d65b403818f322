//! The root search of the event driver, generic over the function searched: bracketing on cells,
//! the check for two roots inside one cell (a minimum below zero between two positive samples),
//! and refinement by safeguarded Newton iteration to the first representable point past the root.

#[inline]
pub(crate) fn sign_after(values: &[f64]) -> f64 {
    for &v in values {
        if v > 0.0 {
            return 1.0;
        }
        if v < 0.0 {
            return -1.0;
        }
    }
    0.0
}

/// Safeguarded Newton iteration for the root of f in (lo, hi], with f > 0 just after lo and
/// f(hi) <= 0 (after normalisation); `f` gives (f, f'). The result is the first representable
/// point found where f <= 0, so the event has happened there and the new state is consistent.
pub(crate) fn refine(f: impl Fn(f64) -> (f64, f64), mut lo: f64, mut hi: f64) -> f64 {
    let tol = 4.0 * f64::EPSILON * lo.abs().max(hi.abs()).max(1.0);
    let mut x = 0.5 * (lo + hi);
    for _ in 0..200 {
        let (fx, dfx) = f(x);
        if fx > 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        if hi - lo <= tol {
            return hi;
        }
        let newton = x - fx / dfx;
        let next = if newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if (next - x).abs() <= tol {
            x = next;
            break;
        }
        x = next;
    }
    // Newton has converged from one side: step to the side where the event has happened.
    let mut step = tol;
    while x < hi {
        if f(x).0 <= 0.0 {
            return x;
        }
        x = (x + step).min(hi);
        step *= 2.0;
    }
    hi
}

/// What a root search found.
pub(crate) enum Search {
    /// The first root.
    Root(f64),
    /// No root up to `hi`; the values of `g` there, to continue from.
    Clear([f64; 4]),
}

/// The first tau in (lo, hi] where sgn g[idx] reaches <= 0, given it is > 0 just after lo. `g`
/// gives a function and its derivatives: g[idx], g[idx + 1], g[idx + 2] are the function, its
/// slope and its curvature; `at_lo` is g(lo). Cells of length `cell`: a sign change at their ends
/// is a root, and so is a minimum inside a cell (slope from - to +) where the function is <= 0,
/// which catches a pair of close roots between two samples.
pub(crate) fn first_root(
    g: impl Fn(f64) -> [f64; 4],
    idx: usize,
    sgn: f64,
    lo: f64,
    hi: f64,
    cell: f64,
    at_lo: [f64; 4],
) -> Search {
    let n = |r: [f64; 4], i: usize| sgn * r[idx + i];
    let value = |s: f64| {
        let r = g(s);
        (n(r, 0), n(r, 1))
    };
    let slope = |s: f64| {
        let r = g(s);
        (-n(r, 1), -n(r, 2))
    };
    let mut a = lo;
    let mut ga = at_lo;
    loop {
        let b = if hi - a > 1.5 * cell { a + cell } else { hi };
        let gb = g(b);
        if n(gb, 0) <= 0.0 {
            return Search::Root(refine(value, a, b));
        }
        if n(ga, 1) < 0.0 && n(gb, 1) > 0.0 {
            let m = refine(slope, a, b);
            if value(m).0 <= 0.0 {
                return Search::Root(refine(value, a, m));
            }
        }
        if b >= hi {
            return Search::Clear(gb);
        }
        a = b;
        ga = gb;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pair_of_close_roots_inside_one_cell_is_found() {
        // g = (tau - 0.5)^2 - 1e-8 dips below zero on (0.5 - 1e-4, 0.5 + 1e-4), far inside one cell.
        let g = |t: f64| [(t - 0.5) * (t - 0.5) - 1e-8, 2.0 * (t - 0.5), 2.0, 0.0];
        match first_root(g, 0, 1.0, 0.0, 1.0, 1.0, g(0.0)) {
            Search::Root(t) => assert!((t - (0.5 - 1e-4)).abs() < 1e-14, "root {t}"),
            Search::Clear(_) => panic!("the dip below zero was missed"),
        }
        // A tangency that stays positive is not a root.
        let g = |t: f64| [(t - 0.5) * (t - 0.5) + 1e-12, 2.0 * (t - 0.5), 2.0, 0.0];
        assert!(matches!(first_root(g, 0, 1.0, 0.0, 1.0, 1.0, g(0.0)), Search::Clear(_)));
    }

    #[test]
    fn refinement_ends_on_the_first_representable_point_past_the_root() {
        // f = 0.3 - x: positive before 0.3, zero or negative from its nearest double on.
        for (lo, hi) in [(0.0, 1.0), (0.29, 0.31), (0.3 - 1e-12, 0.5)] {
            let r = refine(|x| (0.3 - x, -1.0), lo, hi);
            assert!(0.3 - r <= 0.0, "f(r) > 0 at r = {r:?}");
            let before = f64::from_bits(r.to_bits() - 1);
            assert!(0.3 - before > 0.0, "{r:?} is not the first point past the root");
        }
    }

    #[test]
    fn the_first_of_several_roots_is_found_cell_by_cell() {
        // g = cos(t) + 0.5 falls through zero at 2 pi / 3, again (rising) at 4 pi / 3, and so on;
        // with sgn = 1 the search wants the first fall, over cells of 0.1 from 0 to 20.
        let g = |t: f64| [t.cos() + 0.5, -t.sin(), -t.cos(), t.sin()];
        match first_root(g, 0, 1.0, 0.0, 20.0, 0.1, g(0.0)) {
            Search::Root(t) => assert!((t - 2.0 * std::f64::consts::PI / 3.0).abs() < 1e-14, "root {t}"),
            Search::Clear(_) => panic!("no root found"),
        }
        // Searched from just past the first rise, the next fall is 2 pi later.
        let lo = 4.0 * std::f64::consts::PI / 3.0 + 1e-3;
        match first_root(g, 0, 1.0, lo, 20.0, 0.1, g(lo)) {
            Search::Root(t) => assert!((t - 8.0 * std::f64::consts::PI / 3.0).abs() < 1e-13, "root {t}"),
            Search::Clear(_) => panic!("no root found"),
        }
        // With no root up to hi, the values at hi come back to continue from.
        match first_root(g, 0, 1.0, 0.0, 2.0, 0.1, g(0.0)) {
            Search::Clear(at) => assert_eq!(at, g(2.0)),
            Search::Root(t) => panic!("spurious root {t}"),
        }
    }
}
