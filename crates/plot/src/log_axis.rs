//! The log axes of the error-against-time chart: their padded range, tick
//! labels, the labelled ticks and the light grid lines.

/// Factor by which the log axes extend beyond the data on each side, so
/// markers and labels at the extremes stay inside the chart.
pub const AXIS_PAD_FACTOR: f64 = 1.6;

/// Most labelled ticks on a log axis; longer runs of decades are thinned
/// to every n-th decade so the labels do not collide.
pub(crate) const MAX_LOG_TICKS: usize = 8;

/// The log axis range covering `values`, padded by [`AXIS_PAD_FACTOR`].
pub(crate) fn log_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, 0.0_f64), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    (lo / AXIS_PAD_FACTOR, hi * AXIS_PAD_FACTOR)
}

/// Tick label for a log axis: plain decimals in [0.001, 10⁴), else
/// scientific.
pub(crate) fn tick(v: f64) -> String {
    if (1e-3..1e4).contains(&v.abs()) {
        let s = format!("{v:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        format!("{v:.0e}")
    }
}

/// The values m·10^e (m in `mantissas`) inside `[lo, hi]`, ascending.
fn log_candidates(lo: f64, hi: f64, mantissas: &[f64]) -> Vec<f64> {
    let (e_lo, e_hi) = (lo.log10().floor() as i32 - 1, hi.log10().ceil() as i32 + 1);
    let mut out = Vec::new();
    for e in e_lo..=e_hi {
        for &m in mantissas {
            // Parse the decimal text so 0.1 is the f64 nearest 0.1, not 10^-1
            // computed by powi (which can be off by an ulp and miss `lo`).
            let v: f64 = format!("{m}e{e}").parse().expect("a decimal literal");
            if (lo..=hi).contains(&v) {
                out.push(v);
            }
        }
    }
    out
}

/// Labelled ticks for a log axis over `[lo, hi]` (0 < lo < hi): the
/// decades inside it (every n-th, at most [`MAX_LOG_TICKS`]); when fewer than
/// two decades fall inside, 1-2-5 steps; then 1…9 steps; and for a range
/// narrower than that, evenly spaced round values. Always at least two
/// ticks, so the axis can be read whatever the range.
pub(crate) fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let decades = log_candidates(lo, hi, &[1.0]);
    if decades.len() >= 2 {
        let every = decades.len().div_ceil(MAX_LOG_TICKS);
        return decades.into_iter().step_by(every).collect();
    }
    for mantissas in [
        &[1.0, 2.0, 5.0][..],
        &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0],
    ] {
        let t = log_candidates(lo, hi, mantissas);
        if t.len() >= 2 {
            return t;
        }
    }
    // Narrower than two consecutive 1…9 steps: the coarsest round linear
    // step (5, 2, 1, 0.5, 0.2, 0.1 × 10^k, 10^k ≤ hi − lo) that puts two
    // ticks inside; the last always does, being at most half the range.
    let k = (hi - lo).log10().floor() as i32;
    for m in [5.0, 2.0, 1.0, 0.5, 0.2, 0.1] {
        let step: f64 = format!("{m}e{k}").parse().expect("a decimal literal");
        let (first, last) = ((lo / step).ceil() as i64, (hi / step).floor() as i64);
        let t: Vec<f64> = (first..=last)
            .map(|i| i as f64 * step)
            .filter(|v| (lo..=hi).contains(v))
            .collect();
        if t.len() >= 2 {
            return t;
        }
    }
    vec![lo, hi]
}

/// Light grid lines on a log axis: 1…9 × 10^e inside `[lo, hi]` that are not
/// labelled ticks.
pub(crate) fn log_grid(lo: f64, hi: f64, ticks: &[f64]) -> Vec<f64> {
    log_candidates(lo, hi, &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0])
        .into_iter()
        .filter(|v| !ticks.contains(v))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_read_naturally() {
        assert_eq!(tick(0.01), "0.01");
        assert_eq!(tick(2.0), "2");
        assert_eq!(tick(1e-5), "1e-5");
    }

    /// Ranges a bench run gives: all below 1 s, within one decade, across
    /// many decades, and very narrow.
    #[test]
    fn log_ticks_label_at_least_two_values_whatever_the_range() {
        // Decades when two or more fall inside.
        assert_eq!(log_ticks(0.004, 2.0), vec![0.01, 0.1, 1.0]);
        // Sub-second, inside one decade: 1-2-5 steps.
        assert_eq!(log_ticks(0.03, 0.3), vec![0.05, 0.1, 0.2]);
        assert_eq!(log_ticks(0.12, 0.9), vec![0.2, 0.5]);
        // Less than a 1-2-5 step apart: 1…9 steps.
        assert_eq!(log_ticks(0.21, 0.45), vec![0.3, 0.4]);
        // Narrower still: round linear steps.
        let t = log_ticks(0.51, 0.58); // 0.52 … 0.58 by 0.02
        assert!(
            (3..=4).contains(&t.len()) && (t[1] - t[0] - 0.02).abs() < 1e-12,
            "{t:?}"
        );
        let narrow = log_ticks(0.512, 0.518);
        assert!(narrow.len() >= 2, "{narrow:?}");
        assert!(narrow.iter().all(|v| (0.512..=0.518).contains(v)));
        // Many decades are thinned to at most MAX_LOG_TICKS, still decades.
        let wide = log_ticks(1e-9, 1e9);
        assert!(wide.len() >= 2 && wide.len() <= MAX_LOG_TICKS, "{wide:?}");
        assert!(
            wide.iter()
                .all(|v| (v.log10() - v.log10().round()).abs() < 1e-12)
        );
        // Every range from the plot's padded data: ≥ 2 ticks inside, ascending.
        for k in 0..400 {
            let lo = 10f64.powf(-6.0 + 0.023 * f64::from(k));
            for ratio in [1.01, 1.3, AXIS_PAD_FACTOR * AXIS_PAD_FACTOR, 7.0, 40.0] {
                let t = log_ticks(lo, lo * ratio);
                assert!(t.len() >= 2, "{lo} x{ratio}: {t:?}");
                assert!(t.windows(2).all(|w| w[0] < w[1]), "{t:?}");
                assert!(t.iter().all(|v| (lo..=lo * ratio).contains(v)), "{t:?}");
            }
        }
    }

    #[test]
    fn light_grid_lines_skip_the_labelled_ticks() {
        let ticks = log_ticks(0.004, 2.0);
        let grid = log_grid(0.004, 2.0, &ticks);
        // 0.004…0.009, 0.01…0.09, 0.1…0.9, 1, 2, less the three decades.
        assert_eq!(grid.len(), 6 + 9 + 9 + 2 - 3);
        assert!(grid.iter().all(|v| !ticks.contains(v)));
    }
}
