//! Amplitude spectra of sampled signals, such as a recorded wheel load, and
//! their peaks.
//!
//! The spectrum is the discrete Fourier transform of the signal with its
//! mean removed and a Hann window, scaled so that a sine of amplitude `A`
//! at a bin's frequency shows `A` there (the window's coherent gain, 1/2,
//! divided out). A peak's frequency is refined by a parabola through the
//! logarithms of its bin and its neighbours (exact for a Gaussian lobe,
//! within a few hundredths of a bin for the Hann window's).

use std::f64::consts::PI;

/// A one-sided amplitude spectrum.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Frequency of each bin [Hz], from the first non-zero one.
    pub frequency_hz: Vec<f64>,
    /// Amplitude at each bin, in the signal's unit.
    pub amplitude: Vec<f64>,
}

/// A local maximum of a spectrum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// Its frequency, refined between bins [Hz].
    pub frequency_hz: f64,
    /// The amplitude of its bin.
    pub amplitude: f64,
}

impl Spectrum {
    /// The spectrum of `samples` taken at `rate_hz`, up to `max_hz` (at most
    /// the Nyquist frequency). Its bins are `rate_hz / N` apart.
    pub fn of(samples: &[f64], rate_hz: f64, max_hz: f64) -> Self {
        let n = samples.len();
        if n < 2 {
            return Self {
                frequency_hz: Vec::new(),
                amplitude: Vec::new(),
            };
        }
        let mean = samples.iter().sum::<f64>() / n as f64;
        let windowed: Vec<f64> = samples
            .iter()
            .enumerate()
            .map(|(j, v)| (v - mean) * (0.5 - 0.5 * (2.0 * PI * j as f64 / n as f64).cos()))
            .collect();
        let resolution_hz = rate_hz / n as f64;
        let bins = ((max_hz.min(0.5 * rate_hz) / resolution_hz).floor() as usize).min(n / 2);
        let mut frequency_hz = Vec::with_capacity(bins);
        let mut amplitude = Vec::with_capacity(bins);
        for k in 1..=bins {
            let (mut re, mut im) = (0.0, 0.0);
            for (j, v) in windowed.iter().enumerate() {
                // The phase reduced modulo 2π exactly, in integers.
                let arg = 2.0 * PI * ((k * j) % n) as f64 / n as f64;
                re += v * arg.cos();
                im -= v * arg.sin();
            }
            frequency_hz.push(k as f64 * resolution_hz);
            // One-sided (×2), the Hann window's coherent gain (×2).
            amplitude.push(4.0 * re.hypot(im) / n as f64);
        }
        Self {
            frequency_hz,
            amplitude,
        }
    }

    /// The local maxima between `from_hz` and `to_hz` that exceed every
    /// other bin within `half_width_hz` of them, largest first.
    pub fn peaks(&self, from_hz: f64, to_hz: f64, half_width_hz: f64) -> Vec<Peak> {
        let a = &self.amplitude;
        let f = &self.frequency_hz;
        let mut out: Vec<Peak> = (1..a.len().saturating_sub(1))
            .filter(|&k| f[k] >= from_hz && f[k] <= to_hz)
            .filter(|&k| {
                (0..a.len())
                    .filter(|&j| j != k && (f[j] - f[k]).abs() <= half_width_hz)
                    .all(|j| a[j] < a[k])
            })
            .map(|k| {
                let (l, c, r) = (a[k - 1].ln(), a[k].ln(), a[k + 1].ln());
                let denominator = l - 2.0 * c + r;
                let shift = if denominator < 0.0 {
                    (0.5 * (l - r) / denominator).clamp(-0.5, 0.5)
                } else {
                    0.0
                };
                Peak {
                    frequency_hz: f[k] + shift * (f[1] - f[0]),
                    amplitude: a[k],
                }
            })
            .collect();
        out.sort_by(|p, q| q.amplitude.total_cmp(&p.amplitude));
        out
    }

    /// The median amplitude between `from_hz` and `to_hz` (the spectrum's
    /// floor there), 0 without bins.
    pub fn median_amplitude(&self, from_hz: f64, to_hz: f64) -> f64 {
        let mut band: Vec<f64> = self
            .frequency_hz
            .iter()
            .zip(&self.amplitude)
            .filter(|(f, _)| **f >= from_hz && **f <= to_hz)
            .map(|(_, a)| *a)
            .collect();
        if band.is_empty() {
            return 0.0;
        }
        band.sort_by(f64::total_cmp);
        band[band.len() / 2]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::SplitMix64;

    #[test]
    fn a_tone_and_its_harmonic_are_found_with_their_amplitudes() {
        // 37.04 Hz (80 km/h over 0.6 m sleepers) of 1000 and its harmonic
        // of 300, on noise of 30 rms, 4 s at 1000 Hz: bins 0.25 Hz apart.
        let rate = 1000.0;
        let f0 = 80.0 / 3.6 / 0.6;
        let mut rng = SplitMix64::new(7);
        let x: Vec<f64> = (0..4000)
            .map(|j| {
                let t = j as f64 / rate;
                5e4 + 1000.0 * (2.0 * PI * f0 * t).sin()
                    + 300.0 * (2.0 * PI * 2.0 * f0 * t + 1.0).sin()
                    + 30.0 * (2.0 * rng.next_f64() - 1.0) * 3f64.sqrt()
            })
            .collect();
        let s = Spectrum::of(&x, rate, 200.0);
        assert_eq!(s.frequency_hz.len(), 800);
        assert!((s.frequency_hz[0] - 0.25).abs() < 1e-12);
        let peaks = s.peaks(5.0, 200.0, 5.0);
        // The refined frequencies within a tenth of a bin; the amplitudes
        // within the Hann window's scalloping loss off a bin centre (15 %
        // at half a bin; 37.04 Hz is 0.16 bin from one).
        assert!((peaks[0].frequency_hz - f0).abs() < 0.025, "{peaks:?}");
        assert!((peaks[0].amplitude - 1000.0).abs() < 100.0, "{peaks:?}");
        assert!(
            (peaks[1].frequency_hz - 2.0 * f0).abs() < 0.025,
            "{peaks:?}"
        );
        assert!((peaks[1].amplitude - 300.0).abs() < 45.0, "{peaks:?}");
        // The noise floor: 30 rms spread over 2000 bins.
        assert!(s.median_amplitude(100.0, 200.0) < 10.0);
    }

    #[test]
    fn too_few_samples_give_an_empty_spectrum() {
        assert!(Spectrum::of(&[1.0], 1000.0, 100.0).amplitude.is_empty());
    }
}
