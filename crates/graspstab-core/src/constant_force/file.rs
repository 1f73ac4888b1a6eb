//! The TOML input of a constant-force analysis (format described in
//! `docs/constant-force.md`) and its JSON report: what `graspstab forces FILE` runs.

use nalgebra::{DMatrix, DVector};
use toml::{Table, Value};

use crate::constant_force::input::{ConstantForceInput, Load};
use crate::constant_force::report::ConstantForceReport;
use crate::error::GraspError;
use crate::file::MAX_FINGERS;

/// What is wrong in a constant-force file, and where: the same [`crate::file::FileError`]
/// as grasp files (file, 1-based line and column when known, key path such as
/// `contact[2].force` or `internal.alpha[0]`, reason), displayed as
/// `file:line:column: key: reason`.
///
/// ```
/// use graspstab_core::constant_force::ConstantForceFileError;
/// let e = ConstantForceFileError {
///     file: "f.toml".into(), line: None, column: None,
///     key: "mass".into(), reason: "must be ≥ 0, got -1".into(),
/// };
/// assert_eq!(e.to_string(), "f.toml: mass: must be ≥ 0, got -1");
/// ```
pub type ConstantForceFileError = crate::file::FileError;

/// Parses and analyses a constant-force TOML file: the entry of `graspstab forces FILE`
/// and of the Python binding. `origin` names the file in errors (e.g. the path, or `-`).
///
/// ```
/// use graspstab_core::constant_force::analyse_toml;
/// let text = "format = 1\n[[contact]]\npoint = [0.02, 0.0]\n[[contact]]\npoint = [-0.02, 0.0]\n\
///     [internal]\nalpha = [0.4]\n";
/// let r = analyse_toml(text, "pull.toml").unwrap();
/// assert!(r.analysis.verdict.stable); // α_12 > 0: the springs pull, the body is stable
/// let bad = text.replace("format = 1", "format = 1\nmass = -1.0\ngravity = [0.0, -9.8]");
/// let e = analyse_toml(&bad, "bad.toml").unwrap_err();
/// assert_eq!(e.to_string(), "bad.toml:2:1: mass: must be ≥ 0, got -1");
/// ```
pub fn analyse_toml(
    text: &str,
    origin: &str,
) -> Result<ConstantForceReport, ConstantForceFileError> {
    let input = parse_toml(text, origin)?;
    ConstantForceReport::new(&input, origin).map_err(|e| from_grasp_error(e, text, origin))
}

/// True when `text` is a constant-force file rather than a grasp file: valid TOML whose
/// top level says `kind = "constant-force"`, or has `[[contact]]` tables and no
/// `[[finger]]`. What `graspstab eval` uses to read either kind of file.
///
/// ```
/// use graspstab_core::constant_force::is_constant_force_text;
/// assert!(is_constant_force_text("format = 1\n[[contact]]\npoint = [0.0, 0.0]\n"));
/// assert!(is_constant_force_text("format = 1\nkind = \"constant-force\"\n"));
/// assert!(!is_constant_force_text("format = 1\n[[finger]]\nname = \"a\"\n"));
/// assert!(!is_constant_force_text("not toml ["));
/// ```
pub fn is_constant_force_text(text: &str) -> bool {
    let Ok(table) = text.parse::<Table>() else {
        return false;
    };
    table.get("kind").and_then(Value::as_str) == Some("constant-force")
        || (table.contains_key("contact") && !table.contains_key("finger"))
}

/// Parses a constant-force TOML file into a [`ConstantForceInput`] (shapes and types
/// checked; the physics — coincident points, balance — is checked by the analysis).
/// A text longer than [`crate::file::MAX_FILE_BYTES`] or with more than
/// [`MAX_FINGERS`] contacts is refused.
///
/// ```
/// use graspstab_core::constant_force::{parse_toml, Load};
/// let text = "format = 1\ndim = 3\n[[contact]]\npoint = [1, 0, 0]\n[[contact]]\npoint = [0, 1, 0]\n\
///     [[contact]]\npoint = [0, 0, 1]\n[internal]\nalpha = [1.0, 2.0, 3.0]\npairs = [[2, 3], [3, 1], [1, 2]]\n";
/// let input = parse_toml(text, "x.toml").unwrap();
/// assert_eq!(input.dim, 3);
/// assert!(matches!(input.load, Load::Alpha { pairs: Some(ref p), .. } if p[0] == (2, 3)));
/// let e = parse_toml("format = 1\n[[contact]]\npoint = [0.0, 0.0]\nforse = [1.0, 0.0]\n", "y.toml").unwrap_err();
/// assert_eq!(e.key, "contact[1].forse");
/// assert!(e.reason.contains("did you mean `force`"));
/// ```
pub fn parse_toml(text: &str, origin: &str) -> Result<ConstantForceInput, ConstantForceFileError> {
    crate::file::limits::check_text_size(text, origin)?;
    let table: Table = text.parse().map_err(|e: toml::de::Error| {
        let (line, column) = e
            .span()
            .map(|s| position(text, s.start))
            .map_or((None, None), |(l, c)| (Some(l), Some(c)));
        ConstantForceFileError {
            file: origin.to_string(),
            line,
            column,
            key: String::new(),
            reason: e.message().trim().to_string(),
        }
    })?;
    Parser { text, origin }.input(&table)
}

pub(crate) const TOP_KEYS: &[&str] = &[
    "format", "kind", "name", "dim", "mass", "gravity", "contact", "internal",
];
const CONTACT_KEYS: &[&str] = &["point", "force"];
const INTERNAL_KEYS: &[&str] = &["alpha", "pairs"];

struct Parser<'a> {
    text: &'a str,
    origin: &'a str,
}

type Parsed<T> = Result<T, ConstantForceFileError>;

impl Parser<'_> {
    fn error(&self, key: &str, reason: impl Into<String>) -> ConstantForceFileError {
        let (line, column) =
            locate(self.text, key).map_or((None, None), |(l, c)| (Some(l), Some(c)));
        ConstantForceFileError {
            file: self.origin.to_string(),
            line,
            column,
            key: key.to_string(),
            reason: reason.into(),
        }
    }

    fn input(&self, top: &Table) -> Parsed<ConstantForceInput> {
        self.known_keys(top, TOP_KEYS, "")?;
        match top.get("format") {
            None => {
                return Err(self.error("format", "missing: the file must start with `format = 1`"))
            }
            Some(Value::Integer(1)) => {}
            Some(v) => {
                return Err(self.error(
                    "format",
                    format!(
                        "unsupported format {}; this version reads `format = 1`",
                        shown(v)
                    ),
                ))
            }
        }
        if let Some(kind) = top.get("kind") {
            if kind.as_str() != Some("constant-force") {
                return Err(self.error(
                    "kind",
                    format!("must be \"constant-force\", got {}", shown(kind)),
                ));
            }
        }
        let name = match top.get("name") {
            None => None,
            Some(Value::String(s)) => Some(s.clone()),
            Some(v) => {
                return Err(self.error("name", format!("must be a string, got {}", v.type_str())))
            }
        };
        let contacts = match top.get("contact") {
            Some(Value::Array(a)) => a,
            Some(v) => {
                return Err(self.error(
                    "contact",
                    format!(
                        "must be an array of tables ([[contact]]), got {}",
                        v.type_str()
                    ),
                ))
            }
            None => {
                return Err(self.error(
                    "contact",
                    "missing: give one [[contact]] table per contact point",
                ))
            }
        };
        if contacts.len() > MAX_FINGERS {
            return Err(self.error(
                &format!("contact[{}]", MAX_FINGERS + 1),
                format!(
                    "{} contacts; at most {MAX_FINGERS} are allowed (MAX_FINGERS)",
                    contacts.len()
                ),
            ));
        }
        let mut points = Vec::with_capacity(contacts.len());
        let mut forces = Vec::with_capacity(contacts.len());
        for (i, c) in contacts.iter().enumerate() {
            let key = format!("contact[{}]", i + 1);
            let Value::Table(t) = c else {
                return Err(self.error(&key, format!("must be a table, got {}", c.type_str())));
            };
            self.known_keys(t, CONTACT_KEYS, &key)?;
            let point_key = format!("{key}.point");
            let point = match t.get("point") {
                Some(v) => self.numbers(v, &point_key)?,
                None => {
                    return Err(self.error(
                        &point_key,
                        "missing: the contact point ρ_i from the centre of mass (m)",
                    ))
                }
            };
            points.push(point);
            let force_key = format!("{key}.force");
            forces.push(
                t.get("force")
                    .map(|v| self.numbers(v, &force_key))
                    .transpose()?,
            );
        }
        let dim = self.dimension(top, &points)?;
        for (i, p) in points.iter().enumerate() {
            self.check_len(p, dim, &format!("contact[{}].point", i + 1))?;
        }
        let mass = match top.get("mass") {
            None => 0.0,
            Some(v) => self.number(v, "mass")?,
        };
        let gravity = match top.get("gravity") {
            Some(v) => {
                let g = self.numbers(v, "gravity")?;
                self.check_len(&g, dim, "gravity")?;
                g
            }
            None if mass != 0.0 => {
                return Err(self.error(
                    "gravity",
                    format!("missing: required when mass ≠ 0 ({dim} components, m/s²)"),
                ))
            }
            None => vec![0.0; dim],
        };
        let load = self.load(top, &forces, dim)?;
        let n = points.len();
        Ok(ConstantForceInput {
            name,
            dim,
            mass,
            gravity: DVector::from_vec(gravity),
            points: DMatrix::from_fn(n, dim, |i, c| points[i][c]),
            load,
        })
    }

    fn dimension(&self, top: &Table, points: &[Vec<f64>]) -> Parsed<usize> {
        match top.get("dim") {
            Some(Value::Integer(d)) if *d == 2 || *d == 3 => Ok(*d as usize),
            Some(v) => Err(self.error("dim", format!("must be 2 or 3, got {}", shown(v)))),
            None => match points.first().map(Vec::len) {
                Some(d @ (2 | 3)) => Ok(d),
                Some(d) => Err(self.error(
                    "contact[1].point",
                    format!("has {d} components; give 2 (planar) or 3 (spatial)"),
                )),
                None => Err(self.error("contact", "no contacts given")),
            },
        }
    }

    fn load(&self, top: &Table, forces: &[Option<Vec<f64>>], dim: usize) -> Parsed<Load> {
        let given = forces.iter().filter(|f| f.is_some()).count();
        let internal = top.get("internal");
        match (given, internal) {
            (0, None) => Err(self.error(
                "internal",
                "the load is missing: give `force` in every [[contact]], or [internal] with `alpha`",
            )),
            (_, Some(_)) if given > 0 => Err(self.error(
                "internal",
                "give either `force` in the contacts or [internal] `alpha`, not both",
            )),
            (0, Some(v)) => self.alpha(v),
            _ => {
                let mut rows = Vec::with_capacity(forces.len());
                for (i, f) in forces.iter().enumerate() {
                    let key = format!("contact[{}].force", i + 1);
                    let Some(f) = f else {
                        return Err(self.error(
                            &format!("contact[{}]", i + 1),
                            "has no `force` while other contacts do: give it for every contact",
                        ));
                    };
                    self.check_len(f, dim, &key)?;
                    rows.push(f);
                }
                Ok(Load::Forces(DMatrix::from_fn(rows.len(), dim, |i, c| rows[i][c])))
            }
        }
    }

    fn alpha(&self, internal: &Value) -> Parsed<Load> {
        let Value::Table(t) = internal else {
            return Err(self.error(
                "internal",
                format!("must be a table, got {}", internal.type_str()),
            ));
        };
        self.known_keys(t, INTERNAL_KEYS, "internal")?;
        let alpha = match t.get("alpha") {
            Some(v) => self.numbers(v, "internal.alpha")?,
            None => return Err(self.error("internal.alpha", "missing: α_ij (N·m) per pair")),
        };
        let pairs = match t.get("pairs") {
            None => None,
            Some(Value::Array(a)) => Some(
                a.iter()
                    .enumerate()
                    .map(|(p, v)| self.pair(v, &format!("internal.pairs[{p}]")))
                    .collect::<Parsed<Vec<_>>>()?,
            ),
            Some(v) => {
                return Err(self.error(
                    "internal.pairs",
                    format!("must be an array of [i, j] pairs, got {}", v.type_str()),
                ))
            }
        };
        if let Some(p) = &pairs {
            if p.len() != alpha.len() {
                return Err(self.error(
                    "internal.pairs",
                    format!("{} pairs for {} values of alpha", p.len(), alpha.len()),
                ));
            }
        }
        Ok(Load::Alpha {
            alpha: DVector::from_vec(alpha),
            pairs,
        })
    }

    fn pair(&self, v: &Value, key: &str) -> Parsed<(usize, usize)> {
        let bad = || self.error(key, "must be [i, j] with contact numbers i, j ≥ 1");
        let Value::Array(a) = v else {
            return Err(bad());
        };
        match a.as_slice() {
            [Value::Integer(i), Value::Integer(j)] if *i >= 1 && *j >= 1 => {
                Ok((*i as usize, *j as usize))
            }
            _ => Err(bad()),
        }
    }

    fn number(&self, v: &Value, key: &str) -> Parsed<f64> {
        let x = match v {
            Value::Float(x) => *x,
            Value::Integer(i) => *i as f64,
            other => {
                return Err(self.error(key, format!("must be a number, got {}", other.type_str())))
            }
        };
        if x.is_finite() {
            Ok(x)
        } else {
            Err(self.error(key, format!("must be a finite number, got {x}")))
        }
    }

    fn numbers(&self, v: &Value, key: &str) -> Parsed<Vec<f64>> {
        let Value::Array(a) = v else {
            return Err(self.error(
                key,
                format!("must be an array of numbers, got {}", v.type_str()),
            ));
        };
        a.iter()
            .enumerate()
            .map(|(k, x)| self.number(x, &format!("{key}[{k}]")))
            .collect()
    }

    fn check_len(&self, v: &[f64], dim: usize, key: &str) -> Parsed<()> {
        if v.len() == dim {
            Ok(())
        } else {
            Err(self.error(
                key,
                format!("has {} components, expected {dim} (dim = {dim})", v.len()),
            ))
        }
    }

    fn known_keys(&self, t: &Table, known: &[&str], prefix: &str) -> Parsed<()> {
        for k in t.keys() {
            if !known.contains(&k.as_str()) {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                let hint = suggest(k, known)
                    .map(|s| format!("; did you mean `{s}`?"))
                    .unwrap_or_default();
                // An unknown top-level key that a grasp file has (`finger`, `object`,
                // `forces`): say which command reads such files.
                let extra =
                    if prefix.is_empty() && crate::file::parse::TOP_KEYS.contains(&k.as_str()) {
                        " (this looks like a grasp file: use `graspstab eval`)"
                    } else {
                        ""
                    };
                return Err(self.error(
                    &key,
                    format!(
                        "unknown key (known here: {}){hint}{extra}",
                        known.join(", ")
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// A value as the file writes it. A datetime is shown by its text: toml's `Display` of a
/// lone datetime value writes its private marker table instead.
fn shown(v: &Value) -> String {
    match v {
        Value::Datetime(d) => d.to_string(),
        other => other.to_string(),
    }
}

/// A file error from an analysis error, placed at its key when possible.
fn from_grasp_error(e: GraspError, text: &str, origin: &str) -> ConstantForceFileError {
    let (key, reason) = match e {
        GraspError::OutOfRange { key, reason } => (key, reason),
        GraspError::NonFinite { key, value } => (key, format!("not a finite number ({value})")),
        GraspError::InfeasibleBalance { reason } => ("gravity".to_string(), reason),
        other => (String::new(), other.to_string()),
    };
    let (line, column) = locate(text, &key).map_or((None, None), |(l, c)| (Some(l), Some(c)));
    ConstantForceFileError {
        file: origin.to_string(),
        line,
        column,
        key,
        reason,
    }
}

/// The closest known key within edit distance 2.
fn suggest<'k>(key: &str, known: &[&'k str]) -> Option<&'k str> {
    known
        .iter()
        .map(|k| (edit_distance(key, k), *k))
        .filter(|(d, _)| *d <= 2)
        .min_by_key(|(d, _)| *d)
        .map(|(_, k)| k)
}

fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let above = row[j + 1];
            row[j + 1] = (above + 1)
                .min(row[j] + 1)
                .min(diagonal + usize::from(ca != *cb));
            diagonal = above;
        }
    }
    row[b.len()]
}

/// 1-based line and character column of byte `offset`.
fn position(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = text.get(..offset).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[start..].chars().count() + 1)
}

/// Where `key` (`mass`, `contact[2].force[1]`, `internal.alpha`, `contacts`) is written
/// in the standard layout (top-level keys, `[[contact]]` and `[internal]` tables).
/// `None` for inline forms the scanner does not follow.
fn locate(text: &str, key: &str) -> Option<(usize, usize)> {
    locate_in_tables(text, key).or_else(|| locate_top_level(text, key))
}

/// A top-level `key = ...` line (before the first table header).
fn locate_top_level(text: &str, key: &str) -> Option<(usize, usize)> {
    for (number, line) in text.lines().enumerate() {
        let trimmed = line.trim_start();
        if header(trimmed).is_some() {
            return None;
        }
        let written = trimmed.split('=').next().map(str::trim);
        if trimmed.contains('=') && written == Some(key) {
            return Some((
                number + 1,
                line[..line.len() - trimmed.len()].chars().count() + 1,
            ));
        }
    }
    None
}

fn locate_in_tables(text: &str, key: &str) -> Option<(usize, usize)> {
    // Array indices inside a value do not move the line.
    let key = key
        .split('[')
        .enumerate()
        .fold(String::new(), |mut acc, (i, part)| {
            if i == 0 {
                acc.push_str(part);
            } else if let Some(rest) = part.split_once(']') {
                if acc == "contact" {
                    acc.push('[');
                    acc.push_str(rest.0);
                    acc.push(']');
                }
                acc.push_str(rest.1);
            }
            acc
        });
    let (table, field) = if key == "contacts" || key == "contact" {
        (Some(("contact".to_string(), 1)), None)
    } else if let Some(rest) = key.strip_prefix("contact[") {
        let (index, field) = rest.split_once(']')?;
        let index: usize = index.parse().ok()?;
        let field = field.strip_prefix('.').filter(|f| !f.is_empty());
        (Some(("contact".to_string(), index)), field)
    } else if let Some(field) = key.strip_prefix("internal.") {
        (Some(("internal".to_string(), 1)), Some(field))
    } else if key == "internal" {
        (Some(("internal".to_string(), 1)), None)
    } else {
        (None, Some(key.as_str()))
    };
    let mut current: Option<(String, usize)> = None;
    let mut counts = std::collections::HashMap::<String, usize>::new();
    for (number, line) in text.lines().enumerate() {
        let trimmed = line.trim_start();
        let indent = line.len() - trimmed.len();
        let column = line[..indent].chars().count() + 1;
        if let Some(name) = header(trimmed) {
            let count = counts.entry(name.clone()).or_insert(0);
            *count += 1;
            current = Some((name, *count));
            if field.is_none() && current == table {
                return Some((number + 1, column));
            }
            continue;
        }
        if let Some(field) = field {
            let written = trimmed
                .split('=')
                .next()
                .map(str::trim)
                .map(|k| k.trim_matches('"'));
            if current == table && written == Some(field) && trimmed.contains('=') {
                return Some((number + 1, column));
            }
        }
    }
    None
}

/// The table name of a `[name]` or `[[name]]` header line.
fn header(line: &str) -> Option<String> {
    let line = line.split('#').next()?.trim();
    let inner = line
        .strip_prefix("[[")
        .and_then(|l| l.strip_suffix("]]"))
        .or_else(|| line.strip_prefix('[').and_then(|l| l.strip_suffix(']')))?;
    Some(inner.trim().to_string())
}
