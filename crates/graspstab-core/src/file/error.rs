//! [`FileError`]: what is wrong in a grasp file, and where.

use std::fmt;

/// An error in a grasp file: the file, the position (1-based line and column, when known),
/// the key path it is about (`finger[2].joint[1].stiffness`: tables of `[[finger]]` and
/// `[[finger.joint]]` counted from 1, elements of number arrays from 0) and the reason.
///
/// Displayed as `file:line:column: key: reason`.
///
/// ```
/// use graspstab_core::file::FileError;
/// let e = FileError {
///     file: "grasp.toml".into(),
///     line: Some(12),
///     column: Some(3),
///     key: "finger[1].joint[2].mass".into(),
///     reason: "a link mass must be >= 0 (got -1)".into(),
/// };
/// assert_eq!(e.to_string(), "grasp.toml:12:3: finger[1].joint[2].mass: a link mass must be >= 0 (got -1)");
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FileError {
    /// The file name as given (the `origin`).
    pub file: String,
    /// 1-based line, when the error has a position in the file.
    pub line: Option<usize>,
    /// 1-based column (in characters), when the error has a position in the file.
    pub column: Option<usize>,
    /// The key path, e.g. `finger[2].contact.force[1]`; empty for whole-file errors.
    pub key: String,
    /// What is wrong.
    pub reason: String,
}

impl fmt::Display for FileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
            if let Some(column) = self.column {
                write!(f, ":{column}")?;
            }
        }
        if !self.key.is_empty() {
            write!(f, ": {}", self.key)?;
        }
        write!(f, ": {}", self.reason)
    }
}

impl std::error::Error for FileError {}

/// A 1-based (line, column) position in the file.
pub(crate) type Position = (usize, usize);

/// Turns byte offsets into 1-based lines and character columns.
#[derive(Clone, Debug)]
pub(crate) struct LineIndex<'a> {
    text: &'a str,
    line_starts: Vec<usize>,
}

impl<'a> LineIndex<'a> {
    pub(crate) fn new(text: &'a str) -> Self {
        let mut line_starts = vec![0];
        line_starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        LineIndex { text, line_starts }
    }

    /// The position of byte `offset` (clamped to the text).
    pub(crate) fn position(&self, offset: usize) -> Position {
        let offset = offset.min(self.text.len());
        let line = self.line_starts.partition_point(|&s| s <= offset).max(1);
        let start = self.line_starts.get(line - 1).copied().unwrap_or(0);
        let column = self
            .text
            .get(start..offset)
            .map_or(offset - start, |s| s.chars().count())
            + 1;
        (line, column)
    }
}

/// The known key closest to `unknown` (Damerau-Levenshtein distance, ties to the first),
/// for "did you mean ...?" (any distance: callers that list keys decide what is close).
pub(crate) fn closest<'k>(unknown: &str, known: &[&'k str]) -> Option<&'k str> {
    known
        .iter()
        .map(|k| (strsim::damerau_levenshtein(unknown, k), *k))
        .min_by_key(|(d, _)| *d)
        .map(|(_, k)| k)
}

/// The known key that `unknown` is plausibly a typo of: at most 1 edit plus one per
/// 3 characters (`stifness` → `stiffness`, `positon_deg` → `position_deg`), or the
/// known key is a prefix of it (`mass_kg` → `mass`).
pub(crate) fn plausible<'k>(unknown: &str, known: &[&'k str]) -> Option<&'k str> {
    let k = closest(unknown, known)?;
    let limit = 1 + unknown.chars().count() / 3;
    let close = strsim::damerau_levenshtein(unknown, k) <= limit;
    let prefix = known.iter().find(|k| unknown.starts_with(**k));
    if close {
        Some(k)
    } else {
        prefix.copied()
    }
}

/// The reason text of an unknown key: a "did you mean" suggestion when one is plausible,
/// and always the keys this table takes.
pub(crate) fn unknown_key_reason(unknown: &str, known: &[&str]) -> String {
    if known.is_empty() {
        return format!("unknown key `{unknown}`: this table takes no keys");
    }
    match plausible(unknown, known) {
        Some(k) => format!(
            "unknown key `{unknown}`; did you mean `{k}`? (known keys here: {})",
            known.join(", ")
        ),
        None => format!(
            "unknown key `{unknown}` (known keys here: {})",
            known.join(", ")
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_are_one_based_lines_and_character_columns() {
        let idx = LineIndex::new("ab\nκ = 1\n");
        assert_eq!(idx.position(0), (1, 1));
        assert_eq!(idx.position(3), (2, 1));
        // 'κ' is two bytes: the '=' is the third character of line 2 (column 3).
        assert_eq!(idx.position(6), (2, 3));
    }

    #[test]
    fn suggests_the_closest_key() {
        assert_eq!(
            closest("stifness", &["mass", "stiffness", "com"]),
            Some("stiffness")
        );
        assert!(unknown_key_reason("masss", &["mass", "com"]).contains("did you mean `mass`?"));
        assert!(unknown_key_reason("mass_kg", &["mass", "com"]).contains("did you mean `mass`?"));
        let far = unknown_key_reason("colour", &["mass", "com"]);
        assert!(!far.contains("did you mean") && far.contains("known keys here: mass, com"));
    }
}
