//! The amplitude spectrum of a recorded wheel load (`vertical_force_n` of
//! `/contact/wheelset_1/left`), its peaks labelled with their frequencies,
//! as an SVG (or PNG) chart with a logarithmic amplitude axis; the peaks are also
//! printed.
//!
//! Run (docs/vehicles.md):
//!
//! ```text
//! trackdyn run scenarios/quarter_car_80kmh_coupled.json -o quarter_car.mcap
//! cargo run --release --example wheel_force_spectrum -- quarter_car.mcap docs/figures/quarter_car_wheel_force_spectrum.svg
//! ```

use prost::Message;
use trackdyn::plot::{Chart, Format, Marker, Series};
use trackdyn::record::schemas::WheelRailContact;
use trackdyn::study::spectrum::Spectrum;

/// Highest frequency shown [Hz].
const MAX_HZ: f64 = 200.0;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (Some(recording), Some(out)) = (args.get(1), args.get(2)) else {
        eprintln!("usage: wheel_force_spectrum REC.mcap OUT.svg");
        std::process::exit(2);
    };
    let bytes = std::fs::read(recording).expect("the recording is readable");
    let topic = "/contact/wheelset_1/left";
    let mut times_ns = Vec::new();
    let mut q = Vec::new();
    for m in mcap::MessageStream::new(&bytes).expect("an MCAP file") {
        let m = m.expect("a readable message");
        if m.channel.topic == topic {
            times_ns.push(m.log_time);
            q.push(
                WheelRailContact::decode(m.data.as_ref())
                    .expect("a WheelRailContact")
                    .vertical_force_n,
            );
        }
    }
    assert!(q.len() > 2, "{recording}: no {topic} messages");
    let rate_hz = 1e9 * (q.len() - 1) as f64 / (times_ns[q.len() - 1] - times_ns[0]) as f64;
    let spectrum = Spectrum::of(&q, rate_hz, MAX_HZ);
    let peaks = spectrum.peaks(5.0, MAX_HZ, 5.0);
    let largest = peaks.first().map_or(0.0, |p| p.amplitude);
    let shown: Vec<_> = peaks
        .iter()
        .filter(|p| p.amplitude > 0.01 * largest)
        .collect();
    let duration_s = (q.len() - 1) as f64 / rate_hz;
    println!(
        "{recording}: {topic} vertical_force_n, {} samples at {rate_hz:.0} Hz ({duration_s:.3} s), bins {:.3} Hz apart",
        q.len(),
        rate_hz / q.len() as f64
    );
    for p in &shown {
        println!("peak {:8.3} Hz  {:10.3} N", p.frequency_hz, p.amplitude);
    }
    let chart = Chart {
        title: format!(
            "Wheel load spectrum, {} ({duration_s:.1} s, Hann window)",
            std::path::Path::new(recording)
                .file_stem()
                .map_or_else(|| recording.clone(), |s| s.to_string_lossy().into_owned())
        ),
        x_label: "frequency f [Hz]".into(),
        y_label: "amplitude of the vertical wheel force Q [N]".into(),
        log_y: true,
        series: vec![Series {
            name: "wheelset_1 left wheel".into(),
            x: spectrum.frequency_hz.clone(),
            y: spectrum.amplitude.clone(),
        }],
        markers: shown
            .iter()
            .map(|p| Marker {
                x: p.frequency_hz,
                y: p.amplitude,
                label: format!("{:.1} Hz", p.frequency_hz),
                series: 0,
            })
            .collect(),
        ..Default::default()
    };
    // SVG or PNG by the file's extension.
    let format = Format::of_path(std::path::Path::new(out)).unwrap_or_else(|e| {
        eprintln!("{out}: {e}");
        std::process::exit(2);
    });
    let encoded = chart.encode(format).expect("the chart renders");
    std::fs::write(out, encoded).expect("the chart is written");
    println!("wrote {out}");
}
