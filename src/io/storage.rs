//! Reader for OpenSim storage files: `.sto` and `.mot` (CMC/IK/GRF results, SIMM motion files).
//!
//! # Format accepted
//!
//! ```text
//! subject01_walk1_Kinematics_q      <- name line (first header line, if it is not a key)
//! version=1                         <- key=value header lines, in any order
//! nRows=54
//! nColumns=24                       <- counts the time column
//! inDegrees=yes
//! Units are S.I. units ...          <- free description lines
//! endheader
//! time  pelvis_tilt  ...            <- column labels, tab- or space-separated, `time` first
//! 0.83  4.166  ...                  <- one row per line, tab- or space-separated numbers
//! ```
//!
//! Header rules (from OpenSim's `Storage::parseHeaders` and `DelimFileAdapter::extendRead`):
//!
//! * Every header line is trimmed of leading/trailing spaces and tabs (GRF `.mot` files carry
//!   trailing tabs). Empty lines are skipped anywhere (header, before the labels, between rows).
//! * The header ends at the first line whose first word is `endheader`. A file without it is
//!   refused.
//! * `key=value` lines are header entries (split at the first `=`, both sides trimmed).
//!   SIMM-style `key value` lines are entries too for the keys OpenSim knows, spelled exactly
//!   (`name`, `datarows`, `datacolumns`, `nr`, `nc`, `nRows`, `nColumns`, `range`, `units`,
//!   `version`, `inDegrees`, `otherdata`, `wrap`, `event`, `enforce_loops`,
//!   `enforce_constraints`, `calc_derivatives`), e.g. `datacolumns 165`, `range 0.5 4.0`.
//! * The first non-empty header line, unless it is an entry, is the file's name.
//! * Row/column counts: `nRows`, `nr` or `datarows`; `nColumns`, `nc` or `datacolumns` (the
//!   column count includes `time`). All are optional. When present in a version 0/1 file (no
//!   `version` line, or `version=1`) they must agree with the data (see [`Storage::parse`]).
//! * `inDegrees=yes|y|no|n` (case-insensitive). When absent, the exact description lines
//!   `Angles are in degrees.` / `Angles are in radians.` are honoured (OpenSim does this for
//!   version-0 files). Any other value of `inDegrees` is refused: OpenSim would read
//!   `inDegrees=true` as *radians* (it only recognises `yes`/`y`).
//! * `DataType=double` is accepted (version 3 files written by `STOFileAdapter`); other data
//!   types (`Vec3`, `SpatialVec`, ...) are refused.
//!
//! The meaning of `key=value` entries (`nRows`, `inDegrees`, ...) is looked up
//! case-insensitively (OpenSim is case-sensitive and silently ignores e.g.
//! `indegrees=yes`; honouring it is never worse, and the angle unit is checked against the data
//! anyway by [`resolve_angle_unit`](crate::trial::angle_units::resolve_angle_unit)).

use crate::error::Hint;
use std::collections::HashMap;
use std::fmt;
use std::path::Path;

/// Tolerance of [`Storage::nearest_row`] at both ends of the data range, in seconds.
pub const TIME_TOLERANCE: f64 = 1e-9;

/// A precise error about a storage file: which file, which line (1-based), which column, what is
/// wrong and, when possible, how to fix it.
#[derive(Debug, Clone, PartialEq)]
pub struct StorageError {
    /// File path as given, or `"<request>"` for data that did not come from a file.
    pub source: String,
    /// 1-based line in the file.
    pub line: Option<usize>,
    /// Column label concerned (`"time"` for the time column).
    pub column: Option<String>,
    /// What is wrong, in one sentence.
    pub message: String,
    /// How to fix it, if there is something to say (may name options: rendered per surface).
    pub hint: Option<Hint>,
}

impl StorageError {
    /// An error about `source` with no line or column.
    pub fn new(source: impl Into<String>, message: impl Into<String>) -> StorageError {
        StorageError {
            source: source.into(),
            line: None,
            column: None,
            message: message.into(),
            hint: None,
        }
    }

    /// The same error, at 1-based line `line`.
    pub fn at_line(mut self, line: usize) -> StorageError {
        self.line = Some(line);
        self
    }

    /// The same error, about column `label`.
    pub fn in_column(mut self, label: impl Into<String>) -> StorageError {
        self.column = Some(label.into());
        self
    }

    /// The same error, with a hint on how to fix it.
    pub fn with_hint(mut self, hint: impl Into<Hint>) -> StorageError {
        self.hint = Some(hint.into());
        self
    }
}

impl fmt::Display for StorageError {
    /// `file:line: column 'x': message (hint)`, leaving out the parts that are absent.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.source)?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
        }
        write!(f, ": ")?;
        if let Some(column) = &self.column {
            write!(f, "column '{column}': ")?;
        }
        write!(f, "{}", self.message)?;
        if let Some(hint) = &self.hint {
            write!(f, " ({hint})")?;
        }
        Ok(())
    }
}

impl std::error::Error for StorageError {}

/// Options of [`Storage::parse_with`] / [`Storage::read_with`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ParseOptions {
    /// Accept duplicate column labels by renaming the later copies the way OpenSim's
    /// `Storage::makeStorageLabelsUnique` does: the second `x` becomes `1_x` (the third `2_x`,
    /// skipping names already taken). This is how OpenSim names the second force plate
    /// (`1_ground_force_vx`). Off by default: duplicate labels are kept as they are and listed
    /// in [`Storage::duplicate_labels`]; whoever reads the file by name refuses a duplicated
    /// label it uses ([`Storage::refuse_duplicate`]) and warns about those it does not use
    /// ([`Storage::unused_duplicates_warning`]).
    pub rename_duplicate_labels: bool,
}

/// A column label that occurs more than once in a file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DuplicateLabel {
    pub label: String,
    /// 1-based column numbers of every copy, counting time as column 1.
    pub columns: Vec<usize>,
}

/// The contents of an OpenSim storage file: header, column labels, time and data columns.
#[derive(Debug, Clone, PartialEq)]
pub struct Storage {
    /// File path as given, or `"<request>"`, for messages.
    pub source: String,
    /// First header line (e.g. `"subject01_walk1_Kinematics_q"`); empty if the first line is
    /// a key.
    pub name: String,
    /// Header entries (`key=value` lines and SIMM `key value` lines), in file order, trimmed.
    pub header: Vec<(String, String)>,
    /// The header's `inDegrees` (or `Angles are in ...` line), if present. Set to
    /// `Some(false)` by [`Storage::convert_to_radians`].
    pub in_degrees: Option<bool>,
    /// Column labels after `time`.
    pub labels: Vec<String>,
    /// Time of each row, strictly increasing, at least one row.
    pub time: Vec<f64>,
    /// Column-major data, one `Vec` (of `time.len()` finite values) per label.
    columns: Vec<Vec<f64>>,
    /// Labels that occur more than once (kept as they are; a reader by name must not use them).
    pub duplicate_labels: Vec<DuplicateLabel>,
}

/// Header keys recognised in SIMM style (`key value`, no `=`), case-sensitive as in OpenSim
/// (so the description line `Units are S.I. units` is not a `units` entry).
const SIMM_KEYS: &[&str] = &[
    "name",
    "datarows",
    "datacolumns",
    "nr",
    "nc",
    "nRows",
    "nColumns",
    "range",
    "Range",
    "units",
    "version",
    "inDegrees",
    "otherdata",
    "wrap",
    "Wrap",
    "WRAP",
    "event",
    "enforce_loops",
    "enforce_constraints",
    "calc_derivatives",
];

/// A row or column count announced in the header.
struct Count {
    key: String,
    value: usize,
    line: usize,
}

/// The text of a file, for [`Storage::read`] and the ExternalLoads reader. Invalid UTF-8 (e.g.
/// a Latin-1 `°` in a description line) is replaced, never fatal: data must be ASCII numbers.
pub(crate) fn read_text(path: &Path) -> Result<String, StorageError> {
    let source = path.display().to_string();
    match std::fs::read(path) {
        Ok(bytes) => Ok(String::from_utf8_lossy(&bytes).into_owned()),
        Err(e) => {
            let err = StorageError::new(source, format!("cannot read the file: {e}"));
            Err(if e.kind() == std::io::ErrorKind::NotFound {
                err.with_hint(
                    "check the path; relative paths are relative to the working directory",
                )
            } else {
                err
            })
        }
    }
}

/// Split a label or data line into fields. Tab-separated lines are split at tabs (so a label may
/// contain spaces, as in OpenSim's `STOFileAdapter`), other lines at runs of spaces. Returns the
/// fields and, for a tab-separated line, the 0-based index of the first empty field between two
/// non-empty ones (`a\t\tb`), which is an error in a data row.
fn split_fields(line: &str) -> (Vec<&str>, Option<usize>) {
    let mut fields = Vec::new();
    let empty = split_fields_into(line, &mut fields);
    (fields, empty)
}

/// [`split_fields`] into a buffer the caller reuses from row to row (no allocation per row of
/// the rows [`plain_row`] leaves to the general path).
fn split_fields_into<'a>(line: &'a str, fields: &mut Vec<&'a str>) -> Option<usize> {
    fields.clear();
    if line.contains('\t') {
        fields.extend(line.split('\t').map(str::trim));
        while fields.last() == Some(&"") {
            fields.pop();
        }
        let lead = fields.iter().take_while(|f| f.is_empty()).count();
        fields.drain(..lead);
        fields.iter().position(|f| f.is_empty())
    } else {
        fields.extend(line.split_whitespace());
        None
    }
}

/// A hint for a token that is not a number.
fn number_hint(token: &str) -> Option<String> {
    if token.contains(',') && token.replace(',', ".").parse::<f64>().is_ok() {
        Some("use '.' as the decimal separator".to_string())
    } else if token.contains('#') {
        Some("this looks like a Windows NaN (1.#QNAN/1.#IND): the value is missing".to_string())
    } else {
        None
    }
}

/// Reads a data row of exactly `n_fields` tab-separated plain decimals (`-101.5119767`: sign,
/// digits, at most one point; spaces around a value, trailing tabs) into `values`, and says
/// whether it could. Any other row — another separator, an exponent, an empty field, a wrong
/// count, anything not a number — is left to the general path, which reads it (or says what
/// is wrong) as before; what this one reads is what the general path would, bit for bit.
fn plain_row(line: &str, n_fields: usize, values: &mut Vec<f64>) -> bool {
    values.clear();
    let b = line.as_bytes();
    let mut i = 0;
    loop {
        let j = b[i..]
            .iter()
            .position(|&c| c == b'\t')
            .map_or(b.len(), |p| i + p);
        let field = trim_spaces(&line[i..j]);
        if field.is_empty() {
            // only the row's trailing tabs (after at least one) may leave empty fields
            return values.len() == n_fields
                && i > 0
                && b[i..].iter().all(|&c| matches!(c, b'\t' | b' ' | b'\r'));
        }
        if values.len() == n_fields {
            return false;
        }
        match plain_decimal(field) {
            Some(v) => values.push(v),
            None => return false,
        }
        if j == b.len() {
            return values.len() == n_fields && i > 0;
        }
        i = j + 1;
    }
}

/// `s` without the spaces (and carriage returns) at either end.
fn trim_spaces(s: &str) -> &str {
    s.trim_matches(|c| c == ' ' || c == '\r')
}

/// Powers of ten exact in binary64 (10^22 is the largest).
const EXACT_POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// A plain decimal (`-101.5119767`: sign, digits, at most one point, at least one digit) as
/// `str::parse::<f64>` reads it, or None for anything else. Its digits m < 2^53 with k ≤ 22 of
/// them after the point give m / 10^k, both exact in binary64, so one correctly rounded
/// division is the correctly rounded value that `parse` gives (Clinger's fast path). Longer
/// ones (CMC writes 20 significant digits, zero-padded) go to `parse`, their fraction's
/// trailing zeros cut: the same number, within the digits its fast path reads.
fn plain_decimal(token: &str) -> Option<f64> {
    let b = token.as_bytes();
    let (negative, digits) = match b.first()? {
        b'-' => (true, &b[1..]),
        b'+' => (false, &b[1..]),
        _ => (false, b),
    };
    let (mut m, mut long, mut n, mut point) = (0u64, false, 0usize, None);
    for (idx, &c) in digits.iter().enumerate() {
        let d = c.wrapping_sub(b'0');
        if d < 10 {
            n += 1;
            if m < 1 << 53 {
                m = m * 10 + u64::from(d);
            } else {
                long = true;
            }
        } else if c == b'.' && point.is_none() {
            point = Some(idx);
        } else {
            return None;
        }
    }
    if n == 0 {
        return None;
    }
    let k = point.map_or(0, |p| digits.len() - p - 1);
    if !long && m < 1 << 53 && k < EXACT_POW10.len() {
        let v = m as f64 / EXACT_POW10[k];
        return Some(if negative { -v } else { v });
    }
    let mut end = b.len();
    if point.is_some() {
        while b[end - 1] == b'0' && b[end - 2] != b'.' {
            end -= 1;
        }
    }
    token[..end].parse::<f64>().ok().filter(|v| v.is_finite())
}

/// Parse one value; `label` names the column in errors.
fn parse_value(token: &str, source: &str, line: usize, label: &str) -> Result<f64, StorageError> {
    match token.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(v) => {
            let what = if v.is_nan() { "NaN" } else { "infinite" };
            Err(
                StorageError::new(source, format!("value '{token}' is {what}"))
                    .at_line(line)
                    .in_column(label)
                    .with_hint(
                        "every value must be a finite number; OpenSim writes NaN for missing \
                         data (e.g. marker gaps): fill or cut the gap",
                    ),
            )
        }
        Err(_) => {
            let mut err = StorageError::new(source, format!("not a number: '{token}'"))
                .at_line(line)
                .in_column(label);
            err.hint = number_hint(token).map(Hint::from);
            Err(err)
        }
    }
}

fn parse_count(value: &str, key: &str, source: &str, line: usize) -> Result<usize, StorageError> {
    value.parse::<usize>().map_err(|_| {
        StorageError::new(
            source,
            format!("header '{key}' must be a non-negative integer, found '{value}'"),
        )
        .at_line(line)
    })
}

/// Rename duplicate labels exactly like OpenSim's `Storage::makeStorageLabelsUnique`
/// (the labels include `time` at index 0, as OpenSim's do).
fn make_labels_unique(labels: &mut [String]) {
    for i in 0..labels.len() {
        let first = labels.iter().position(|l| *l == labels[i]);
        if first != Some(i) {
            let mut c = 1;
            let new_name = loop {
                let candidate = format!("{c}_{}", labels[i]);
                if !labels.contains(&candidate) {
                    break candidate;
                }
                c += 1;
            };
            labels[i] = new_name;
        }
    }
}

/// Labels occurring more than once; `offset` is added to the 0-based index of each copy.
fn duplicates_of(labels: &[String], offset: usize) -> Vec<DuplicateLabel> {
    let mut out: Vec<DuplicateLabel> = Vec::new();
    let mut first: HashMap<&str, usize> = HashMap::new();
    for (i, label) in labels.iter().enumerate() {
        match first.get(label.as_str()) {
            Some(&j) => match out.iter_mut().find(|d| d.label == *label) {
                Some(d) => d.columns.push(i + offset),
                None => out.push(DuplicateLabel {
                    label: label.clone(),
                    columns: vec![j + offset, i + offset],
                }),
            },
            None => {
                first.insert(label, i);
            }
        }
    }
    out
}

impl Storage {
    /// Parse the text of a `.sto`/`.mot` file; `source` names it in errors.
    ///
    /// Errors (each with file, 1-based line and column label where they apply):
    /// no `endheader`; no column labels; first label not `time` (case-insensitive); a row with
    /// too few or too many
    /// values; a value that is not a number, NaN or infinite; time not strictly increasing; no
    /// data rows; a malformed `nRows`/`nColumns`/`inDegrees`/`version`/`DataType` entry; and, in
    /// version 0/1 files, `nRows`/`nColumns` disagreeing with the data. Duplicate labels are
    /// not an error here: they are listed in [`Storage::duplicate_labels`] (see
    /// [`ParseOptions::rename_duplicate_labels`]).
    ///
    /// On that last check: OpenSim's legacy reader (used for every version 0/1 `.sto`/`.mot`)
    /// only warns when `nColumns` differs from the number of labels, but it then reads exactly
    /// `nRows` rows of `nColumns − 1` values as a stream of whitespace-separated tokens,
    /// ignoring line breaks. A wrong `nColumns` therefore shifts every value into the wrong
    /// column, a too-large `nRows` makes it read past the end (garbage rows), a too-small one
    /// silently drops rows. We would read such a file differently from OpenSim, so a mismatch is
    /// surely wrong and refused. Version ≥ 2 files are read by OpenSim's `STOFileAdapter`,
    /// which ignores these entries (plain metadata), so they are not checked there. Missing
    /// counts are tolerated (we count the data). Duplicate time stamps are refused too although
    /// the legacy reader silently keeps only the later row.
    pub fn parse(text: &str, source: &str) -> Result<Storage, StorageError> {
        Storage::parse_with(text, source, &ParseOptions::default())
    }

    /// [`Storage::parse`] with options.
    pub fn parse_with(
        text: &str,
        source: &str,
        options: &ParseOptions,
    ) -> Result<Storage, StorageError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let lines: Vec<&str> = text.lines().collect();
        let err = |message: String| StorageError::new(source, message);

        // ---- header ----
        let mut name = String::new();
        let mut header: Vec<(String, String)> = Vec::new();
        let mut in_degrees_key: Option<bool> = None;
        let mut in_degrees_sentence: Option<bool> = None;
        let mut version: Option<i64> = None;
        let mut row_counts: Vec<Count> = Vec::new();
        let mut column_counts: Vec<Count> = Vec::new();
        let mut first_line = true;
        let mut end_header: Option<usize> = None;
        let mut label_like_line: Option<usize> = None;

        for (idx, raw) in lines.iter().enumerate() {
            let lineno = idx + 1;
            let line = raw.trim();
            if line.is_empty() {
                continue;
            }
            let first_word = line.split([' ', '\t', '=']).next().unwrap_or("");
            if first_word == "endheader" {
                end_header = Some(idx);
                break;
            }
            if label_like_line.is_none() && first_word.eq_ignore_ascii_case("time") {
                label_like_line = Some(lineno);
            }
            let entry = if let Some(eq) = line.find('=') {
                let key = line[..eq].trim();
                (!key.is_empty()).then(|| (key.to_string(), line[eq + 1..].trim().to_string()))
            } else {
                let key = first_word;
                SIMM_KEYS
                    .contains(&key)
                    .then(|| (key.to_string(), line[key.len()..].trim().to_string()))
            };
            let was_first = first_line;
            first_line = false;
            let Some((key, value)) = entry else {
                if was_first {
                    name = line.to_string();
                } else if line == "Angles are in degrees." {
                    in_degrees_sentence = Some(true);
                } else if line == "Angles are in radians." {
                    in_degrees_sentence = Some(false);
                }
                continue;
            };
            match key.to_ascii_lowercase().as_str() {
                "nrows" | "nr" | "datarows" => row_counts.push(Count {
                    value: parse_count(&value, &key, source, lineno)?,
                    key: key.clone(),
                    line: lineno,
                }),
                "ncolumns" | "nc" | "datacolumns" => column_counts.push(Count {
                    value: parse_count(&value, &key, source, lineno)?,
                    key: key.clone(),
                    line: lineno,
                }),
                "version" => {
                    version = Some(value.parse::<i64>().map_err(|_| {
                        err(format!(
                            "header 'version' must be an integer, found '{value}'"
                        ))
                        .at_line(lineno)
                    })?)
                }
                "indegrees" => {
                    in_degrees_key = Some(match value.to_ascii_lowercase().as_str() {
                        "yes" | "y" => true,
                        "no" | "n" => false,
                        _ => {
                            return Err(err(format!(
                                "header 'inDegrees' must be yes or no, found '{value}'"
                            ))
                            .at_line(lineno)
                            .with_hint(
                                "OpenSim reads only 'yes'/'y' as degrees and anything else as \
                                 radians; write inDegrees=yes or inDegrees=no",
                            ))
                        }
                    })
                }
                "datatype" if value != "double" => {
                    return Err(err(format!(
                        "DataType={value} is not supported: only scalar columns \
                         (DataType=double) can be read"
                    ))
                    .at_line(lineno)
                    .with_hint("flatten the table into x/y/z columns in OpenSim first"));
                }
                _ => {}
            }
            header.push((key, value));
        }

        let Some(end_header) = end_header else {
            let mut e = err("no 'endheader' line: the header never ends".to_string());
            e.hint = Some(Hint::from(match label_like_line {
                Some(l) => format!(
                    "line {l} looks like the column labels; put a line 'endheader' before it"
                ),
                None => "an OpenSim storage file has header lines, then a line 'endheader', \
                         then the column labels (time first) and the data rows"
                    .to_string(),
            }));
            return Err(e);
        };
        let in_degrees = in_degrees_key.or(in_degrees_sentence);
        // Version 0/1 files are read by OpenSim's legacy reader, which trusts nRows/nColumns.
        let legacy = version.unwrap_or(0) <= 1;

        // ---- column labels ----
        let Some(label_idx) = (end_header + 1..lines.len()).find(|&i| !lines[i].trim().is_empty())
        else {
            return Err(err("no column labels after 'endheader'".to_string())
                .at_line(end_header + 1)
                .with_hint("the line after 'endheader' must hold the column labels, time first"));
        };
        let label_line = label_idx + 1;
        let (fields, _) = split_fields(lines[label_idx]);
        let mut all_labels: Vec<String> = fields
            .into_iter()
            .filter(|f| !f.is_empty())
            .map(str::to_string)
            .collect();
        if !all_labels[0].eq_ignore_ascii_case("time") {
            let first = all_labels[0].clone();
            let mut e = err(format!("the first column must be 'time', found '{first}'"))
                .at_line(label_line)
                .in_column(first.clone());
            e.hint = if first.parse::<f64>().is_ok() {
                Some("this looks like a data row: the column-label line is missing".into())
            } else {
                all_labels
                    .iter()
                    .position(|l| l.eq_ignore_ascii_case("time"))
                    .map(|k| format!("'time' is column {}; move it first", k + 1).into())
            };
            return Err(e);
        }
        // Duplicate labels: renamed on request, else kept and listed (refused where used).
        let mut duplicate_labels = duplicates_of(&all_labels, 1);
        if options.rename_duplicate_labels && !duplicate_labels.is_empty() {
            make_labels_unique(&mut all_labels);
            duplicate_labels.clear();
        }
        let n_fields = all_labels.len();
        if legacy {
            for c in &column_counts {
                if c.value != n_fields {
                    return Err(err(format!(
                        "header says {}={} but the label line (line {label_line}) has {n_fields} \
                         columns including time",
                        c.key, c.value
                    ))
                    .at_line(c.line)
                    .with_hint(
                        "the column count includes time; OpenSim reads nColumns-1 values per row, \
                         so a wrong count shifts the data: fix the header",
                    ));
                }
            }
        }

        // ---- data rows ----
        let mut time: Vec<f64> = Vec::new();
        let mut columns: Vec<Vec<f64>> = vec![Vec::new(); n_fields - 1];
        let mut previous_line = 0;
        let mut fields: Vec<&str> = Vec::with_capacity(n_fields);
        let mut values: Vec<f64> = Vec::with_capacity(n_fields);
        for (idx, raw) in lines.iter().enumerate().skip(label_idx + 1) {
            let lineno = idx + 1;
            // Most rows are tab-separated plain decimals: read in one pass; any other row
            // (and every error) by the general path below.
            let fast = plain_row(raw, n_fields, &mut values);
            let empty = if fast {
                None
            } else {
                split_fields_into(raw, &mut fields)
            };
            if !fast && fields.is_empty() {
                continue;
            }
            if !fast {
                if let Some(k) = empty {
                    return Err(err("empty value between two tabs".to_string())
                        .at_line(lineno)
                        .in_column(all_labels.get(k).cloned().unwrap_or_default()));
                }
                if fields.len() != n_fields {
                    let mut e = if fields.len() < n_fields {
                        err(format!(
                            "too few values: {} instead of {n_fields} (time + {} columns)",
                            fields.len(),
                            n_fields - 1
                        ))
                        .in_column(all_labels[fields.len()].clone())
                    } else {
                        err(format!(
                            "too many values: {} instead of {n_fields} (time + {} columns)",
                            fields.len(),
                            n_fields - 1
                        ))
                    };
                    e.line = Some(lineno);
                    if fields.len() < n_fields {
                        e.hint = Some("the row ends before this column".into());
                    }
                    return Err(e);
                }
            }
            let t = if fast {
                values[0]
            } else {
                parse_value(fields[0], source, lineno, &all_labels[0])?
            };
            if let Some(&prev) = time.last() {
                if t <= prev {
                    let e = err(format!(
                        "time {t} is not after the previous row's time {prev} (line \
                         {previous_line}): times must be strictly increasing"
                    ))
                    .at_line(lineno)
                    .in_column(all_labels[0].clone());
                    return Err(if t == prev {
                        e.with_hint(
                            "duplicate time stamp: OpenSim's legacy reader silently keeps only the \
                             later row, newer OpenSim refuses the file; remove one of the rows",
                        )
                    } else {
                        e
                    });
                }
            }
            time.push(t);
            if fast {
                for (column, &v) in columns.iter_mut().zip(&values[1..]) {
                    column.push(v);
                }
            } else {
                for (k, token) in fields[1..].iter().enumerate() {
                    columns[k].push(parse_value(token, source, lineno, &all_labels[k + 1])?);
                }
            }
            previous_line = lineno;
        }
        if time.is_empty() {
            return Err(err("no data rows after the column labels".to_string()).at_line(label_line));
        }
        if legacy {
            for c in &row_counts {
                if c.value != time.len() {
                    let e = err(format!(
                        "header says {}={} but the file has {} data rows",
                        c.key,
                        c.value,
                        time.len()
                    ))
                    .at_line(c.line);
                    return Err(if c.value > time.len() {
                        e.with_hint(
                            "the file may be truncated; OpenSim reads exactly that many rows",
                        )
                    } else {
                        e.with_hint(
                            "OpenSim reads exactly that many rows and would silently drop the \
                             rest: fix the header",
                        )
                    });
                }
            }
        }

        all_labels.remove(0);
        Ok(Storage {
            source: source.to_string(),
            name,
            header,
            in_degrees,
            labels: all_labels,
            time,
            columns,
            duplicate_labels,
        })
    }

    /// Read and parse a file (see [`Storage::parse`]); `source` is the path as given.
    pub fn read(path: &Path) -> Result<Storage, StorageError> {
        Storage::read_with(path, &ParseOptions::default())
    }

    /// [`Storage::read`] with options.
    pub fn read_with(path: &Path, options: &ParseOptions) -> Result<Storage, StorageError> {
        let text = read_text(path)?;
        Storage::parse_with(&text, &path.display().to_string(), options)
    }

    /// Build a storage from already-parsed columns (e.g. a JSON request), with the same
    /// validation as a file: labels unique, non-empty and not `time`; one column per label, each
    /// as long as `time`; at least one row; all values finite; time strictly increasing.
    /// `name` and `header` are empty, `in_degrees` is `None`.
    pub fn from_columns(
        source: &str,
        labels: Vec<String>,
        time: Vec<f64>,
        columns: Vec<Vec<f64>>,
    ) -> Result<Storage, StorageError> {
        let err = |message: String| StorageError::new(source, message);
        if labels.len() != columns.len() {
            return Err(err(format!(
                "{} labels but {} columns",
                labels.len(),
                columns.len()
            )));
        }
        for (i, label) in labels.iter().enumerate() {
            if label.trim().is_empty() {
                return Err(err(format!("label {} is empty", i + 1)));
            }
            if label.eq_ignore_ascii_case("time") {
                return Err(err(
                    "'time' must not be among the labels: time is given separately".to_string(),
                )
                .in_column(label.clone()));
            }
        }
        // Counting time as column 1, as in a file.
        let duplicate_labels = duplicates_of(&labels, 2);
        if time.is_empty() {
            return Err(err("no data rows: time is empty".to_string()).in_column("time"));
        }
        for (r, &t) in time.iter().enumerate() {
            if !t.is_finite() {
                return Err(err(format!("time of row {} is {t}", r + 1)).in_column("time"));
            }
            if r > 0 && t <= time[r - 1] {
                return Err(err(format!(
                    "time {t} of row {} is not after time {} of row {}: times must be strictly \
                     increasing",
                    r + 1,
                    time[r - 1],
                    r
                ))
                .in_column("time"));
            }
        }
        for (label, column) in labels.iter().zip(&columns) {
            if column.len() != time.len() {
                return Err(err(format!(
                    "column has {} values but time has {}",
                    column.len(),
                    time.len()
                ))
                .in_column(label.clone()));
            }
            if let Some(r) = column.iter().position(|v| !v.is_finite()) {
                return Err(err(format!("value of row {} is {}", r + 1, column[r]))
                    .in_column(label.clone())
                    .with_hint("every value must be a finite number"));
            }
        }
        Ok(Storage {
            source: source.to_string(),
            name: String::new(),
            header: Vec::new(),
            in_degrees: None,
            labels,
            time,
            columns,
            duplicate_labels,
        })
    }

    /// The duplicate-label record of `label`, if it occurs more than once.
    pub fn duplicate(&self, label: &str) -> Option<&DuplicateLabel> {
        self.duplicate_labels.iter().find(|d| d.label == label)
    }

    /// The error for a duplicated label that is needed as `what` (e.g. "model coordinate").
    pub fn refuse_duplicate(&self, d: &DuplicateLabel, what: &str) -> StorageError {
        let cols: Vec<String> = d.columns.iter().map(usize::to_string).collect();
        StorageError::new(
            self.source.clone(),
            format!(
                "column label '{}' is the {what} '{}' and occurs {} times (columns {}, counting \
                 time as 1): which one holds it is ambiguous",
                d.label,
                d.label,
                d.columns.len(),
                cols.join(", ")
            ),
        )
        .in_column(d.label.clone())
        .with_hint(format!(
            "keep one column labelled '{}' and rename or delete the others (OpenSim would rename \
             the later copies 1_{}, 2_{}, ...)",
            d.label, d.label, d.label
        ))
    }

    /// A warning listing the duplicated labels that `used` says are not read (none: `None`).
    pub fn unused_duplicates_warning(&self, used: impl Fn(&str) -> bool) -> Option<String> {
        let unused: Vec<String> = self
            .duplicate_labels
            .iter()
            .filter(|d| !used(&d.label))
            .map(|d| {
                let cols: Vec<String> = d.columns.iter().map(usize::to_string).collect();
                format!("'{}' (columns {})", d.label, cols.join(", "))
            })
            .collect();
        if unused.is_empty() {
            return None;
        }
        Some(format!(
            "{}: {} duplicate column label(s) ignored, as their columns are not used: {}",
            self.source,
            unused.len(),
            unused.join(", ")
        ))
    }

    /// The column labelled `label` (exact, case-sensitive match), if any.
    pub fn column(&self, label: &str) -> Option<&[f64]> {
        self.column_index(label).map(|i| self.column_at(i))
    }

    /// Index (into [`Storage::labels`]) of the column labelled `label`, if any.
    pub fn column_index(&self, label: &str) -> Option<usize> {
        self.labels.iter().position(|l| l == label)
    }

    /// Column `index` (into [`Storage::labels`]). Panics if `index >= labels.len()`.
    pub fn column_at(&self, index: usize) -> &[f64] {
        &self.columns[index]
    }

    /// Number of data rows (at least 1).
    pub fn n_rows(&self) -> usize {
        self.time.len()
    }

    /// Value of the header entry `key` (case-insensitive; the last one if repeated).
    pub fn header_value(&self, key: &str) -> Option<&str> {
        self.header
            .iter()
            .rev()
            .find(|(k, _)| k.eq_ignore_ascii_case(key))
            .map(|(_, v)| v.as_str())
    }

    /// Row index nearest to `t` (the earlier row at an exact midpoint). Err if `t` is not
    /// finite or outside [first, last] time with a tolerance of [`TIME_TOLERANCE`], the error
    /// saying the data range.
    pub fn nearest_row(&self, t: f64) -> Result<usize, StorageError> {
        let first = self.time[0];
        let last = self.time[self.time.len() - 1];
        if !t.is_finite() || t < first - TIME_TOLERANCE || t > last + TIME_TOLERANCE {
            return Err(StorageError::new(
                self.source.clone(),
                format!("time {t} s is outside the data range {first} to {last} s"),
            )
            .in_column("time"));
        }
        let i = self.time.partition_point(|&x| x < t);
        Ok(if i == 0 {
            0
        } else if i == self.time.len() || t - self.time[i - 1] <= self.time[i] - t {
            i - 1
        } else {
            i
        })
    }

    /// Multiply the columns `rotational` (labels; those not in the file are skipped) by π/180,
    /// exactly `x * (std::f64::consts::PI / 180.0)` (OpenSim's `SimTK_DEGREE_TO_RADIAN` is the
    /// same constant π/180), and set `in_degrees` to `Some(false)`. Apply it to a q file and to
    /// its u and udot files alike (see [`check_rate_unit`](crate::trial::angle_units::check_rate_unit)).
    pub fn convert_to_radians(&mut self, rotational: &[&str]) {
        const DEG_TO_RAD: f64 = std::f64::consts::PI / 180.0;
        for label in rotational {
            if let Some(i) = self.column_index(label) {
                for x in &mut self.columns[i] {
                    *x *= DEG_TO_RAD;
                }
            }
        }
        self.in_degrees = Some(false);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const STO: &str = "Coordinates\nversion=1\nnRows=3\nnColumns=3\ninDegrees=yes\n\n\
                       Units are S.I. units (second, meters, Newtons, ...)\n\
                       Angles are in degrees.\n\nendheader\n\
                       time\tknee\tpelvis_tx\n\
                       0.0\t10.0\t0.5\n0.1\t20.0\t0.6\n0.2\t-70.0\t0.7\n";

    fn parse_err(text: &str) -> StorageError {
        Storage::parse(text, "t.sto").expect_err("should fail")
    }

    #[test]
    fn opensim_sto_style() {
        let s = Storage::parse(STO, "t.sto").unwrap();
        assert_eq!(s.name, "Coordinates");
        assert_eq!(s.in_degrees, Some(true));
        assert_eq!(s.labels, ["knee", "pelvis_tx"]);
        assert_eq!(s.time, [0.0, 0.1, 0.2]);
        assert_eq!(s.column("knee").unwrap(), [10.0, 20.0, -70.0]);
        assert_eq!(s.column_index("pelvis_tx"), Some(1));
        assert_eq!(s.column_at(1), [0.5, 0.6, 0.7]);
        assert_eq!(s.column("Knee"), None);
        assert_eq!(s.n_rows(), 3);
        assert_eq!(s.header_value("nrows"), Some("3"));
        assert_eq!(
            s.header,
            [
                ("version".to_string(), "1".to_string()),
                ("nRows".to_string(), "3".to_string()),
                ("nColumns".to_string(), "3".to_string()),
                ("inDegrees".to_string(), "yes".to_string()),
            ]
        );
    }

    #[test]
    fn grf_style_trailing_tabs_and_no_final_newline() {
        let text = "walk_grf.mot\t\t\t\nversion=1\t\t\t\nnRows=2\t\t\t\nnColumns=3\t\t\t\n\
                    inDegrees=yes\t\t\t\nendheader\t\t\t\ntime\tf_vx\tf_vy\n0\t1.5\t-2\n0.0017\t3\t4e2";
        let s = Storage::parse(text, "g.mot").unwrap();
        assert_eq!(s.name, "walk_grf.mot");
        assert_eq!(s.header_value("nColumns"), Some("3"));
        assert_eq!(s.column("f_vy").unwrap(), [-2.0, 400.0]);
    }

    #[test]
    fn cmc_style_padded_values_crlf() {
        let text = "Speeds\r\nversion=1\r\nnRows=2\r\nnColumns=2\r\ninDegrees=no\r\nendheader\r\n\
                    time\thip\r\n      0.53000000\t     -7.15426501\r\n      0.53100000\t     -7.44\r\n";
        let s = Storage::parse(text, "u.sto").unwrap();
        assert_eq!(s.in_degrees, Some(false));
        assert_eq!(s.time, [0.53, 0.531]);
        assert_eq!(s.column("hip").unwrap(), [-7.15426501, -7.44]);
    }

    #[test]
    fn simm_motion_style() {
        let text =
            "First trial\nnRows=2\nnColumns=3\n\n# SIMM Motion File Header:\nname first trial\n\
                    datacolumns 3\ndatarows 2\notherdata 1\nrange 0.500000 0.600000\nendheader\n\
                    time pelvis_tx knee\n0.5 0.58 19.25\n0.6 0.59 -20.5\n";
        let s = Storage::parse(text, "ik.mot").unwrap();
        assert_eq!(s.name, "First trial");
        assert_eq!(s.in_degrees, None);
        assert_eq!(s.header_value("name"), Some("first trial"));
        assert_eq!(s.header_value("range"), Some("0.500000 0.600000"));
        assert_eq!(s.header_value("datacolumns"), Some("3"));
        assert_eq!(s.labels, ["pelvis_tx", "knee"]);
        // datarows disagreeing is caught like nRows
        let bad = text.replace("datarows 2", "datarows 3");
        let e = parse_err(&bad);
        assert_eq!(e.line, Some(8));
        assert!(e.message.contains("datarows=3"), "{e}");
    }

    #[test]
    fn version3_sto_adapter_style() {
        // STOFileAdapter writes metadata sorted, DataType and version=3; counts are not checked.
        let text = "header line\ninDegrees=no\nnColumns=99\nnRows=1\nDataType=double\nversion=3\n\
                    OpenSimVersion=4.5\nendheader\ntime\tmy col\ta\n0\t1\t2\n1\t3\t4\n";
        let s = Storage::parse(text, "v3.sto").unwrap();
        assert_eq!(s.labels, ["my col", "a"]);
        assert_eq!(s.n_rows(), 2);
        let vec3 = text.replace("DataType=double", "DataType=Vec3");
        let e = parse_err(&vec3);
        assert_eq!(e.line, Some(5));
        assert!(e.message.contains("Vec3"));
    }

    #[test]
    fn header_without_name_or_version() {
        let text = "nRows=1\nendheader\nTime x\n0 1\n";
        let s = Storage::parse(text, "t.sto").unwrap();
        assert_eq!(s.name, "");
        assert_eq!(s.labels, ["x"]);
        // Angles sentence used when there is no inDegrees key
        let text = "n\nAngles are in radians.\nendheader\ntime x\n0 1\n";
        assert_eq!(Storage::parse(text, "t").unwrap().in_degrees, Some(false));
    }

    #[test]
    fn error_no_endheader() {
        let e = parse_err("name\nversion=1\ntime\tx\n0\t1\n");
        assert!(e.message.contains("endheader"));
        assert_eq!(e.line, None);
        assert!(e.hint.unwrap().to_string().contains("line 3"));
    }

    #[test]
    fn error_no_labels_and_no_rows() {
        let e = parse_err("n\nendheader\n\n");
        assert!(e.message.contains("no column labels"), "{e}");
        let e = parse_err("n\nendheader\ntime\tx\n\n");
        assert!(e.message.contains("no data rows"), "{e}");
        assert_eq!(e.line, Some(3));
    }

    #[test]
    fn error_no_time_column() {
        let e = parse_err("n\nendheader\nx\ttime\n1\t0\n");
        assert_eq!(e.line, Some(3));
        assert_eq!(e.column.as_deref(), Some("x"));
        assert!(e.message.contains("'time'"));
        assert!(e.hint.unwrap().to_string().contains("column 2"));
        let e = parse_err("n\nendheader\n0.1\t2\n");
        assert!(e
            .hint
            .unwrap()
            .to_string()
            .contains("label line is missing"));
    }

    #[test]
    fn duplicate_labels_kept_listed_or_renamed() {
        let text = "n\nendheader\ntime\tf\tg\tf\tf\n0\t1\t2\t3\t4\n";
        let s = Storage::parse(text, "t").unwrap();
        assert_eq!(s.labels, ["f", "g", "f", "f"]);
        assert_eq!(s.duplicate_labels.len(), 1);
        let d = s.duplicate("f").unwrap();
        assert_eq!(d.columns, [2, 4, 5]);
        assert!(s.duplicate("g").is_none());
        let e = s.refuse_duplicate(d, "model coordinate");
        assert_eq!(e.column.as_deref(), Some("f"));
        assert!(e.message.contains("columns 2, 4, 5"), "{e}");
        assert!(!e.to_string().contains("ParseOptions"), "{e}");
        assert!(e.hint.unwrap().to_string().contains("rename or delete"));
        let w = s.unused_duplicates_warning(|l| l == "g").unwrap();
        assert!(w.contains("'f' (columns 2, 4, 5)"), "{w}");
        assert!(s.unused_duplicates_warning(|l| l == "f").is_none());
        let opts = ParseOptions {
            rename_duplicate_labels: true,
        };
        let s = Storage::parse_with(text, "t", &opts).unwrap();
        assert_eq!(s.labels, ["f", "g", "1_f", "2_f"]);
        assert_eq!(s.column("2_f").unwrap(), [4.0]);
        assert!(s.duplicate_labels.is_empty());
    }

    #[test]
    fn error_row_length() {
        let e = parse_err("n\nendheader\ntime\ta\tb\n0\t1\t2\n1\t2\n");
        assert_eq!(e.line, Some(5));
        assert_eq!(e.column.as_deref(), Some("b"));
        assert!(e.message.contains("too few values: 2 instead of 3"), "{e}");
        let e = parse_err("n\nendheader\ntime a b\n0 1 2 3\n");
        assert_eq!(e.line, Some(4));
        assert!(e.message.contains("too many values: 4 instead of 3"), "{e}");
        let e = parse_err("n\nendheader\ntime\ta\tb\n0\t\t2\n");
        assert_eq!(e.column.as_deref(), Some("a"));
        assert!(e.message.contains("empty value"));
    }

    #[test]
    fn error_bad_values() {
        let e = parse_err("n\nendheader\ntime\ta\tb\n0\t1\tabc\n");
        assert_eq!((e.line, e.column.as_deref()), (Some(4), Some("b")));
        assert!(e.message.contains("not a number: 'abc'"));
        let e = parse_err("n\nendheader\ntime\ta\n0\t1,5\n");
        assert!(e.hint.unwrap().to_string().contains("decimal separator"));
        let e = parse_err("n\nendheader\ntime\ta\n0\tNaN\n");
        assert_eq!(e.column.as_deref(), Some("a"));
        assert!(e.message.contains("NaN"));
        let e = parse_err("n\nendheader\ntime\ta\n0\t1\n1\t-inf\n");
        assert_eq!(e.line, Some(5));
        assert!(e.message.contains("infinite"));
        let e = parse_err("n\nendheader\ntime\ta\nx\t1\n");
        assert_eq!(e.column.as_deref(), Some("time"));
    }

    #[test]
    fn error_time_not_increasing() {
        let e = parse_err("n\nendheader\ntime\ta\n0\t1\n0.2\t1\n0.1\t1\n");
        assert_eq!((e.line, e.column.as_deref()), (Some(6), Some("time")));
        assert!(
            e.message.contains("0.1") && e.message.contains("0.2") && e.message.contains("line 5")
        );
        let e = parse_err("n\nendheader\ntime\ta\n0\t1\n0\t2\n");
        assert!(e.hint.unwrap().to_string().contains("duplicate time"));
    }

    #[test]
    fn error_counts_disagree() {
        let e = parse_err(&STO.replace("nRows=3", "nRows=4"));
        assert_eq!(e.line, Some(3));
        assert!(
            e.message.contains("nRows=4") && e.message.contains("3 data rows"),
            "{e}"
        );
        assert!(e.hint.unwrap().to_string().contains("truncated"));
        let e = parse_err(&STO.replace("nRows=3", "nRows=2"));
        assert!(e.hint.unwrap().to_string().contains("drop"));
        let e = parse_err(&STO.replace("nColumns=3", "nColumns=2"));
        assert_eq!(e.line, Some(4));
        assert!(
            e.message.contains("nColumns=2") && e.message.contains("11"),
            "{e}"
        );
        let e = parse_err(&STO.replace("nRows=3", "nRows=three"));
        assert!(e.message.contains("non-negative integer"));
        // Missing counts are fine.
        let text = STO.replace("nRows=3\n", "").replace("nColumns=3\n", "");
        assert_eq!(Storage::parse(&text, "t").unwrap().n_rows(), 3);
    }

    #[test]
    fn error_bad_header_values() {
        let e = parse_err(&STO.replace("inDegrees=yes", "inDegrees=true"));
        assert_eq!(e.line, Some(5));
        assert!(e.hint.unwrap().to_string().contains("radians"));
        let e = parse_err(&STO.replace("version=1", "version=x"));
        assert_eq!(e.line, Some(2));
    }

    #[test]
    fn display_format() {
        let e = StorageError::new("f.sto", "bad")
            .at_line(3)
            .in_column("x")
            .with_hint("fix it");
        assert_eq!(e.to_string(), "f.sto:3: column 'x': bad (fix it)");
        assert_eq!(StorageError::new("f", "m").to_string(), "f: m");
    }

    #[test]
    fn nearest_row_rules() {
        let s = Storage::parse(STO, "t.sto").unwrap();
        assert_eq!(s.nearest_row(0.0).unwrap(), 0);
        assert_eq!(s.nearest_row(-1e-10).unwrap(), 0);
        assert_eq!(s.nearest_row(0.04).unwrap(), 0);
        assert_eq!(s.nearest_row(0.06).unwrap(), 1);
        assert_eq!(s.nearest_row(0.2 + 5e-10).unwrap(), 2);
        let e = s.nearest_row(0.3).unwrap_err();
        assert!(e.message.contains("0 to 0.2"), "{e}");
        assert!(s.nearest_row(-1e-6).is_err());
        assert!(s.nearest_row(f64::NAN).is_err());
    }

    #[test]
    fn from_columns_validation() {
        let ok = Storage::from_columns(
            "<request>",
            vec!["a".into()],
            vec![0.0, 1.0],
            vec![vec![1.0, 2.0]],
        )
        .unwrap();
        assert_eq!(ok.column("a").unwrap(), [1.0, 2.0]);
        let f = |labels: Vec<&str>, time: Vec<f64>, cols: Vec<Vec<f64>>| {
            Storage::from_columns(
                "<request>",
                labels.into_iter().map(String::from).collect(),
                time,
                cols,
            )
            .unwrap_err()
        };
        let dup = Storage::from_columns(
            "<request>",
            vec!["a".into(), "a".into()],
            vec![0.0],
            vec![vec![1.0], vec![1.0]],
        )
        .unwrap();
        assert_eq!(dup.duplicate("a").unwrap().columns, [2, 3]);
        assert!(f(vec!["a"], vec![0.0], vec![])
            .message
            .contains("1 labels but 0"));
        assert!(f(vec!["a"], vec![], vec![vec![]])
            .message
            .contains("no data rows"));
        assert!(f(vec!["a"], vec![0.0, 0.0], vec![vec![1.0, 1.0]])
            .message
            .contains("strictly increasing"));
        let e = f(vec!["a"], vec![0.0, 1.0], vec![vec![1.0]]);
        assert_eq!(e.column.as_deref(), Some("a"));
        assert!(f(vec!["a"], vec![0.0], vec![vec![f64::NAN]])
            .message
            .contains("NaN"));
        assert!(f(vec!["Time"], vec![0.0], vec![vec![1.0]])
            .message
            .contains("separately"));
        assert!(f(vec![" "], vec![0.0], vec![vec![1.0]])
            .message
            .contains("empty"));
        assert_eq!(f(vec!["a"], vec![], vec![vec![]]).source, "<request>");
    }
}
#[cfg(test)]
mod plain_row_tests {
    use super::{parse_value, plain_row, split_fields};

    /// What the general path reads from a row: its fields, each parsed by `str::parse`.
    fn general(line: &str, n: usize) -> Option<Vec<f64>> {
        let (fields, empty) = split_fields(line);
        if empty.is_some() || fields.len() != n {
            return None;
        }
        fields
            .iter()
            .map(|f| parse_value(f, "", 1, "").ok())
            .collect()
    }

    /// Every row the one-pass reader accepts, it reads bit for bit as the general path does;
    /// rows it leaves to the general path are those with anything unusual.
    #[test]
    fn plain_rows_read_as_the_general_path_reads_them() {
        // a small deterministic generator (xorshift)
        let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let pieces = ["", "-", "+", " ", "  ", "."];
        let mut accepted = 0;
        for _ in 0..20_000 {
            let n = 1 + (next() % 6) as usize;
            let mut line = String::new();
            for f in 0..n {
                if f > 0 {
                    line.push('\t');
                }
                let r = next();
                if r % 7 == 0 {
                    line.push_str(pieces[(r / 7 % 6) as usize]);
                }
                let int_digits = (next() % 21) as usize;
                for _ in 0..int_digits {
                    line.push(char::from(b'0' + (next() % 10) as u8));
                }
                if next() % 3 > 0 {
                    line.push('.');
                    let frac = (next() % 25) as usize;
                    for _ in 0..frac {
                        let d = if next() % 4 == 0 { 0 } else { next() % 10 };
                        line.push(char::from(b'0' + d as u8));
                    }
                    for _ in 0..(next() % 8) {
                        line.push('0');
                    }
                }
                if next() % 11 == 0 {
                    line.push_str(["e5", " ", "x", "\r", "\t"][(next() % 5) as usize]);
                }
            }
            if next() % 5 == 0 {
                line.push_str("\t\t");
            }
            let mut values = Vec::new();
            if plain_row(&line, n, &mut values) {
                accepted += 1;
                let expected = general(&line, n).unwrap_or_else(|| panic!("{line:?}"));
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&values), bits(&expected), "{line:?}");
            }
        }
        assert!(
            accepted > 5_000,
            "only {accepted} rows took the one-pass reader"
        );
        // rows it must leave to the general path
        let mut v = Vec::new();
        for line in [
            "1\t\t2", "\t1\t2", "1 2", "1e5\t2", "1\t2\t3", "1", "-\t2", ".\t2", "1\t2x",
        ] {
            assert!(!plain_row(line, 2, &mut v), "{line:?}");
        }
        assert!(plain_row(
            "  0.83000000000000007000\t     -1.46993446601902700000\t\t",
            2,
            &mut v
        ));
        assert_eq!(
            v,
            vec![
                "0.83000000000000007".parse::<f64>().unwrap(),
                -1.469934466019027
            ]
        );
    }
}
