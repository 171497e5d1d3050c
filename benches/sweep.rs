//! A sweep's bookkeeping at scale (issue 16's target: expanding and
//! tabulating a 10,000-variant sweep under 1 s): expanding the sweep;
//! tabulating 10,000 run summaries of 140 KPIs each, read from their bytes,
//! into the CSV, Parquet and JSON-lines tables; and `trackdyn
//! sweep-collect` on a directory of such a sweep (the binary as a process:
//! the manifest and 10,000 `runs/<id>.json` read, the three tables
//! written).
//!
//! The directory is written once, to a temporary folder, or to
//! `TRACKDYN_SWEEP_BENCH_DIR` (kept there, for comparing two builds'
//! tables: `trackdyn sweep-collect DIR` with each, then `cmp` the files).

use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use serde_json::{json, Value};
use trackdyn::study::table::{KpiNames, Row, Summary, Table};
use trackdyn::study::{SweepSpec, Variant};

fn spec() -> SweepSpec {
    let speeds: Vec<Value> = (0..100).map(|k| json!(10.0 + 0.2 * k as f64)).collect();
    let frictions: Vec<Value> = (0..100).map(|k| json!(0.2 + 0.003 * k as f64)).collect();
    SweepSpec::parse(
        &json!({
            "base": "b.json",
            "mode": "grid",
            "axes": [
                {"field": "run.speed_m_s", "values": speeds},
                {"field": "contact.friction", "values": frictions}
            ]
        })
        .to_string(),
    )
    .unwrap()
}

/// Variant `i`'s `runs/<id>.json` as `trackdyn sweep` writes it (pretty
/// JSON), `None` for a run still pending: the turnout run's 140 or so
/// KPIs, some null; every 97th run failed, every 101st pending.
fn summary_file(i: usize, id: &str, names: &[String]) -> Option<Vec<u8>> {
    if i % 101 == 7 {
        return None;
    }
    let summary = if i % 97 == 3 {
        json!({"id": id, "status": "unstable",
            "error": "the state became non-finite, at t = 1.5 s (\"x\")"})
    } else {
        let kpis: serde_json::Map<String, Value> = names
            .iter()
            .enumerate()
            .map(|(k, n)| {
                let v = if (i + k).is_multiple_of(211) {
                    Value::Null
                } else {
                    json!(1e4 + (i * 131 + k) as f64 * 0.37)
                };
                (n.clone(), v)
            })
            .collect();
        json!({
            "id": id, "status": "ok", "simulated_time_s": 4.3,
            "wall_time_s": 2.5 + i as f64 * 1e-4, "real_time_factor": 1.7,
            "setup_time_s": 0.01, "steps": 43000, "dofs": 2625, "messages": 1234,
            "output": format!("{id}.mcap"), "kpi_names": names, "kpis": kpis,
        })
    };
    let mut text = serde_json::to_vec_pretty(&summary).unwrap();
    text.push(b'\n');
    Some(text)
}

/// Writes the sweep's directory as `trackdyn sweep` leaves it (the
/// manifest `sweep.json`, `runs/<id>.json`).
fn write_dir(dir: &Path, spec: &SweepSpec, variants: &[Variant], files: &[Option<Vec<u8>>]) {
    std::fs::create_dir_all(dir.join("runs")).unwrap();
    let list: Vec<Value> = variants
        .iter()
        .map(|v| {
            json!({
                "id": v.id,
                "values": v.values.iter().map(|(f, x)| json!([f, x])).collect::<Vec<_>>(),
                "scenario_fnv1a64": "0000000000000000",
            })
        })
        .collect();
    let manifest = json!({
        "sweep_file": "sweep.json", "sweep": spec, "base_scenario": "b.json",
        "columns": spec.columns(), "variants": list,
    });
    std::fs::write(
        dir.join("sweep.json"),
        serde_json::to_vec_pretty(&manifest).unwrap(),
    )
    .unwrap();
    for (v, file) in variants.iter().zip(files) {
        if let Some(bytes) = file {
            std::fs::write(dir.join("runs").join(format!("{}.json", v.id)), bytes).unwrap();
        }
    }
}

fn bench(c: &mut Criterion) {
    let spec = spec();
    c.bench_function("expand 10,000 variants", |b| {
        b.iter(|| std::hint::black_box(spec.expand()))
    });
    let variants = spec.expand();
    let names: Vec<String> = (0..140)
        .map(|k| format!("wheelset_{}.kpi_{k}_n", k % 4))
        .collect();
    let files: Vec<Option<Vec<u8>>> = variants
        .iter()
        .enumerate()
        .map(|(i, v)| summary_file(i, &v.id, &names))
        .collect();
    let columns = spec.columns();
    c.bench_function(
        "tabulate 10,000 run summaries (read from bytes) to CSV, Parquet and JSON lines",
        |b| {
            b.iter(|| {
                let mut kpi_names = KpiNames::default();
                let rows: Vec<Row> = variants
                    .iter()
                    .zip(&files)
                    .map(|(v, file)| {
                        let summary = file
                            .as_ref()
                            .and_then(|bytes| Summary::parse(bytes, &mut kpi_names));
                        Row {
                            id: v.id.clone(),
                            status: summary
                                .as_ref()
                                .map_or_else(|| "pending".into(), |s| s.status.clone()),
                            values: v.values.clone(),
                            summary,
                        }
                    })
                    .collect();
                let t = Table::build(&columns, &rows, &kpi_names);
                std::hint::black_box((t.to_csv(), t.to_parquet().unwrap(), t.to_json_lines()))
            })
        },
    );
    let kept = std::env::var_os("TRACKDYN_SWEEP_BENCH_DIR");
    let temporary = tempfile::tempdir().unwrap();
    let dir = kept
        .as_ref()
        .map_or_else(|| temporary.path().to_owned(), Into::into);
    write_dir(&dir, &spec, &variants, &files);
    let bin = env!("CARGO_BIN_EXE_trackdyn");
    c.bench_function(
        "trackdyn sweep-collect of a 10,000-variant sweep (files read and written)",
        |b| {
            b.iter(|| {
                let out = std::process::Command::new(bin)
                    .arg("sweep-collect")
                    .arg(&dir)
                    .output()
                    .unwrap();
                assert!(out.status.success(), "{out:?}");
            })
        },
    );
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);
