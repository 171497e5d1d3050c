//! Measured irregularities read from a CSV file (`s` and both rails'
//! vertical and lateral offsets), interpolated by cubic Hermite segments.

use super::*;

/// Measured irregularities: per rail, vertical and lateral, at increasing
/// `s`, interpolated by cubic Hermite segments with finite-difference
/// slopes.
#[derive(Debug, Clone, PartialEq)]
pub struct Measured {
    s_m: Vec<f64>,
    /// `[vertical_left, vertical_right, lateral_left, lateral_right]` per row.
    values_m: Vec<[f64; 4]>,
    slopes: Vec<[f64; 4]>,
}

/// The header of a measured file.
pub const MEASURED_HEADER: [&str; 5] = [
    "s_m",
    "vertical_left_m",
    "vertical_right_m",
    "lateral_left_m",
    "lateral_right_m",
];

impl Measured {
    /// Reads the CSV text of a measured file. The error says where (`line
    /// N`) and what is wrong.
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let Some((_, header)) = lines.next() else {
            return Err("empty file: needs the header and at least two rows".into());
        };
        let names: Vec<&str> = header.split(',').map(str::trim).collect();
        if names != MEASURED_HEADER {
            return Err(format!(
                "line 1: the header must be `{}`",
                MEASURED_HEADER.join(",")
            ));
        }
        let (mut s_m, mut values_m) = (Vec::new(), Vec::new());
        for (n, line) in lines {
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            if fields.len() != 5 {
                return Err(format!(
                    "line {}: {} fields, must be 5",
                    n + 1,
                    fields.len()
                ));
            }
            let mut row = [0.0; 5];
            for (k, f) in fields.iter().enumerate() {
                row[k] = f
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| {
                        format!(
                            "line {}: {} = \"{f}\": must be a finite number",
                            n + 1,
                            MEASURED_HEADER[k]
                        )
                    })?;
            }
            if let Some(&prev) = s_m.last() {
                if row[0] <= prev {
                    return Err(format!(
                        "line {}: s_m = {}: must increase (previous row {prev})",
                        n + 1,
                        row[0]
                    ));
                }
            }
            s_m.push(row[0]);
            values_m.push([row[1], row[2], row[3], row[4]]);
        }
        if s_m.len() < 2 {
            return Err("needs at least two rows".into());
        }
        let n = s_m.len();
        let slopes = (0..n)
            .map(|i| {
                let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
                std::array::from_fn(|c| (values_m[b][c] - values_m[a][c]) / (s_m[b] - s_m[a]))
            })
            .collect();
        Ok(Self {
            s_m,
            values_m,
            slopes,
        })
    }

    /// The range of `s` it covers [m].
    pub fn range_m(&self) -> (f64, f64) {
        (self.s_m[0], self.s_m[self.s_m.len() - 1])
    }

    /// Values and slopes at `s_m` (clamped to the file's range).
    pub fn at(&self, s_m: f64) -> ([f64; 4], [f64; 4]) {
        let n = self.s_m.len();
        let k = self.s_m.partition_point(|&x| x <= s_m).clamp(1, n - 1) - 1;
        hermite(
            self.s_m[k],
            self.s_m[k + 1],
            &self.values_m[k],
            &self.values_m[k + 1],
            &self.slopes[k],
            &self.slopes[k + 1],
            s_m.clamp(self.s_m[0], self.s_m[n - 1]),
        )
    }
}
