//! Writing sweep rows as CSV or JSON, streamed row by row.
//!
//! Formatting a row costs about as much as analysing it, so it is split from writing: a
//! [`RowFormat`] (one per chunk of grid points, running on any core) turns a row into
//! bytes, and the [`RowSink`] writes those bytes in grid order with what goes around them
//! (the CSV header; the JSON head, separators and closing).

use std::io::Write;

use graspstab_core::file::GraspFile;
use graspstab_core::ContactModel;
use serde::ser::{SerializeMap, Serializer};
use serde::Serialize;

use super::row::{FingerRow, RowData, RowOutcome};
use crate::error::CliError;

/// The shape of the rows: parameter keys and, per finger, its name, joint count and
/// stability-condition size (fixed for a sweep: a sweep changes numbers, not structure).
#[derive(Clone, Debug)]
pub struct Layout {
    /// The `--vary` keys, in order.
    pub keys: Vec<String>,
    /// Per finger: name, number of joints, size of the stability condition.
    pub fingers: Vec<(String, usize, usize)>,
    /// Per finger: whether its contact gives a friction coefficient (friction columns).
    pub friction: Vec<bool>,
}

impl Layout {
    /// The layout of a sweep of `keys` over `file`.
    pub fn new(file: &GraspFile, keys: Vec<String>) -> Self {
        let fingers = file
            .grasp
            .fingers
            .iter()
            .map(|f| {
                let n = f.joints.len();
                let freedom = match f.contact.model {
                    ContactModel::Rolling => 1,
                    ContactModel::Sliding => 2,
                };
                // Joints plus free contact parameters minus the three closure equations
                // (1 for rolling and 2 for sliding with three joints).
                (f.name.clone(), n, (n + freedom).saturating_sub(3))
            })
            .collect();
        let friction = file
            .grasp
            .fingers
            .iter()
            .map(|f| f.contact.friction.is_some())
            .collect();
        Layout {
            keys,
            fingers,
            friction,
        }
    }
}

/// Turns rows into bytes; each chunk of grid points formats with its own clone.
pub trait RowFormat: Clone + Send + Sync {
    /// Appends the bytes of one grid point to `out`.
    fn row(
        &mut self,
        values: &[f64],
        outcome: &RowOutcome,
        out: &mut Vec<u8>,
    ) -> Result<(), CliError>;
}

/// Where the formatted rows go, in grid order.
pub trait RowSink {
    /// How this sink's rows are formatted.
    type Format: RowFormat;
    /// A formatter of this sink's rows.
    fn format(&self) -> Self::Format;
    /// Writes one row formatted by [`RowSink::format`].
    fn write_row(&mut self, row: &[u8]) -> Result<(), CliError>;
    /// Writes what follows the last row and flushes.
    fn finish(&mut self) -> Result<(), CliError>;
}

/// A number as text that parses back to the same f64: plain notation for ordinary
/// magnitudes, exponent notation for very small or large ones.
pub fn number(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || (1e-4..1e15).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// CSV with one header line.
pub struct CsvSink<W: Write> {
    out: W,
    layout: Layout,
}

impl<W: Write> CsvSink<W> {
    /// Writes the header to `out`.
    pub fn new(mut out: W, layout: Layout) -> Result<Self, CliError> {
        let mut header = Vec::new();
        write_csv_record(&Self::header(&layout), &mut header)?;
        out.write_all(&header)?;
        Ok(CsvSink { out, layout })
    }

    fn header(layout: &Layout) -> Vec<String> {
        // The varied keys, then the margin (the scaled eigenvalues, ascending) and the
        // verdict, so that a spreadsheet shows what decides next to what was varied.
        let mut h: Vec<String> = layout.keys.clone();
        h.extend((1..=3).map(|i| format!("scaled_eigenvalue_{i}")));
        h.extend(["stable", "reasons", "equilibrium"].map(String::from));
        h.extend((1..=3).map(|i| format!("eigenvalue_{i}")));
        h.push("length".into());
        for (k, (_, joints, condition)) in layout.fingers.iter().enumerate() {
            let f = format!("finger[{}]", k + 1);
            h.push(format!("{f}.force_x"));
            h.push(format!("{f}.force_y"));
            h.extend((1..=*joints).map(|l| format!("{f}.joint_torque_{l}")));
            h.extend((1..=*condition).map(|i| format!("{f}.condition_{i}")));
            h.push(format!("{f}.stable"));
        }
        h.push("error".into());
        for (k, friction) in layout.friction.iter().enumerate() {
            let f = format!("finger[{}]", k + 1);
            h.push(format!("{f}.presses"));
            if *friction {
                h.push(format!("{f}.friction_ratio"));
                h.push(format!("{f}.inside_friction_cone"));
            }
        }
        h
    }
}

impl<W: Write> RowSink for CsvSink<W> {
    type Format = CsvFormat;

    fn format(&self) -> CsvFormat {
        CsvFormat::new(self.layout.clone())
    }

    fn write_row(&mut self, row: &[u8]) -> Result<(), CliError> {
        self.out.write_all(row)?;
        Ok(())
    }

    fn finish(&mut self) -> Result<(), CliError> {
        self.out.flush()?;
        Ok(())
    }
}

/// Appends `record` as one CSV line (quoting by the `csv` crate) to `out`.
fn write_csv_record(record: &[String], out: &mut Vec<u8>) -> Result<(), CliError> {
    let mut writer = csv::WriterBuilder::new()
        .buffer_capacity(512)
        .from_writer(std::mem::take(out));
    writer.write_record(record)?;
    *out = writer.into_inner().map_err(|e| e.into_error())?;
    Ok(())
}

/// One CSV record per row.
#[derive(Clone)]
pub struct CsvFormat {
    layout: Layout,
    record: Vec<String>,
}

impl CsvFormat {
    fn new(layout: Layout) -> Self {
        CsvFormat {
            layout,
            record: Vec::new(),
        }
    }

    /// The finger's columns; all empty for a failed row (`None`).
    fn push_finger(
        record: &mut Vec<String>,
        f: Option<&FingerRow>,
        joints: usize,
        condition: usize,
    ) {
        let Some(f) = f else {
            record.extend(std::iter::repeat_n(String::new(), 3 + joints + condition));
            return;
        };
        let at = |xs: &[f64], i: usize| xs.get(i).map(|&x| number(x)).unwrap_or_default();
        record.extend(f.force.iter().map(|&x| number(x)));
        record.extend((0..joints).map(|l| at(&f.joint_torques, l)));
        record.extend((0..condition).map(|i| at(&f.condition, i)));
        record.push(f.stable.to_string());
    }
}

impl RowFormat for CsvFormat {
    fn row(
        &mut self,
        values: &[f64],
        outcome: &RowOutcome,
        out: &mut Vec<u8>,
    ) -> Result<(), CliError> {
        let r = &mut self.record;
        r.clear();
        r.extend(values.iter().map(|&v| number(v)));
        match outcome {
            RowOutcome::Analysed(d) => {
                r.extend(d.scaled_eigenvalues.iter().map(|&x| number(x)));
                r.push(d.stable.to_string());
                r.push(
                    d.reasons
                        .iter()
                        .map(|x| x.code)
                        .collect::<Vec<_>>()
                        .join(";"),
                );
                r.push(d.equilibrium.to_string());
                r.extend(d.eigenvalues.iter().map(|&x| number(x)));
                r.push(number(d.length));
                for (k, &(_, joints, condition)) in self.layout.fingers.iter().enumerate() {
                    Self::push_finger(r, d.fingers.get(k), joints, condition);
                }
                r.push(String::new());
                for (k, friction) in self.layout.friction.iter().enumerate() {
                    let f = d.fingers.get(k);
                    r.push(f.map(|f| f.presses.to_string()).unwrap_or_default());
                    if *friction {
                        let cone = f.and_then(|f| f.friction);
                        r.push(cone.map(|c| number(c.0)).unwrap_or_default());
                        r.push(cone.map(|c| c.1.to_string()).unwrap_or_default());
                    }
                }
            }
            RowOutcome::Failed(message) => {
                // scaled eigenvalues, stable, reasons, equilibrium, eigenvalues, length
                r.extend(std::iter::repeat_n(String::new(), 10));
                for &(_, joints, condition) in &self.layout.fingers {
                    Self::push_finger(r, None, joints, condition);
                }
                r.push(message.to_string());
                let appended: usize = self
                    .layout
                    .friction
                    .iter()
                    .map(|f| if *f { 3 } else { 1 })
                    .sum::<usize>();
                r.extend(std::iter::repeat_n(String::new(), appended));
            }
        }
        write_csv_record(&self.record, out)
    }
}

/// One JSON object: `{"file", "terms", "parameters", "fingers", "rows": [...]}`, one row
/// per line.
pub struct JsonSink<W: Write> {
    out: W,
    layout: Layout,
    first: bool,
}

/// The parameter values of a row as an object in `--vary` order.
struct Parameters<'a>(&'a [String], &'a [f64]);

impl Serialize for Parameters<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in self.0.iter().zip(self.1) {
            map.serialize_entry(k, v)?;
        }
        map.end()
    }
}

#[derive(Serialize)]
struct JsonReason<'a> {
    code: &'a str,
    message: &'a str,
}

#[derive(Serialize)]
struct JsonFinger<'a> {
    name: &'a str,
    force: [f64; 2],
    joint_torques: &'a [f64],
    stability_condition_eigenvalues: &'a [f64],
    presses: bool,
    stable: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    friction: Option<JsonFriction>,
}

#[derive(Serialize)]
struct JsonFriction {
    ratio: f64,
    inside_cone: bool,
}

#[derive(Serialize)]
struct JsonRow<'a> {
    parameters: Parameters<'a>,
    #[serde(skip_serializing_if = "Option::is_none")]
    stable: Option<bool>,
    #[serde(skip_serializing_if = "Option::is_none")]
    equilibrium: Option<bool>,
    #[serde(skip_serializing_if = "Option::is_none")]
    reasons: Option<Vec<JsonReason<'a>>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    wrench: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    eigenvalues: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    eigenvectors: Option<[[f64; 3]; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    length: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    scaled_eigenvalues: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    fingers: Option<Vec<JsonFinger<'a>>>,
    error: Option<String>,
}

impl<'a> JsonRow<'a> {
    fn analysed(parameters: Parameters<'a>, d: &'a RowData, layout: &'a Layout) -> Self {
        JsonRow {
            parameters,
            stable: Some(d.stable),
            equilibrium: Some(d.equilibrium),
            reasons: Some(
                d.reasons
                    .iter()
                    .map(|r| JsonReason {
                        code: r.code,
                        message: &r.message,
                    })
                    .collect(),
            ),
            wrench: Some(d.wrench),
            eigenvalues: Some(d.eigenvalues),
            eigenvectors: Some(d.eigenvectors),
            length: Some(d.length),
            scaled_eigenvalues: Some(d.scaled_eigenvalues),
            fingers: Some(
                d.fingers
                    .iter()
                    .zip(&layout.fingers)
                    .map(|(f, (name, _, _))| JsonFinger {
                        name,
                        force: f.force,
                        joint_torques: &f.joint_torques,
                        stability_condition_eigenvalues: &f.condition,
                        presses: f.presses,
                        stable: f.stable,
                        friction: f
                            .friction
                            .map(|(ratio, inside_cone)| JsonFriction { ratio, inside_cone }),
                    })
                    .collect(),
            ),
            error: None,
        }
    }

    fn failed(parameters: Parameters<'a>, message: String) -> Self {
        JsonRow {
            parameters,
            stable: None,
            equilibrium: None,
            reasons: None,
            wrench: None,
            eigenvalues: None,
            eigenvectors: None,
            length: None,
            scaled_eigenvalues: None,
            fingers: None,
            error: Some(message),
        }
    }
}

#[derive(Serialize)]
struct JsonHead<'a> {
    file: &'a str,
    terms: &'a str,
    parameters: &'a [String],
    fingers: Vec<&'a str>,
}

impl<W: Write> JsonSink<W> {
    /// Writes the opening of the object to `out`.
    pub fn new(mut out: W, layout: Layout, file: &str, terms: &str) -> Result<Self, CliError> {
        let head = JsonHead {
            file,
            terms,
            parameters: &layout.keys,
            fingers: layout.fingers.iter().map(|(n, _, _)| n.as_str()).collect(),
        };
        let text = serde_json::to_string(&head).map_err(|e| CliError::Output(e.into()))?;
        // The rows are streamed, not collected: write the head object without its closing
        // brace, then `"rows":[`, the rows, and `]}` in `finish`.
        let text = text.strip_suffix('}').unwrap_or(&text);
        write!(out, "{text},\"rows\":[")?;
        Ok(JsonSink {
            out,
            layout,
            first: true,
        })
    }
}

impl<W: Write> RowSink for JsonSink<W> {
    type Format = JsonFormat;

    fn format(&self) -> JsonFormat {
        JsonFormat {
            layout: self.layout.clone(),
        }
    }

    fn write_row(&mut self, row: &[u8]) -> Result<(), CliError> {
        let sep = if self.first { "\n" } else { ",\n" };
        self.first = false;
        self.out.write_all(sep.as_bytes())?;
        self.out.write_all(row)?;
        Ok(())
    }

    fn finish(&mut self) -> Result<(), CliError> {
        self.out.write_all(b"\n]}\n")?;
        self.out.flush()?;
        Ok(())
    }
}

/// One JSON object per row.
#[derive(Clone)]
pub struct JsonFormat {
    layout: Layout,
}

impl RowFormat for JsonFormat {
    fn row(
        &mut self,
        values: &[f64],
        outcome: &RowOutcome,
        out: &mut Vec<u8>,
    ) -> Result<(), CliError> {
        let parameters = Parameters(&self.layout.keys, values);
        let row = match outcome {
            RowOutcome::Analysed(d) => JsonRow::analysed(parameters, d, &self.layout),
            RowOutcome::Failed(error) => JsonRow::failed(parameters, error.to_string()),
        };
        serde_json::to_writer(out, &row).map_err(|e| CliError::Output(e.into()))?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip() {
        for x in [
            0.0,
            -0.0,
            1.0,
            -2.5,
            1e-20,
            6.02e23,
            5.9e-4,
            2329.0787052020833,
            1e-4,
            9.99e14,
        ] {
            let text = number(x);
            assert_eq!(text.parse::<f64>().unwrap(), x, "{text}");
            assert!(text.len() < 26, "{text}");
        }
    }
}
