//! Rows as text: one line each, CSV (with a header) or JSON Lines, chosen by the file's
//! extension. Every number is written in its shortest round-trip form, so the same row
//! is the same bytes on every machine.

use crate::error::SweepError;
use crate::evaluate::{Outcome, PeakUse, RowLimits, Verdict};
use crate::spec::Setting;
use serde_json::{Value, json};
use std::path::Path;

/// The columns after the varied keys.
const RESULT_COLUMNS: [&str; 7] = [
    "verdict",
    "peak_utilisation",
    "peak_arm",
    "peak_joint",
    "peak_t",
    "xi_used",
    "message",
];

/// The columns `--limits` adds at the end: the row's heaviest payload (kg) and fastest
/// uniform duration (s), empty (null) when it has none.
const LIMIT_COLUMNS: [&str; 2] = ["payload_kg", "duration_s"];

/// The format of a file of rows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Comma-separated, a header line first; the ξ used as `0.3;0.7`.
    Csv,
    /// One JSON object a line.
    Jsonl,
}

/// A row read back from a file: its index, each varied value's canonical text (as
/// [`Setting`]'s `Display` writes it), and its outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// The row's index in the whole sweep.
    pub index: u64,
    /// The varied values, in key order.
    pub values: Vec<String>,
    /// What it came to.
    pub outcome: Outcome,
}

impl Format {
    /// The format of `path`, by its extension: `.csv`, `.jsonl` or `.ndjson`.
    pub fn of(path: &Path) -> Result<Format, SweepError> {
        match path.extension().and_then(|e| e.to_str()) {
            Some("csv") => Ok(Format::Csv),
            Some("jsonl" | "ndjson") => Ok(Format::Jsonl),
            other => Err(SweepError::rows(
                path,
                format!(
                    "expected a file name ending in .csv or .jsonl, found {}",
                    other.map_or("no extension".into(), |e| format!(".{e}"))
                ),
            )),
        }
    }

    /// The first line of a file of rows with these keys (CSV only), with its newline;
    /// `limits`: with the limit columns `payload_kg` and `duration_s`.
    pub fn header(self, keys: &[String], limits: bool) -> Option<String> {
        (self == Format::Csv).then(|| {
            let columns = std::iter::once("row")
                .chain(keys.iter().map(String::as_str))
                .chain(RESULT_COLUMNS)
                .chain(LIMIT_COLUMNS.into_iter().filter(|_| limits));
            csv_line(columns)
        })
    }

    /// One row as a line, with its newline; `limits`: with the limit columns `payload_kg` and `duration_s`.
    pub fn encode(
        self,
        index: u64,
        keys: &[String],
        values: &[Setting],
        outcome: &Outcome,
        limits: bool,
    ) -> String {
        let peak = outcome.peak.as_ref();
        let RowLimits { payload, duration } = outcome.limits;
        match self {
            Format::Csv => {
                let xi: Vec<String> = outcome.xi.iter().map(f64::to_string).collect();
                let number = |x: Option<f64>| x.map_or(String::new(), |x| x.to_string());
                let fields = [index.to_string()]
                    .into_iter()
                    .chain(values.iter().map(ToString::to_string))
                    .chain([
                        outcome.verdict.to_string(),
                        number(peak.map(|p| p.utilisation)),
                        peak.map_or(String::new(), |p| p.arm.clone()),
                        peak.map_or(String::new(), |p| p.joint.clone()),
                        number(peak.map(|p| p.t).filter(|t| t.is_finite())),
                        xi.join(";"),
                        outcome.message.clone(),
                    ])
                    .chain(
                        [number(payload), number(duration)]
                            .into_iter()
                            .filter(|_| limits),
                    );
                csv_line(fields)
            }
            Format::Jsonl => {
                // Written field by field: the order is the file's, not a map's.
                let mut line = format!("{{\"row\":{index}");
                let mut field = |name: &str, value: Value| {
                    line += &format!(",{}:{}", Value::from(name), value);
                };
                for (key, value) in keys.iter().zip(values) {
                    field(key, setting_json(value));
                }
                field("verdict", json!(outcome.verdict.as_str()));
                field("peak_utilisation", json!(peak.map(|p| p.utilisation)));
                field("peak_arm", json!(peak.map(|p| &p.arm)));
                field("peak_joint", json!(peak.map(|p| &p.joint)));
                field("peak_t", json!(peak.map(|p| p.t).filter(|t| t.is_finite())));
                field("xi_used", json!(outcome.xi));
                field("message", json!(outcome.message));
                if limits {
                    field(LIMIT_COLUMNS[0], json!(payload));
                    field(LIMIT_COLUMNS[1], json!(duration));
                }
                line + "}\n"
            }
        }
    }

    /// Reads one line (without its newline) of a file of rows with these keys (and the
    /// limit columns when `limits`).
    pub fn decode(self, line: &str, keys: &[String], limits: bool) -> Result<Record, String> {
        match self {
            Format::Csv => {
                let mut reader = csv::ReaderBuilder::new()
                    .has_headers(false)
                    .from_reader(line.as_bytes());
                let record = reader
                    .records()
                    .next()
                    .ok_or("an empty line")?
                    .map_err(|e| e.to_string())?;
                let n = keys.len();
                let expected =
                    n + 1 + RESULT_COLUMNS.len() + if limits { LIMIT_COLUMNS.len() } else { 0 };
                if record.len() != expected {
                    return Err(format!(
                        "expected {expected} fields, found {}",
                        record.len()
                    ));
                }
                let field = |i: usize| &record[n + 1 + i];
                let number = |i: usize| -> Result<Option<f64>, String> {
                    match field(i) {
                        "" => Ok(None),
                        text => text
                            .parse()
                            .map(Some)
                            .map_err(|_| format!("a number, found {text:?}")),
                    }
                };
                let xi = match field(5) {
                    "" => Vec::new(),
                    text => text
                        .split(';')
                        .map(|x| x.parse::<f64>().map_err(|_| format!("ξ {text:?}")))
                        .collect::<Result<_, _>>()?,
                };
                Ok(Record {
                    index: record[0]
                        .parse()
                        .map_err(|_| format!("a row index, found {:?}", &record[0]))?,
                    values: (1..=n).map(|i| record[i].to_string()).collect(),
                    outcome: Outcome {
                        verdict: verdict(field(0))?,
                        peak: number(1)?.map(|utilisation| PeakUse {
                            utilisation,
                            arm: field(2).to_string(),
                            joint: field(3).to_string(),
                            t: number(4).ok().flatten().unwrap_or(f64::NAN),
                        }),
                        xi,
                        message: field(6).to_string(),
                        limits: if limits {
                            RowLimits {
                                payload: number(7)?,
                                duration: number(8)?,
                            }
                        } else {
                            RowLimits::default()
                        },
                    },
                })
            }
            Format::Jsonl => {
                let v: Value = serde_json::from_str(line).map_err(|e| e.to_string())?;
                let text = |name: &str| v[name].as_str().map(str::to_string);
                if v.get(LIMIT_COLUMNS[0]).is_some() != limits {
                    return Err(format!(
                        "{} {}: the row was written {} --limits",
                        if limits { "no" } else { "a" },
                        LIMIT_COLUMNS[0],
                        if limits { "without" } else { "with" }
                    ));
                }
                let values = keys
                    .iter()
                    .map(|k| {
                        json_setting(&v[k])
                            .map(|s| s.to_string())
                            .ok_or(format!("no value of {k}"))
                    })
                    .collect::<Result<_, _>>()?;
                Ok(Record {
                    index: v["row"].as_u64().ok_or("no row index")?,
                    values,
                    outcome: Outcome {
                        verdict: verdict(v["verdict"].as_str().unwrap_or(""))?,
                        peak: v["peak_utilisation"].as_f64().map(|utilisation| PeakUse {
                            utilisation,
                            arm: text("peak_arm").unwrap_or_default(),
                            joint: text("peak_joint").unwrap_or_default(),
                            t: v["peak_t"].as_f64().unwrap_or(f64::NAN),
                        }),
                        xi: v["xi_used"]
                            .as_array()
                            .ok_or("no xi_used")?
                            .iter()
                            .map(|x| x.as_f64().ok_or("a ξ that is not a number"))
                            .collect::<Result<_, _>>()?,
                        message: text("message").unwrap_or_default(),
                        limits: RowLimits {
                            payload: v[LIMIT_COLUMNS[0]].as_f64(),
                            duration: v[LIMIT_COLUMNS[1]].as_f64(),
                        },
                    },
                })
            }
        }
    }

    /// The row index of a line, read without the rest.
    pub fn index(self, line: &str) -> Option<u64> {
        match self {
            Format::Csv => line.split(',').next()?.parse().ok(),
            Format::Jsonl => serde_json::from_str::<Value>(line).ok()?["row"].as_u64(),
        }
    }
}

fn verdict(word: &str) -> Result<Verdict, String> {
    Verdict::from_word(word).ok_or_else(|| format!("a verdict, found {word:?}"))
}

fn csv_line<'a, I: IntoIterator<Item = S>, S: AsRef<[u8]> + 'a>(fields: I) -> String {
    let mut writer = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    writer.write_record(fields).expect("writing to memory");
    String::from_utf8(writer.into_inner().expect("writing to memory")).expect("UTF-8 fields")
}

fn setting_json(setting: &Setting) -> Value {
    match setting {
        Setting::Number(x) => json!(x),
        Setting::Word(w) => json!(w),
        Setting::Numbers(xs) => json!(xs),
    }
}

fn json_setting(value: &Value) -> Option<Setting> {
    Some(match value {
        Value::Number(x) => Setting::Number(x.as_f64()?),
        Value::String(w) => Setting::Word(w.clone()),
        Value::Array(xs) => Setting::Numbers(xs.iter().map(Value::as_f64).collect::<Option<_>>()?),
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn outcome() -> Outcome {
        Outcome {
            verdict: Verdict::Infeasible,
            peak: Some(PeakUse {
                utilisation: 1.25,
                arm: "puma560".into(),
                joint: "joint_5".into(),
                t: 0.75,
            }),
            xi: vec![0.3, 0.7],
            message: "puma560 joint_5: |τ| = 25, \"over\"".into(),
            limits: RowLimits::default(),
        }
    }

    #[test]
    fn rows_read_back_as_written() {
        let keys = vec!["object.mass".to_string(), "xi".to_string()];
        let values = [Setting::Number(12.5), Setting::Numbers(vec![0.3, 0.7])];
        let with_limits = Outcome {
            limits: RowLimits {
                payload: Some(41.25),
                duration: None,
            },
            ..outcome()
        };
        for format in [Format::Csv, Format::Jsonl] {
            for (limits, outcome) in [(false, outcome()), (true, with_limits.clone())] {
                let line = format.encode(7, &keys, &values, &outcome, limits);
                assert!(
                    line.ends_with('\n') && line.matches('\n').count() == 1,
                    "{line}"
                );
                let text = line.trim_end_matches('\n');
                let record = format.decode(text, &keys, limits).unwrap();
                assert_eq!(record.index, 7);
                assert_eq!(record.values, ["12.5", "[0.3, 0.7]"]);
                assert_eq!(record.outcome, outcome);
                assert_eq!(format.index(line.trim_end()), Some(7));
                // A line of the other layout is refused.
                assert!(format.decode(text, &keys, !limits).is_err(), "{line}");
            }
        }
        assert_eq!(
            Format::Csv.header(&keys, false).unwrap(),
            "row,object.mass,xi,verdict,peak_utilisation,peak_arm,peak_joint,peak_t,xi_used,message\n"
        );
        assert_eq!(
            Format::Csv.header(&keys, true).unwrap(),
            "row,object.mass,xi,verdict,peak_utilisation,peak_arm,peak_joint,peak_t,xi_used,message,payload_kg,duration_s\n"
        );
        let csv = Format::Csv.encode(7, &keys, &values, &with_limits, true);
        assert!(csv.ends_with(",41.25,\n"), "{csv}");
        let jsonl = Format::Jsonl.encode(7, &keys, &values, &with_limits, true);
        assert!(
            jsonl.ends_with(",\"payload_kg\":41.25,\"duration_s\":null}\n"),
            "{jsonl}"
        );
    }

    #[test]
    fn the_extension_names_the_format() {
        assert_eq!(Format::of(Path::new("a/b.csv")).unwrap(), Format::Csv);
        assert_eq!(Format::of(Path::new("b.jsonl")).unwrap(), Format::Jsonl);
        assert!(Format::of(Path::new("b.parquet")).is_err());
        assert!(Format::of(Path::new("b")).is_err());
    }
}
