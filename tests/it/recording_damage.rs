//! Truncated and corrupt recordings given to `inspect` and `compare`: a
//! clear error, or a warning saying how much was read, never a panic.
//! Includes a deterministic property test over many random damages (the
//! `cargo fuzz` target under fuzz/ does the same without a bound).

use std::io::Cursor;
use std::process::Command;

use crate::sample::{self, SampleSpec, TrackTopics};
use crate::util::{assert_refused_with_one_line, Rng, BIN};
use trackdyn::record::compare::{self, RecordingData};
use trackdyn::record::read::{self, ReadError};
use trackdyn::record::McapRecorder;

/// A small recording with many chunks (4 kB each) and every kind of record.
fn recording() -> Vec<u8> {
    let spec = SampleSpec {
        sleepers: 10,
        sleeper_ids: vec![1, 5],
        track: TrackTopics::Both,
        rate_hz: 1000,
        viz: true,
    };
    let mut rec = McapRecorder::builder()
        .chunk_size_bytes(4 * 1024)
        .scenario_json(r#"{"name":"damage"}"#)
        .scenario_file("damage.json", &b"{}"[..])
        .create(Cursor::new(Vec::new()))
        .unwrap();
    sample::record(&spec, &mut rec, 40).unwrap();
    rec.finish().unwrap().0.into_inner()
}

fn everything(_: &str) -> bool {
    true
}

/// Total numeric values per topic, to tell whether data changed.
fn fingerprint(d: &RecordingData) -> Vec<(String, usize, u64)> {
    d.topics
        .iter()
        .map(|(name, t)| {
            let sum: u64 = t
                .fields
                .values()
                .flat_map(|f| f.values.iter())
                .fold(0u64, |h, v| h.rotate_left(5) ^ v.to_bits());
            (name.clone(), t.log_time_ns.len(), sum)
        })
        .collect()
}

/// Both readers on `bytes`: never a panic; returns what each said.
fn read_both(
    bytes: &[u8],
) -> (
    Result<read::RecordingInfo, ReadError>,
    Result<RecordingData, ReadError>,
) {
    (
        read::inspect(Cursor::new(bytes)),
        compare::load(bytes, &everything),
    )
}

#[test]
fn the_intact_recording_reads_from_its_summary_without_damage() {
    let bytes = recording();
    let info = read::inspect(Cursor::new(&bytes)).unwrap();
    assert!(info.from_summary && info.damage.is_none() && info.summary_problem.is_none());
    assert!(info.chunk_count > 10, "{} chunks", info.chunk_count);
    let data = compare::load(&bytes, &everything).unwrap();
    assert!(data.damage.is_none());
    let total: usize = data.topics.values().map(|t| t.log_time_ns.len()).sum();
    assert_eq!(total as u64, info.message_count);
    // The scan that replaces a damaged summary finds the same.
    let mut scanned = read::inspect(Cursor::new(&bytes[..bytes.len() - 1])).unwrap();
    assert!(!scanned.from_summary && scanned.damage.is_none());
    assert_eq!(scanned.message_count, info.message_count);
    assert_eq!(scanned.chunk_count, info.chunk_count);
    assert_eq!(scanned.metadata, info.metadata);
    scanned.topics.iter_mut().for_each(|_| {});
    let counts = |i: &read::RecordingInfo| {
        i.topics
            .iter()
            .map(|t| (t.topic.clone(), t.message_count))
            .collect::<Vec<_>>()
    };
    assert_eq!(counts(&scanned), counts(&info));
}

#[test]
fn truncated_at_many_offsets_reads_what_lies_before_the_damage() {
    let bytes = recording();
    let total = read::inspect(Cursor::new(&bytes)).unwrap().message_count;
    let mut offsets: Vec<usize> = (0..64).collect();
    offsets.extend((64..bytes.len()).step_by(bytes.len() / 400));
    offsets.extend(bytes.len() - 64..bytes.len());
    let mut previous = 0;
    let mut damaged = 0;
    for &cut in &offsets {
        let part = &bytes[..cut];
        let (info, data) = read_both(part);
        match (info, data) {
            (Ok(info), Ok(data)) => {
                // Without its end the summary cannot be trusted: scanned.
                assert!(!info.from_summary, "cut at {cut}");
                let read: usize = data.topics.values().map(|t| t.log_time_ns.len()).sum();
                assert_eq!(read as u64, info.message_count, "cut at {cut}");
                assert!(info.message_count <= total);
                // More of the file never reads less.
                assert!(
                    info.message_count >= previous,
                    "cut at {cut}: {} < {previous}",
                    info.message_count
                );
                previous = info.message_count;
                match &info.damage {
                    Some(d) => {
                        damaged += 1;
                        assert_eq!(d.messages_read, info.message_count);
                        assert_eq!(Some(d), data.damage.as_ref());
                    }
                    // Cut inside the summary section: every message is there.
                    None => assert_eq!(info.message_count, total, "cut at {cut}"),
                }
            }
            (Err(a), Err(_)) => {
                // Only a file too short to hold anything is unreadable.
                assert!(cut < 200, "cut at {cut}: {a}");
            }
            (a, b) => panic!(
                "cut at {cut}: inspect {:?} but compare {:?}",
                a.is_ok(),
                b.is_ok()
            ),
        }
    }
    assert!(damaged > 300, "{damaged} damaged readings");
    assert_eq!(previous, total);
}

/// A run killed after a chunk is complete, while it writes that chunk's
/// message indexes or before it begins the next chunk, leaves a file that
/// ends in or after those indexes: read as a chunk still being written,
/// like a file killed inside a chunk, with every message of the whole
/// chunks (on a busy machine the kill test met this state three times in
/// 25 runs).
#[test]
fn a_file_ending_between_chunks_reads_as_one_being_written() {
    let bytes = recording();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    // The third chunk (the first may hold only schemas and channels).
    let (third, fourth) = (&summary.chunk_indexes[2], &summary.chunk_indexes[3]);
    let chunk_end = (third.chunk_start_offset + third.chunk_length) as usize;
    let indexes_end = chunk_end + third.message_index_length as usize;
    // The fourth chunk begins where the third's indexes end.
    assert_eq!(indexes_end as u64, fourth.chunk_start_offset);
    for cut in [chunk_end, chunk_end + 5, indexes_end - 1, indexes_end] {
        let info = read::inspect(Cursor::new(&bytes[..cut])).unwrap();
        let damage = info.damage.as_ref().expect("damaged");
        assert!(
            damage.reason.contains("chunk 3 was complete")
                && damage.reason.contains("still being written"),
            "cut at {cut}: {}",
            damage.reason
        );
        assert_eq!(info.chunk_count, 3, "cut at {cut}");
        assert!(info.message_count > 0, "cut at {cut}");
    }
    // Inside the third chunk's record (a copy cut short: its length is
    // written): two chunks complete, the third the one being written.
    let inside = read::inspect(Cursor::new(&bytes[..chunk_end - 30])).unwrap();
    assert_eq!(inside.chunk_count, 2);
    assert!(inside
        .damage
        .unwrap()
        .reason
        .contains("chunk 2 was complete; its message indexes or chunk 3"));
}

#[test]
fn flipped_bytes_are_detected_or_harmless() {
    let bytes = recording();
    let original = fingerprint(&compare::load(&bytes, &everything).unwrap());
    let info = read::inspect(Cursor::new(&bytes)).unwrap();
    let mut detected = 0;
    for position in (0..bytes.len())
        .step_by(bytes.len() / 600)
        .chain(bytes.len() - 100..bytes.len())
    {
        for mask in [0x01u8, 0x80, 0xff] {
            let mut damaged = bytes.clone();
            damaged[position] ^= mask;
            let (inspected, loaded) = read_both(&damaged);
            if let Ok(i) = &inspected {
                if i.from_summary {
                    // The summary's CRC held: it is the original summary.
                    assert_eq!(i.topics, info.topics, "flip at {position}");
                    assert_eq!(i.message_count, info.message_count);
                }
            }
            match loaded {
                Ok(d) if d.damage.is_none() => {
                    // Undetected by the scan: the data must be untouched (the
                    // byte was in the summary, an index or a header string).
                    assert_eq!(
                        fingerprint(&d),
                        original,
                        "flip {mask:#x} at {position} changed the data unnoticed"
                    );
                }
                _ => detected += 1,
            }
        }
    }
    assert!(detected > 1000, "{detected} detected");
}

/// Applies 1–4 random damages: truncation, flipped bits, overwritten or
/// inserted or deleted runs, a copied slice, a length field set huge.
fn mutate(rng: &mut Rng, bytes: &mut Vec<u8>) {
    for _ in 0..1 + rng.below(4) {
        let n = bytes.len();
        if n == 0 {
            return;
        }
        match rng.below(7) {
            0 => bytes.truncate(rng.below(n)),
            1 => {
                let i = rng.below(n);
                bytes[i] ^= 1 << rng.below(8);
            }
            2 => {
                let i = rng.below(n);
                for b in bytes.iter_mut().skip(i).take(1 + rng.below(32)) {
                    *b = rng.next_u64() as u8;
                }
            }
            3 => {
                let i = rng.below(n);
                let run: Vec<u8> = (0..1 + rng.below(16))
                    .map(|_| rng.next_u64() as u8)
                    .collect();
                bytes.splice(i..i, run);
            }
            4 => {
                let i = rng.below(n);
                let end = (i + 1 + rng.below(64)).min(n);
                bytes.drain(i..end);
            }
            5 => {
                let (a, b) = (rng.below(n), rng.below(n));
                let len = (1 + rng.below(256)).min(n - a.max(b));
                let slice = bytes[a..a + len].to_vec();
                bytes[b..b + len].copy_from_slice(&slice);
            }
            _ => {
                // A huge record length or offset: 8 bytes of 0xff.
                let i = rng.below(n);
                for b in bytes.iter_mut().skip(i).take(8) {
                    *b = 0xff;
                }
            }
        }
    }
}

#[test]
fn property_random_damage_never_panics_and_stays_consistent() {
    let bytes = recording();
    let mut rng = Rng(0x7e57_da7a_5eed_0001);
    let cases = 3000;
    let mut outcomes = [0usize; 3];
    for case in 0..cases {
        let mut damaged = bytes.clone();
        mutate(&mut rng, &mut damaged);
        let (inspected, loaded) = read_both(&damaged);
        match (&inspected, &loaded) {
            (Ok(i), Ok(d)) => {
                outcomes[usize::from(i.damage.is_some() || d.damage.is_some())] += 1;
                if !i.from_summary {
                    // Scanned: inspect counted what compare decoded, or more
                    // where some messages did not decode.
                    let read: u64 = d
                        .topics
                        .values()
                        .map(|t| t.log_time_ns.len() as u64 + t.undecodable)
                        .sum();
                    assert!(read <= i.message_count, "case {case}");
                }
            }
            _ => outcomes[2] += 1,
        }
    }
    // Each kind of outcome occurs: intact reads, partial reads, refusals.
    assert!(outcomes.iter().all(|&n| n > 0), "{outcomes:?}");
}

#[test]
fn property_random_bytes_after_the_magic_never_panic() {
    let mut rng = Rng(0x00c0_ffee_0000_0002);
    for _ in 0..2000 {
        let mut bytes = mcap::MAGIC.to_vec();
        let n = rng.below(600);
        bytes.extend((0..n).map(|_| rng.next_u64() as u8));
        if rng.below(2) == 0 {
            bytes.extend_from_slice(mcap::MAGIC);
        }
        let _ = read_both(&bytes);
    }
}

fn trackdyn(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_trackdyn"))
        .args(args)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn the_cli_names_the_file_and_what_is_wrong() {
    let dir = tempfile::tempdir().unwrap();
    let bytes = recording();
    let path = |n: &str| dir.path().join(n).to_str().unwrap().to_owned();
    std::fs::write(path("good.mcap"), &bytes).unwrap();
    std::fs::write(path("half.mcap"), &bytes[..bytes.len() / 2]).unwrap();
    std::fs::write(path("tiny.mcap"), &bytes[..5]).unwrap();
    std::fs::write(path("text.mcap"), b"{\"not\": \"mcap\"}").unwrap();
    std::fs::write(path("empty.mcap"), b"").unwrap();

    // Bad input: exit 2, one line naming the file and what is wrong.
    for (name, what) in [
        ("tiny.mcap", "not an MCAP file"),
        ("text.mcap", "not an MCAP file"),
        ("empty.mcap", "not an MCAP file"),
        ("missing.mcap", "cannot open"),
    ] {
        let out = Command::new(BIN)
            .args(["inspect", &path(name)])
            .output()
            .unwrap();
        assert_refused_with_one_line(&out, &[&path(name), what]);
        let (code, _, err) = trackdyn(&["compare", &path("good.mcap"), &path(name)]);
        assert_eq!(code, 2, "{name}: {err}");
        assert!(
            err.starts_with("error: ") && err.contains(&path(name)) && err.contains(what),
            "{err}"
        );
    }
    // Half a file: what lies before the damage, with a warning saying how much.
    let (code, out, err) = trackdyn(&["inspect", &path("half.mcap"), "--json"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.starts_with("warning: ")
            && err.contains(&path("half.mcap"))
            && err.contains("messages before the damage"),
        "{err}"
    );
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    let read = json["damage"]["messages_read"].as_u64().unwrap();
    assert!(read > 0 && read == json["message_count"].as_u64().unwrap());
    let (code, out, err) = trackdyn(&["compare", &path("good.mcap"), &path("half.mcap")]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("warning: ") && err.contains("half.mcap"),
        "{err}"
    );
    assert!(out.contains("/vehicle/carbody"));

    // Cut before its first message (a run killed at once): readable as
    // MCAP, damaged, nothing in it. compare has nothing to set beside the
    // other file and refuses it, naming it, instead of an empty table.
    let cut = (8..bytes.len())
        .find(|&n| {
            compare::load(&bytes[..n], &everything).is_ok_and(|d| {
                d.damage.as_ref().is_some_and(|x| x.messages_read == 0)
                    && d.topics.values().all(|t| t.log_time_ns.is_empty())
            })
        })
        .expect("a prefix that is MCAP and holds no message");
    std::fs::write(path("none.mcap"), &bytes[..cut]).unwrap();
    for pair in [["good.mcap", "none.mcap"], ["none.mcap", "good.mcap"]] {
        let out = Command::new(BIN)
            .args(["compare", &path(pair[0]), &path(pair[1])])
            .output()
            .unwrap();
        assert_refused_with_one_line(&out, &[&path("none.mcap"), "no message to compare"]);
    }
}

#[test]
fn inspect_reads_the_summary_not_the_messages() {
    // Every chunk overwritten with zeros: inspect, which reads only the
    // summary and the metadata records, still reports everything; a reader
    // of the messages (compare's) finds the damage at the first chunk.
    let mut bytes = recording();
    let intact = read::inspect(Cursor::new(&bytes)).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    for index in &summary.chunk_indexes {
        let start = index.chunk_start_offset as usize;
        bytes[start..start + index.chunk_length as usize].fill(0);
    }
    let info = read::inspect(Cursor::new(&bytes)).unwrap();
    assert!(info.from_summary);
    assert_eq!(info, intact);
    let data = compare::load(&bytes, &everything).unwrap();
    assert_eq!(data.damage.unwrap().messages_read, 0);
}
