//! The results table of a sweep: one row per variant, `id`, `status`, the
//! axis fields under their dotted names, the simulated time, the KPIs, then
//! the timing columns (which alone differ between two runs of one sweep)
//! and the error of a failed run.

use std::path::Path;

use serde_json::Value;

use super::Variant;

/// Columns that depend on the machine and the load, not on the sweep.
pub const TIMING_COLUMNS: [&str; 2] = ["wall_time_s", "real_time_factor"];

/// A results table.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Column names.
    pub columns: Vec<String>,
    /// Rows, as many cells as columns each.
    pub rows: Vec<Vec<Value>>,
}

/// One variant's row before tabulation.
#[derive(Debug, Clone)]
pub struct Row {
    /// Variant id.
    pub id: String,
    /// `ok`, `pending`, or the failure's kind (`unstable`, `contact_lost`, ...).
    pub status: String,
    /// The axis fields' values.
    pub values: Vec<(String, Value)>,
    /// The run summary (`runs/<id>.json`), if the run ended.
    pub summary: Option<Summary>,
}

/// The KPI names of a sweep's summaries, each held once: a summary refers
/// to them by number, so that 10,000 summaries of 140 KPIs are not 2.8
/// million strings (`cargo bench --bench sweep`).
#[derive(Debug, Clone, Default)]
pub struct KpiNames {
    list: Vec<String>,
    index: std::collections::HashMap<String, u32>,
    /// The previous summary's `kpi_names` and `kpis` keys, by number: the
    /// hints for the next one's.
    list_hints: Vec<u32>,
    entry_hints: Vec<u32>,
}

impl KpiNames {
    /// The number of `name`. `hint`: the number the name at the same place
    /// of the previous summary had (summaries of one sweep list the same
    /// names), checked before the hash map is asked.
    fn id(&mut self, name: &str, hint: Option<u32>) -> u32 {
        if let Some(h) = hint {
            if self.list.get(h as usize).is_some_and(|n| n == name) {
                return h;
            }
        }
        if let Some(&id) = self.index.get(name) {
            return id;
        }
        let id = u32::try_from(self.list.len()).expect("fewer than 2^32 KPI names");
        self.list.push(name.to_owned());
        self.index.insert(name.to_owned(), id);
        id
    }

    /// The name of number `id`.
    pub fn name(&self, id: u32) -> &str {
        &self.list[id as usize]
    }
}

/// The fields of a run summary the table has a column for besides the
/// KPIs, in the order [`Summary`] holds them.
const SUMMARY_FIELDS: [&str; 4] = [
    "simulated_time_s",
    TIMING_COLUMNS[0],
    TIMING_COLUMNS[1],
    "error",
];

/// What the results table takes from a run summary (`runs/<id>.json`):
/// its status, simulated time, timing, error and KPIs, as the file has
/// them (any JSON value), the rest of the file skipped.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// `status`.
    pub status: String,
    /// [`SUMMARY_FIELDS`]' values, null where missing.
    fields: [Value; 4],
    /// `kpi_names` (the KPIs' order: JSON objects here do not keep their
    /// keys' order), if it is a list; its strings, by number.
    names: Option<Vec<u32>>,
    /// `kpis`, if it is an object: its entries in the file's order.
    kpis: Option<Vec<(u32, Value)>>,
}

impl Summary {
    /// A summary from its file's bytes; `None` if they are not a JSON
    /// object with a string `status` (a run that has not ended, or a file
    /// cut short).
    pub fn parse(bytes: &[u8], names: &mut KpiNames) -> Option<Self> {
        let text = std::str::from_utf8(bytes).ok()?;
        // The summaries `trackdyn` writes are read field by field into
        // place; anything else (a field of another type, a key twice) is
        // read as a JSON value and taken from there, with the same result.
        let mut de = serde_json::Deserializer::from_str(text);
        let fast = serde::de::DeserializeSeed::deserialize(SummarySeed { names }, &mut de)
            .and_then(|s| de.end().map(|()| s));
        match fast {
            Ok(summary) => Some(summary),
            Err(_) => Self::from_value(&serde_json::from_str(text).ok()?, names),
        }
    }

    /// A summary from its JSON value; `None` if it is not an object with a
    /// string `status`.
    pub fn from_value(v: &Value, names: &mut KpiNames) -> Option<Self> {
        let status = v.get("status")?.as_str()?.to_owned();
        let field = |name: &str| v.get(name).cloned().unwrap_or(Value::Null);
        let list = match v.get("kpi_names") {
            Some(Value::Array(list)) => Some(
                list.iter()
                    .filter_map(Value::as_str)
                    .map(|n| names.id(n, None))
                    .collect(),
            ),
            _ => None,
        };
        let kpis = match v.get("kpis") {
            Some(Value::Object(k)) => Some(
                k.iter()
                    .map(|(n, x)| (names.id(n, None), x.clone()))
                    .collect(),
            ),
            _ => None,
        };
        Some(Self {
            status,
            fields: SUMMARY_FIELDS.map(field),
            names: list,
            kpis,
        })
    }

    /// The KPIs' names in the summary's order: `kpi_names`, else the keys
    /// of `kpis` in their sorted order (a JSON object's, as read), else
    /// none.
    fn kpi_order(&self, names: &KpiNames) -> Vec<u32> {
        match (&self.names, &self.kpis) {
            (Some(list), _) => list.clone(),
            (None, Some(kpis)) => {
                let mut keys: Vec<u32> = kpis.iter().map(|(id, _)| *id).collect();
                keys.sort_by(|a, b| names.name(*a).cmp(names.name(*b)));
                keys.dedup();
                keys
            }
            (None, None) => Vec::new(),
        }
    }
}

/// Reads a run summary straight into a [`Summary`]: the keys the table
/// uses into place, KPI names by number, the other keys skipped. Refuses
/// (so that [`Summary::parse`] reads the file as a JSON value instead)
/// what does not look like a summary `trackdyn` wrote.
struct SummarySeed<'n> {
    names: &'n mut KpiNames,
}

/// A summary's keys, read without a string made of them.
enum Key {
    Status,
    Field(usize),
    KpiNames,
    Kpis,
    Other,
}

impl<'de> serde::Deserialize<'de> for Key {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl serde::de::Visitor<'_> for V {
            type Value = Key;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a key")
            }
            fn visit_str<E: serde::de::Error>(self, key: &str) -> Result<Key, E> {
                Ok(match key {
                    "status" => Key::Status,
                    "kpi_names" => Key::KpiNames,
                    "kpis" => Key::Kpis,
                    _ => SUMMARY_FIELDS
                        .iter()
                        .position(|f| *f == key)
                        .map_or(Key::Other, Key::Field),
                })
            }
        }
        d.deserialize_str(V)
    }
}

impl<'de> serde::de::DeserializeSeed<'de> for SummarySeed<'_> {
    type Value = Summary;
    fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> Result<Summary, D::Error> {
        d.deserialize_map(self)
    }
}

impl<'de> serde::de::Visitor<'de> for SummarySeed<'_> {
    type Value = Summary;
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a run summary")
    }
    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Summary, A::Error> {
        use serde::de::Error;
        let twice = || A::Error::custom("a key twice");
        let mut status = None;
        let mut fields: [Option<Value>; 4] = Default::default();
        let mut list = None;
        let mut kpis = None;
        while let Some(key) = map.next_key::<Key>()? {
            match key {
                Key::Status if status.is_none() => status = Some(map.next_value::<String>()?),
                Key::Field(k) if fields[k].is_none() => fields[k] = Some(map.next_value()?),
                Key::KpiNames if list.is_none() => {
                    list = Some(map.next_value_seed(NameList {
                        names: &mut *self.names,
                    })?);
                }
                Key::Kpis if kpis.is_none() => {
                    kpis = Some(map.next_value_seed(KpiEntries {
                        names: &mut *self.names,
                    })?);
                }
                Key::Other => {
                    map.next_value::<serde::de::IgnoredAny>()?;
                }
                _ => return Err(twice()),
            }
        }
        Ok(Summary {
            status: status.ok_or_else(|| A::Error::missing_field("status"))?,
            fields: fields.map(Option::unwrap_or_default),
            names: list,
            kpis,
        })
    }
}

/// `kpi_names`: a list of strings, by number.
struct NameList<'n> {
    names: &'n mut KpiNames,
}

/// One KPI name, by number (`hint` as in [`KpiNames::id`]).
struct Name<'n> {
    names: &'n mut KpiNames,
    hint: Option<u32>,
}

/// `kpis`: an object of KPI values, its entries in order.
struct KpiEntries<'n> {
    names: &'n mut KpiNames,
}

impl<'de> serde::de::DeserializeSeed<'de> for Name<'_> {
    type Value = u32;
    fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> Result<u32, D::Error> {
        d.deserialize_str(self)
    }
}

impl serde::de::Visitor<'_> for Name<'_> {
    type Value = u32;
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a KPI name")
    }
    fn visit_str<E: serde::de::Error>(self, name: &str) -> Result<u32, E> {
        Ok(self.names.id(name, self.hint))
    }
}

impl<'de> serde::de::DeserializeSeed<'de> for NameList<'_> {
    type Value = Vec<u32>;
    fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> Result<Vec<u32>, D::Error> {
        d.deserialize_seq(self)
    }
}

impl<'de> serde::de::Visitor<'de> for NameList<'_> {
    type Value = Vec<u32>;
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a list of KPI names")
    }
    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<u32>, A::Error> {
        let mut out: Vec<u32> = Vec::with_capacity(self.names.list_hints.len());
        loop {
            let hint = self.names.list_hints.get(out.len()).copied();
            let Some(id) = seq.next_element_seed(Name {
                names: &mut *self.names,
                hint,
            })?
            else {
                self.names.list_hints.clone_from(&out);
                return Ok(out);
            };
            out.push(id);
        }
    }
}

impl<'de> serde::de::DeserializeSeed<'de> for KpiEntries<'_> {
    type Value = Vec<(u32, Value)>;
    fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
        d.deserialize_map(self)
    }
}

impl<'de> serde::de::Visitor<'de> for KpiEntries<'_> {
    type Value = Vec<(u32, Value)>;
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("an object of KPI values")
    }
    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
        let mut out: Vec<(u32, Value)> = Vec::with_capacity(self.names.entry_hints.len());
        loop {
            let hint = self.names.entry_hints.get(out.len()).copied();
            let Some(id) = map.next_key_seed(Name {
                names: &mut *self.names,
                hint,
            })?
            else {
                self.names.entry_hints.clear();
                self.names.entry_hints.extend(out.iter().map(|(id, _)| *id));
                return Ok(out);
            };
            out.push((id, map.next_value()?));
        }
    }
}

/// Reads `runs/<id>.json`: `None` if it is missing, unreadable or not a
/// summary (the run has not ended). `buffer` is reused between files.
pub fn read_summary(path: &Path, buffer: &mut Vec<u8>, names: &mut KpiNames) -> Option<Summary> {
    use std::io::Read;
    buffer.clear();
    std::fs::File::open(path).ok()?.read_to_end(buffer).ok()?;
    Summary::parse(buffer, names)
}

/// Each variant's row, its summary read from `runs/<id>.json` in `runs`
/// (pending where there is none), on up to `threads` threads (each a
/// consecutive share of the variants), and the KPI names the summaries
/// refer to.
pub fn read_rows(runs: &Path, variants: &[Variant], threads: usize) -> (Vec<Row>, KpiNames) {
    let share = variants.len().div_ceil(threads.max(1)).max(1);
    let parts: Vec<(Vec<Row>, KpiNames)> = std::thread::scope(|scope| {
        let readers: Vec<_> = variants
            .chunks(share)
            .map(|part| {
                scope.spawn(move || {
                    let mut names = KpiNames::default();
                    let mut buffer = Vec::new();
                    let rows = part
                        .iter()
                        .map(|v| {
                            let path = runs.join(format!("{}.json", v.id));
                            let summary = read_summary(&path, &mut buffer, &mut names);
                            Row {
                                id: v.id.clone(),
                                status: summary
                                    .as_ref()
                                    .map_or_else(|| "pending".to_owned(), |s| s.status.clone()),
                                values: v.values.clone(),
                                summary,
                            }
                        })
                        .collect();
                    (rows, names)
                })
            })
            .collect();
        readers
            .into_iter()
            .map(|r| r.join().expect("reading a summary does not panic"))
            .collect()
    });
    // The shares' names in one list: the table's columns come from the
    // rows' order, not from the names' numbers, so it is the same table
    // whatever the number of threads.
    let mut parts = parts.into_iter();
    let (mut rows, mut names) = parts.next().unwrap_or_default();
    for (part, theirs) in parts {
        let ours: Vec<u32> = theirs
            .list
            .iter()
            .zip(0..)
            .map(|(n, id)| names.id(n, Some(id)))
            .collect();
        rows.extend(part.into_iter().map(|mut row| {
            if let Some(s) = &mut row.summary {
                for id in s.names.iter_mut().flatten() {
                    *id = ours[*id as usize];
                }
                for (id, _) in s.kpis.iter_mut().flatten() {
                    *id = ours[*id as usize];
                }
            }
            row
        }));
    }
    (rows, names)
}

impl Table {
    /// Tabulates rows (in the order given; the sweep's order): the KPI
    /// columns are those of the rows in order of first appearance, so the
    /// table does not depend on which run finished first.
    pub fn build(axis_columns: &[String], rows: &[Row], names: &KpiNames) -> Self {
        // KPI name number -> KPI column (u32::MAX: no column).
        let mut column_of: Vec<u32> = vec![u32::MAX; names.list.len()];
        let mut kpi_columns: Vec<u32> = Vec::new();
        let mut previous: Option<Vec<u32>> = None;
        for summary in rows.iter().filter_map(|r| r.summary.as_ref()) {
            let order = summary.kpi_order(names);
            // Most summaries list the same names as the one before.
            if previous.as_ref() == Some(&order) {
                continue;
            }
            for &id in &order {
                if column_of[id as usize] == u32::MAX {
                    column_of[id as usize] = kpi_columns.len() as u32;
                    kpi_columns.push(id);
                }
            }
            previous = Some(order);
        }
        let mut columns: Vec<String> = vec!["id".into(), "status".into()];
        columns.extend(axis_columns.iter().cloned());
        columns.push(SUMMARY_FIELDS[0].into());
        let first_kpi = columns.len();
        columns.extend(kpi_columns.iter().map(|&id| names.name(id).to_owned()));
        columns.extend(SUMMARY_FIELDS[1..].iter().map(|c| (*c).to_owned()));
        let mut out = Vec::with_capacity(rows.len());
        for row in rows {
            let mut cells = Vec::with_capacity(columns.len());
            cells.push(Value::String(row.id.clone()));
            cells.push(Value::String(row.status.clone()));
            for c in axis_columns {
                cells.push(
                    row.values
                        .iter()
                        .find(|(f, _)| f == c)
                        .map_or(Value::Null, |(_, v)| v.clone()),
                );
            }
            let summary = row.summary.as_ref();
            let field = |k: usize| summary.map_or(Value::Null, |s| s.fields[k].clone());
            cells.push(field(0));
            cells.resize(first_kpi + kpi_columns.len(), Value::Null);
            // A key twice in `kpis`: the last one, as a JSON object reads.
            for (id, v) in summary.and_then(|s| s.kpis.as_ref()).into_iter().flatten() {
                if let Some(&c) = column_of.get(*id as usize).filter(|&&c| c != u32::MAX) {
                    cells[first_kpi + c as usize] = v.clone();
                }
            }
            cells.extend((1..SUMMARY_FIELDS.len()).map(field));
            out.push(cells);
        }
        Self { columns, rows: out }
    }

    /// CSV (RFC 4180): numbers as Rust prints them (the shortest text that
    /// reads back to the same value), empty for missing values.
    pub fn to_csv(&self) -> String {
        let mut text = Vec::new();
        self.write_csv(&mut text).expect("writing to memory");
        String::from_utf8(text).expect("UTF-8 in, UTF-8 out")
    }

    /// [`Self::to_csv`] into `out`, a row at a time.
    pub fn write_csv(&self, out: &mut impl std::io::Write) -> std::io::Result<()> {
        let mut line = Vec::new();
        for (k, c) in self.columns.iter().enumerate() {
            if k > 0 {
                line.push(b',');
            }
            push_csv_field(&mut line, c);
        }
        line.push(b'\n');
        out.write_all(&line)?;
        for row in &self.rows {
            line.clear();
            for (k, v) in row.iter().enumerate() {
                if k > 0 {
                    line.push(b',');
                }
                match v {
                    Value::Null => {}
                    Value::String(s) => push_csv_field(&mut line, s),
                    // Digits, signs, `.`, `e`, `true`, `false`: nothing
                    // to quote.
                    Value::Number(_) | Value::Bool(_) => push_json(&mut line, v),
                    Value::Array(_) | Value::Object(_) => push_csv_field(&mut line, &cell_text(v)),
                }
            }
            line.push(b'\n');
            out.write_all(&line)?;
        }
        Ok(())
    }

    /// JSON lines: one object per row, keys in column order.
    pub fn to_json_lines(&self) -> String {
        let mut text = Vec::new();
        self.write_json_lines(&mut text).expect("writing to memory");
        String::from_utf8(text).expect("UTF-8 in, UTF-8 out")
    }

    /// [`Self::to_json_lines`] into `out`, a row at a time.
    pub fn write_json_lines(&self, out: &mut impl std::io::Write) -> std::io::Result<()> {
        // Each column's `"name":`, written once.
        let keys: Vec<Vec<u8>> = self
            .columns
            .iter()
            .map(|c| {
                let mut key = Vec::new();
                push_json(&mut key, c);
                key.push(b':');
                key
            })
            .collect();
        let mut line = Vec::new();
        for row in &self.rows {
            line.clear();
            line.push(b'{');
            for (k, (key, v)) in keys.iter().zip(row).enumerate() {
                if k > 0 {
                    line.push(b',');
                }
                line.extend_from_slice(key);
                push_json(&mut line, v);
            }
            line.extend_from_slice(b"}\n");
            out.write_all(&line)?;
        }
        Ok(())
    }

    /// Apache Parquet: one row group, no compression (the tables are
    /// small), each column optional (null for a missing value) and typed
    /// by its cells: 64-bit integers where every value is a whole number in
    /// JSON, doubles where every value is a number, booleans, else UTF-8
    /// text (numbers in it as the CSV writes them).
    pub fn to_parquet(&self) -> Result<Vec<u8>, parquet::errors::ParquetError> {
        self.write_parquet(Vec::new())
    }

    /// [`Self::to_parquet`] into `out`, given back at the end.
    pub fn write_parquet<W: std::io::Write + Send>(
        &self,
        out: W,
    ) -> Result<W, parquet::errors::ParquetError> {
        use parquet::basic::{LogicalType, Repetition, Type as Physical};
        use parquet::data_type::{BoolType, ByteArray, ByteArrayType, DoubleType, Int64Type};
        use parquet::file::properties::WriterProperties;
        use parquet::file::writer::SerializedFileWriter;
        use parquet::schema::types::Type;
        use std::sync::Arc;

        // Row by row: the rows are apart in memory, a row's cells together.
        let mut kinds: Vec<Option<Kind>> = vec![None; self.columns.len()];
        for row in &self.rows {
            for (kind, v) in kinds.iter_mut().zip(row) {
                *kind = Kind::join(*kind, v);
            }
        }
        // A column of nulls only (no run failed: `error`) is text.
        let kinds: Vec<Kind> = kinds.into_iter().map(|k| k.unwrap_or(Kind::Text)).collect();
        let fields = self
            .columns
            .iter()
            .zip(&kinds)
            .map(|(name, kind)| {
                let builder = match kind {
                    Kind::Integer => Type::primitive_type_builder(name, Physical::INT64),
                    Kind::Number => Type::primitive_type_builder(name, Physical::DOUBLE),
                    Kind::Boolean => Type::primitive_type_builder(name, Physical::BOOLEAN),
                    Kind::Text => Type::primitive_type_builder(name, Physical::BYTE_ARRAY)
                        .with_logical_type(Some(LogicalType::String)),
                };
                builder
                    .with_repetition(Repetition::OPTIONAL)
                    .build()
                    .map(Arc::new)
            })
            .collect::<Result<Vec<_>, _>>()?;
        let schema = Arc::new(
            Type::group_type_builder("results")
                .with_fields(fields)
                .build()?,
        );
        let properties = Arc::new(WriterProperties::builder().build());
        let mut writer = SerializedFileWriter::new(out, schema, properties)?;
        let mut group = writer.next_row_group()?;
        let mut k = 0;
        while let Some(mut column) = group.next_column()? {
            // The definition levels (1 present, 0 null) and the present
            // values, in one pass over the column.
            let mut levels: Vec<i16> = Vec::with_capacity(self.rows.len());
            let present = self.rows.iter().map(|r| &r[k]).filter(|v| {
                levels.push(i16::from(!v.is_null()));
                !v.is_null()
            });
            match kinds[k] {
                Kind::Integer => {
                    let values: Vec<i64> = present.filter_map(Value::as_i64).collect();
                    column
                        .typed::<Int64Type>()
                        .write_batch(&values, Some(&levels), None)?;
                }
                Kind::Number => {
                    let values: Vec<f64> = present.filter_map(Value::as_f64).collect();
                    column
                        .typed::<DoubleType>()
                        .write_batch(&values, Some(&levels), None)?;
                }
                Kind::Boolean => {
                    let values: Vec<bool> = present.filter_map(Value::as_bool).collect();
                    column
                        .typed::<BoolType>()
                        .write_batch(&values, Some(&levels), None)?;
                }
                Kind::Text => {
                    let values: Vec<ByteArray> = present
                        .map(|v| ByteArray::from(cell_text(v).as_str()))
                        .collect();
                    column
                        .typed::<ByteArrayType>()
                        .write_batch(&values, Some(&levels), None)?;
                }
            }
            column.close()?;
            k += 1;
        }
        group.close()?;
        writer.into_inner()
    }

    /// The table without the timing columns, for comparing two runs of a sweep.
    pub fn without_timing(&self) -> Table {
        let keep: Vec<usize> = (0..self.columns.len())
            .filter(|&k| !TIMING_COLUMNS.contains(&self.columns[k].as_str()))
            .collect();
        Table {
            columns: keep.iter().map(|&k| self.columns[k].clone()).collect(),
            rows: self
                .rows
                .iter()
                .map(|r| keep.iter().map(|&k| r[k].clone()).collect())
                .collect(),
        }
    }

    /// A column's index.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }
}

/// A Parquet column's type, from its cells.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Integer,
    Number,
    Boolean,
    Text,
}

impl Kind {
    /// The type of a column of type `kind` (`None`: no value yet) and the
    /// cell `v`: integers and other numbers make numbers, any other mix
    /// text.
    fn join(kind: Option<Kind>, v: &Value) -> Option<Kind> {
        let this = match v {
            Value::Null => return kind,
            Value::Number(n) if n.is_i64() => Kind::Integer,
            Value::Number(_) => Kind::Number,
            Value::Bool(_) => Kind::Boolean,
            _ => Kind::Text,
        };
        Some(match (kind, this) {
            (None, k) => k,
            (Some(a), b) if a == b => a,
            (Some(Kind::Integer | Kind::Number), Kind::Integer | Kind::Number) => Kind::Number,
            _ => Kind::Text,
        })
    }
}

/// A cell as text: strings as they are, numbers and booleans as JSON
/// prints them, nothing for null.
pub fn cell_text(v: &Value) -> String {
    match v {
        Value::Null => String::new(),
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// `text` as a CSV field: quoted (its quotes doubled) if it holds a comma,
/// a quote or a line break.
fn push_csv_field(out: &mut Vec<u8>, text: &str) {
    if text.contains([',', '"', '\n', '\r']) {
        out.push(b'"');
        out.extend_from_slice(text.replace('"', "\"\"").as_bytes());
        out.push(b'"');
    } else {
        out.extend_from_slice(text.as_bytes());
    }
}

/// `v` as compact JSON (what `Value`'s `Display` prints).
fn push_json<T: serde::Serialize + ?Sized>(out: &mut Vec<u8>, v: &T) {
    serde_json::to_writer(out, v).expect("writing to memory");
}

/// Reads a table that [`Table::to_parquet`] wrote.
pub fn from_parquet(bytes: bytes::Bytes) -> Result<Table, parquet::errors::ParquetError> {
    use parquet::errors::ParquetError;
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::Field;
    let reader = SerializedFileReader::new(bytes)?;
    let columns = reader
        .metadata()
        .file_metadata()
        .schema_descr()
        .columns()
        .iter()
        .map(|c| c.name().to_owned())
        .collect();
    let rows = reader
        .get_row_iter(None)?
        .map(|row| {
            row?.get_column_iter()
                .map(|(name, field)| match field {
                    Field::Null => Ok(Value::Null),
                    Field::Bool(b) => Ok(Value::Bool(*b)),
                    Field::Long(i) => Ok(Value::from(*i)),
                    Field::Double(x) => Ok(Value::from(*x)),
                    Field::Str(s) => Ok(Value::String(s.clone())),
                    _ => Err(ParquetError::General(format!(
                        "column {name}: a type a results table does not have"
                    ))),
                })
                .collect()
        })
        .collect::<Result<_, _>>()?;
    Ok(Table { columns, rows })
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn summary(v: Value, names: &mut KpiNames) -> Option<Summary> {
        Summary::from_value(&v, names)
    }

    #[test]
    fn rows_keep_their_order_and_columns_their_first_appearance() {
        let mut names = KpiNames::default();
        let names = &mut names;
        let rows = vec![
            Row {
                id: "0000".into(),
                status: "ok".into(),
                values: vec![("contact.friction".into(), json!(0.2))],
                summary: summary(
                    json!({"status": "ok", "simulated_time_s": 1.0, "wall_time_s": 0.5,
                    "real_time_factor": 2.0, "kpis": {"b": null, "a_n": 1.5}, "kpi_names": ["a_n", "b"]}),
                    names,
                ),
            },
            Row {
                id: "0001".into(),
                status: "unstable".into(),
                values: vec![("contact.friction".into(), json!(0.3))],
                summary: summary(
                    json!({"status": "unstable", "error": "the state became non-finite, here"}),
                    names,
                ),
            },
            Row {
                id: "0002".into(),
                status: "pending".into(),
                values: vec![("contact.friction".into(), json!(0.4))],
                summary: None,
            },
        ];
        let t = Table::build(&["contact.friction".into()], &rows, names);
        assert_eq!(
            t.columns,
            [
                "id",
                "status",
                "contact.friction",
                "simulated_time_s",
                "a_n",
                "b",
                "wall_time_s",
                "real_time_factor",
                "error"
            ]
        );
        let csv = t.to_csv();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[1], "0000,ok,0.2,1.0,1.5,,0.5,2.0,");
        assert_eq!(
            lines[2],
            "0001,unstable,0.3,,,,,,\"the state became non-finite, here\""
        );
        assert_eq!(lines[3], "0002,pending,0.4,,,,,,");
        let plain = t.without_timing();
        assert!(plain.column("wall_time_s").is_none());
        assert_eq!(plain.rows[0].len(), 7);
        // Parquet holds the same cells, typed.
        let parquet = bytes::Bytes::from(t.to_parquet().unwrap());
        let back = from_parquet(parquet).unwrap();
        assert_eq!(back.columns, t.columns);
        assert_eq!(back.rows, t.rows);
        let jl = t.to_json_lines();
        assert!(
            jl.starts_with("{\"id\":\"0000\",\"status\":\"ok\",\"contact.friction\":0.2"),
            "{jl}"
        );
    }

    /// The table as it was tabulated before summaries were read into
    /// [`Summary`] (each a `serde_json::Value`, looked up by key; cells
    /// printed one `String` at a time), kept as the reference the
    /// faster reading and writing must match byte for byte.
    mod reference {
        use super::super::{cell_text, TIMING_COLUMNS};
        use serde_json::Value;

        pub struct Row {
            pub id: String,
            pub status: String,
            pub values: Vec<(String, Value)>,
            pub summary: Option<Value>,
        }

        pub fn run_status(text: &[u8]) -> Option<(String, Value)> {
            let text = std::str::from_utf8(text).ok()?;
            let v: Value = serde_json::from_str(text).ok()?;
            let status = v.get("status")?.as_str()?.to_owned();
            Some((status, v))
        }

        pub fn build(axis_columns: &[String], rows: &[Row]) -> (Vec<String>, Vec<Vec<Value>>) {
            let mut kpi_columns: Vec<String> = Vec::new();
            let mut seen = std::collections::HashSet::new();
            for row in rows {
                let summary = row.summary.as_ref();
                let names: Vec<String> = match summary.and_then(|s| s.get("kpi_names")) {
                    Some(Value::Array(list)) => list
                        .iter()
                        .filter_map(|n| n.as_str().map(str::to_owned))
                        .collect(),
                    _ => match summary.and_then(|s| s.get("kpis")) {
                        Some(Value::Object(k)) => k.keys().cloned().collect(),
                        _ => Vec::new(),
                    },
                };
                for name in names {
                    if seen.insert(name.clone()) {
                        kpi_columns.push(name);
                    }
                }
            }
            let mut columns: Vec<String> = vec!["id".into(), "status".into()];
            columns.extend(axis_columns.iter().cloned());
            columns.push("simulated_time_s".into());
            columns.extend(kpi_columns.iter().cloned());
            columns.extend(TIMING_COLUMNS.iter().map(|c| (*c).to_owned()));
            columns.push("error".into());
            let mut out = Vec::new();
            for row in rows {
                let summary = row.summary.as_ref();
                let field = |name: &str| {
                    summary
                        .and_then(|s| s.get(name))
                        .cloned()
                        .unwrap_or(Value::Null)
                };
                let mut cells = vec![
                    Value::String(row.id.clone()),
                    Value::String(row.status.clone()),
                ];
                for c in axis_columns {
                    cells.push(
                        row.values
                            .iter()
                            .find(|(f, _)| f == c)
                            .map_or(Value::Null, |(_, v)| v.clone()),
                    );
                }
                cells.push(field("simulated_time_s"));
                let kpis = summary.and_then(|s| s.get("kpis"));
                for c in &kpi_columns {
                    cells.push(kpis.and_then(|k| k.get(c)).cloned().unwrap_or(Value::Null));
                }
                for c in TIMING_COLUMNS {
                    cells.push(field(c));
                }
                cells.push(field("error"));
                out.push(cells);
            }
            (columns, out)
        }

        fn csv_field(text: &str) -> String {
            if text.contains([',', '"', '\n', '\r']) {
                format!("\"{}\"", text.replace('"', "\"\""))
            } else {
                text.to_owned()
            }
        }

        pub fn to_csv(columns: &[String], rows: &[Vec<Value>]) -> String {
            let mut text = String::new();
            let line = |cells: &mut dyn Iterator<Item = String>, text: &mut String| {
                let joined: Vec<String> = cells.collect();
                text.push_str(&joined.join(","));
                text.push('\n');
            };
            line(&mut columns.iter().map(|c| csv_field(c)), &mut text);
            for row in rows {
                line(
                    &mut row.iter().map(cell_text).map(|c| csv_field(&c)),
                    &mut text,
                );
            }
            text
        }

        pub fn to_json_lines(columns: &[String], rows: &[Vec<Value>]) -> String {
            let mut text = String::new();
            for row in rows {
                let cells: Vec<String> = columns
                    .iter()
                    .zip(row)
                    .map(|(c, v)| format!("{}:{v}", Value::String(c.clone())))
                    .collect();
                text.push('{');
                text.push_str(&cells.join(","));
                text.push_str("}\n");
            }
            text
        }
    }

    /// Summary files as `trackdyn` writes them and as it does not (other
    /// types, keys twice or escaped, no `kpi_names`, cut short, not UTF-8,
    /// no status), in one sweep: the table read from their bytes is the
    /// reference's, cell for cell and byte for byte in CSV and JSON lines.
    #[test]
    fn summaries_tabulate_as_the_reference_does() {
        let pretty = |v: Value| serde_json::to_vec_pretty(&v).unwrap();
        let names: Vec<String> = (0..6).map(|k| format!("w{}.kpi_{k}_n", k % 2)).collect();
        let kpis = |i: usize| -> serde_json::Map<String, Value> {
            names
                .iter()
                .enumerate()
                .map(|(k, n)| {
                    let v = if (i + k).is_multiple_of(5) {
                        Value::Null
                    } else {
                        json!(1e4 + (i * 131 + k) as f64 * 0.37)
                    };
                    (n.clone(), v)
                })
                .collect()
        };
        let ok = |i: usize| {
            json!({"id": format!("{i:04}"), "status": "ok", "simulated_time_s": 4.3,
                "wall_time_s": 2.5 + i as f64 * 1e-3, "real_time_factor": 1.7, "steps": 43000,
                "output": "x.mcap", "kpi_names": names, "kpis": kpis(i)})
        };
        let mut files: Vec<Option<Vec<u8>>> = (0..8).map(|i| Some(pretty(ok(i)))).collect();
        let raw = |t: &str| Some(t.as_bytes().to_vec());
        files.extend([
            // A run that has not ended, one cut short, one not UTF-8.
            None,
            Some(pretty(ok(8))[..40].to_vec()),
            Some([&pretty(ok(9))[..30], &[0xff, 0xfe], &pretty(ok(9))[30..]].concat()),
            // Failed runs; an error with commas, quotes, a line break.
            Some(pretty(
                json!({"id": "x", "status": "unstable", "error": "non-finite, at \"t\"\n1 s"}),
            )),
            raw(r#"{"status": "panicked", "error": {"at": [1, 2]}}"#),
            // No status, a status of another type, not an object.
            raw(r#"{"kpis": {"a": 1}}"#),
            raw(r#"{"status": 3, "kpis": {"a": 1}}"#),
            raw("[1, 2]"),
            // Keys twice: the last one counts, as in a JSON object.
            raw(r#"{"status": "ok", "kpi_names": ["w0.kpi_0_n", "q"], "kpis": {"q": 1, "q": 2.5, "w0.kpi_0_n": 3}}"#),
            raw(r#"{"status": "ok", "status": "late", "simulated_time_s": 1}"#),
            raw(r#"{"status": "ok", "kpis": {"z": 1}, "kpis": {"y": true, "x": "text, quoted"}}"#),
            // No names list: the keys, sorted; a list that is not a list;
            // names that are not strings; escaped keys.
            raw(r#"{"status": "ok", "kpis": {"m2": 2, "m1": 1, "a\u00e9": 0.5}}"#),
            raw(r#"{"status": "ok", "kpi_names": null, "kpis": {"n2": 1, "n1": 2}}"#),
            raw(r#"{"status": "ok", "kpi_names": ["p1", 7, null, "p0"], "kpis": {"p0": 1, "p1": -0.0}}"#),
            raw(r#"{"status": "ok", "kpi_names": ["r\"1", "r,2"], "kpis": [1, 2], "wall_time_s": "slow"}"#),
            raw(r#"{"status": "ok", "kpi_names": ["w0.kpi_0_n"], "kpis": {"w0.kpi_0_n": {"nested": [1]}}}"#),
            raw(r#"{"status": "ok", "simulated_time_s": 18446744073709551615, "real_time_factor": -3}"#),
            // Trailing text, and the same summaries again (names seen).
            raw(r#"{"status": "ok"} x"#),
        ]);
        files.extend((20..24).map(|i| Some(pretty(ok(i)))));
        let axis = vec!["contact.friction".to_owned(), "run.label".to_owned()];
        let values = |i: usize| {
            let mut v = vec![("contact.friction".to_owned(), json!(0.2 + 0.01 * i as f64))];
            if i.is_multiple_of(3) {
                v.push(("run.label".to_owned(), json!(["a,b", {"c": 1}])));
            }
            v
        };
        let mut kpi_names = KpiNames::default();
        let mut rows = Vec::new();
        let mut reference_rows = Vec::new();
        for (i, file) in files.iter().enumerate() {
            let id = format!("{i:04}");
            let summary = file
                .as_ref()
                .and_then(|b| Summary::parse(b, &mut kpi_names));
            let old = file.as_ref().and_then(|b| reference::run_status(b));
            assert_eq!(
                summary.as_ref().map(|s| s.status.clone()),
                old.as_ref().map(|(s, _)| s.clone()),
                "file {i}"
            );
            let status = summary
                .as_ref()
                .map_or("pending".into(), |s| s.status.clone());
            rows.push(Row {
                id: id.clone(),
                status: status.clone(),
                values: values(i),
                summary,
            });
            reference_rows.push(reference::Row {
                id,
                status,
                values: values(i),
                summary: old.map(|(_, v)| v),
            });
        }
        let table = Table::build(&axis, &rows, &kpi_names);
        let (columns, cells) = reference::build(&axis, &reference_rows);
        assert_eq!(table.columns, columns);
        for (k, (new, old)) in table.rows.iter().zip(&cells).enumerate() {
            assert_eq!(new, old, "row {k}");
        }
        assert_eq!(table.rows.len(), cells.len());
        assert_eq!(table.to_csv(), reference::to_csv(&columns, &cells));
        assert_eq!(
            table.to_json_lines(),
            reference::to_json_lines(&columns, &cells)
        );
        // The same from the summaries' values.
        let mut again = KpiNames::default();
        let from_values: Vec<Row> = reference_rows
            .iter()
            .map(|r| Row {
                id: r.id.clone(),
                status: r.status.clone(),
                values: r.values.clone(),
                summary: r
                    .summary
                    .as_ref()
                    .and_then(|v| Summary::from_value(v, &mut again)),
            })
            .collect();
        assert_eq!(Table::build(&axis, &from_values, &again), table);
    }

    /// The summaries read on several threads make the table one thread
    /// makes: names first seen by a later share, and a share whose
    /// summaries list their names in another order, keep the columns of
    /// the sweep's order.
    #[test]
    fn the_table_is_the_same_on_any_number_of_threads() {
        let dir = tempfile::tempdir().unwrap();
        let variants: Vec<Variant> = (0..23)
            .map(|i| Variant {
                id: format!("{i:04}"),
                values: vec![("contact.friction".into(), json!(0.2 + 0.01 * i as f64))],
            })
            .collect();
        for (i, v) in variants.iter().enumerate() {
            if i % 7 == 3 {
                continue;
            }
            // Later variants add names, and list them in reverse.
            let mut names: Vec<String> = (0..3 + i / 5).map(|k| format!("k{k}")).collect();
            if i > 12 {
                names.reverse();
            }
            let kpis: serde_json::Map<String, Value> = names
                .iter()
                .enumerate()
                .map(|(k, n)| (n.clone(), json!(i as f64 + 0.1 * k as f64)))
                .collect();
            let summary =
                json!({"status": "ok", "simulated_time_s": 1.0, "kpi_names": names, "kpis": kpis});
            std::fs::write(
                dir.path().join(format!("{}.json", v.id)),
                serde_json::to_vec_pretty(&summary).unwrap(),
            )
            .unwrap();
        }
        let axis = vec!["contact.friction".to_owned()];
        let table = |threads: usize| {
            let (rows, names) = read_rows(dir.path(), &variants, threads);
            Table::build(&axis, &rows, &names)
        };
        let one = table(1);
        assert_eq!(one.rows.len(), 23);
        assert_eq!(one.rows[3][1], json!("pending"));
        assert_eq!(
            one.columns[4..8],
            ["k0", "k1", "k2", "k3"].map(String::from)
        );
        for threads in [2, 3, 7, 23, 40] {
            assert_eq!(table(threads), one, "{threads} threads");
        }
    }
}
