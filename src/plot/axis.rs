//! An axis's ticks: round positions covering a range, and their labels in
//! one format (one number of decimals, or one power of ten).

/// Round tick positions covering `[lo, hi]`, about `target` of them, and
/// the step between them.
pub(super) fn linear_ticks(lo: f64, hi: f64, target: usize) -> (Vec<f64>, f64) {
    let span = (hi - lo).max(f64::MIN_POSITIVE);
    let raw = span / target as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| span / s <= target as f64)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    // Round each tick to the step's decimals so 3 × 0.2 prints as 0.6.
    let decimals = (-step.log10().floor()).max(0.0) as usize + 1;
    let ticks = (first..=last)
        .map(|k| {
            format!("{:.*}", decimals, k as f64 * step)
                .parse()
                .unwrap_or(k as f64 * step)
        })
        .collect();
    (ticks, step)
}

/// The labels of one axis' ticks, all in one format: plain decimals with
/// as many places as the step needs (0.5, 1.0, 1.5), or, for axes whose
/// values are very large or small, one power of ten for all (2.5e4, 5.0e4).
pub(super) fn tick_labels(ticks: &[f64], step: f64) -> Vec<String> {
    let largest = ticks.iter().fold(0.0f64, |m, t| m.max(t.abs()));
    let places = |step: f64| {
        let s = format!("{step:.6}");
        let s = s.trim_end_matches('0');
        s.split_once('.').map_or(0, |(_, d)| d.len())
    };
    if largest >= 1e5 || (largest > 0.0 && largest < 1e-2) {
        // Engineering notation, so that the mantissas are whole numbers
        // as often as can be (40e3, 60e3 rather than 0.4e5, 0.6e5).
        let exponent = 3 * (largest.log10() / 3.0).floor() as i32;
        let scale = 10f64.powi(exponent);
        let d = places(step / scale);
        ticks
            .iter()
            .map(|t| {
                if *t == 0.0 {
                    "0".to_owned()
                } else {
                    format!("{:.d$}e{exponent}", t / scale)
                }
            })
            .collect()
    } else {
        let d = places(step);
        ticks
            .iter()
            .map(|t| {
                let s = format!("{t:.d$}");
                // No "-0.0" for the tick at zero.
                if s.trim_start_matches('-')
                    .chars()
                    .all(|c| c == '0' || c == '.')
                {
                    s.trim_start_matches('-').to_owned()
                } else {
                    s
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_axis_labels_its_ticks_in_one_format() {
        let (ticks, step) = linear_ticks(0.0, 1.0, 5);
        assert_eq!(ticks, vec![0.0, 0.2, 0.4, 0.6, 0.8, 1.0]);
        assert_eq!(
            tick_labels(&ticks, step),
            ["0.0", "0.2", "0.4", "0.6", "0.8", "1.0"]
        );
        let (ticks, step) = linear_ticks(10.0, 2000.0, 8);
        assert_eq!(
            tick_labels(&ticks, step),
            ["250", "500", "750", "1000", "1250", "1500", "1750", "2000"]
        );
        // Large values share one power of ten (a multiple of three).
        let (ticks, step) = linear_ticks(40_000.0, 160_000.0, 6);
        assert_eq!(
            tick_labels(&ticks, step),
            ["40e3", "60e3", "80e3", "100e3", "120e3", "140e3", "160e3"]
        );
        let (ticks, step) = linear_ticks(-0.5, 0.5, 4);
        assert_eq!(
            tick_labels(&ticks, step),
            ["-0.50", "-0.25", "0.00", "0.25", "0.50"]
        );
    }
}
