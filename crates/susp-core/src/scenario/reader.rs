//! Reads a spanned TOML document through the key descriptions of [`super::keys`], recording
//! every resolved value (defaults and preset values included) and rejecting unknown keys with
//! the nearest valid one as a suggestion.

use std::io::Read;
use std::ops::Range;
use std::path::Path;

use toml::Spanned;
use toml::de::{DeTable, DeValue};

use super::keys::{Default, Key, Kind};
use super::{LoadError, ScenarioError};

/// One file of a text made of several (a scenario and the bases it extends, `compose.rs`):
/// the file's text starts at byte `start` of [`Source::text`].
pub(crate) struct Part {
    pub start: usize,
    pub file: Option<String>,
}

/// The text being parsed, for turning byte offsets into files, lines and columns.
pub(crate) struct Source<'a> {
    pub text: &'a str,
    pub file: Option<&'a str>,
    /// Whether a name is a key of any table, model or controller kind (the schema's
    /// `registry::is_known`, handed in so that the reader does not depend on the kinds that
    /// read through it): tells a misspelt key from a key of another table.
    pub known: fn(&str) -> bool,
    /// The files `text` is made of, in increasing `start` (empty: all of it is `file`).
    pub parts: &'a [Part],
}

impl<'a> Source<'a> {
    /// The text of one file.
    pub fn single(text: &'a str, file: Option<&'a str>, known: fn(&str) -> bool) -> Self {
        Self {
            text,
            file,
            known,
            parts: &[],
        }
    }

    /// The file that holds byte `offset`, and where its text starts.
    fn part(&self, offset: usize) -> (usize, Option<&str>) {
        self.parts
            .iter()
            .rev()
            .find(|p| p.start <= offset)
            .map_or((0, self.file), |p| (p.start, p.file.as_deref()))
    }

    /// The file that holds byte `offset` (a key's span): where its relative paths start.
    pub fn file_at(&self, offset: usize) -> Option<&str> {
        self.part(offset).1
    }

    /// The 1-based line of byte `offset` in its file.
    pub fn line(&self, offset: usize) -> usize {
        self.line_col(offset).0
    }

    fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text.len());
        let (start, _) = self.part(offset);
        let before = &self.text[start..offset];
        let line = before.matches('\n').count() + 1;
        let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        (line, col)
    }

    pub fn error(
        &self,
        span: &Range<usize>,
        key: &str,
        message: String,
        help: Option<String>,
    ) -> ScenarioError {
        // An empty text has one empty line: its errors are at 1:1, like any other text's.
        let (line, column) = self.line_col(span.start);
        ScenarioError {
            file: self.file_at(span.start).map(str::to_owned),
            line,
            column,
            key: key.to_owned(),
            message,
            help,
        }
    }
}

/// A number for a message: Rust's shortest round-trip decimal, in exponent form (`1e300`,
/// `2.5e-9`) when the plain form would be long — `{}` of 1e300 is 301 digits.
pub fn number_text(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-5..1e16).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// Largest scenario file read, bytes (16 MiB): the biggest shipped scenario is a few kB, and
/// the source is kept in memory and in every log, so a larger file is refused before it is read.
pub const MAX_SOURCE_BYTES: u64 = 16 * 1024 * 1024;

/// Reads a scenario file as UTF-8 text, refusing what cannot be a scenario without blocking or
/// exhausting memory: anything but a regular file (a FIFO would block, `/dev/zero` never ends, a
/// directory is no text), a file above [`MAX_SOURCE_BYTES`] (at most that many bytes plus one are
/// read, so a file that grows while read is refused too), and bytes that are not UTF-8 (reported
/// with the byte offset and the line and column where the valid text stops).
pub(crate) fn read_source(path: &Path, shown: &str) -> Result<String, LoadError> {
    read_text(path, shown, "scenario", "TOML")
}

/// [`read_source`] for any text file a scenario reads (`what` names it in messages: "scenario",
/// "road profile"; `form` is its format: "TOML", "CSV or OpenCRG"), with the same bound.
pub(crate) fn read_text(
    path: &Path,
    shown: &str,
    what: &str,
    form: &str,
) -> Result<String, LoadError> {
    let io = |e: std::io::Error| LoadError::Io(shown.to_owned(), e);
    let at_start = |message: String| {
        LoadError::Scenario(Box::new(ScenarioError {
            file: Some(shown.to_owned()),
            line: 1,
            column: 1,
            key: String::new(),
            message,
            help: None,
        }))
    };
    let too_large = |len: u64| {
        at_start(format!(
            "the file has {len} bytes{}; a {what} file may have at most {MAX_SOURCE_BYTES} \
             bytes (16 MiB)",
            if len > MAX_SOURCE_BYTES * 2 {
                " or more"
            } else {
                ""
            }
        ))
    };
    // A directory keeps its own error kind (EISDIR for Python's IsADirectoryError).
    let not_regular = |m: &std::fs::Metadata| {
        let (kind, kind_of) = if m.is_dir() {
            (std::io::ErrorKind::IsADirectory, "a directory")
        } else {
            (std::io::ErrorKind::InvalidInput, "a FIFO, socket or device")
        };
        io(std::io::Error::new(
            kind,
            format!("{kind_of}, not a regular file: a {what} must be a regular {form} file"),
        ))
    };
    // The metadata first: opening a FIFO for reading blocks until a writer appears.
    let meta = std::fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        return Err(not_regular(&meta));
    }
    if meta.len() > MAX_SOURCE_BYTES {
        return Err(too_large(meta.len()));
    }
    let file = std::fs::File::open(path).map_err(io)?;
    // The path may have been replaced between the two looks: check what was opened.
    let meta = file.metadata().map_err(io)?;
    if !meta.is_file() {
        return Err(not_regular(&meta));
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(MAX_SOURCE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_SOURCE_BYTES {
        return Err(too_large(bytes.len() as u64));
    }
    String::from_utf8(bytes).map_err(|e| {
        let offset = e.utf8_error().valid_up_to();
        let valid = std::str::from_utf8(&e.as_bytes()[..offset]).unwrap_or_default();
        let src = Source::single(valid, Some(shown), |_| false);
        let mut err = src.error(
            &(offset..offset),
            "",
            format!(
                "invalid UTF-8 at byte offset {offset} (byte 0x{:02x}): a {what} file is UTF-8 \
                 text",
                e.as_bytes().get(offset).copied().unwrap_or(0)
            ),
            None,
        );
        err.help = Some("save the file as UTF-8".into());
        LoadError::Scenario(Box::new(err))
    })
}

/// The valid name closest to `name`, if it is plausibly a typo of it.
pub(crate) fn nearest<'k>(name: &str, valid: impl IntoIterator<Item = &'k str>) -> Option<&'k str> {
    valid
        .into_iter()
        .map(|v| {
            (
                strsim::damerau_levenshtein(&name.to_lowercase(), &v.to_lowercase()),
                v,
            )
        })
        // Not a total rewrite: every one-letter road class is one edit from any other letter.
        .filter(|(d, v)| {
            *d <= 2.max(v.len() / 3) && *d < name.chars().count().max(v.chars().count())
        })
        .min_by_key(|(d, _)| *d)
        .map(|(_, v)| v)
}

pub(crate) fn describe(key: &Key) -> String {
    let unit = if key.unit.is_empty() {
        String::new()
    } else {
        format!(" {}", key.unit)
    };
    match key.kind {
        Kind::Real { min, max, min_open } => {
            let lo = if min_open { "(" } else { "[" };
            format!(
                "a number in {lo}{}, {}]{unit}",
                number_text(min),
                number_text(max)
            )
        }
        Kind::Int { min, max } => format!("an integer in [{min}, {max}]"),
        Kind::Choice(opts) => format!("one of {}", quoted(opts)),
        Kind::Text => "a string".into(),
        Kind::Pair => format!("a pair [t0, t1] with t0 < t1{unit}"),
        Kind::Increasing { max_len } => {
            format!("a strictly increasing list of 2 to {max_len} numbers{unit}")
        }
        Kind::Bool => "true or false".into(),
        Kind::Matrix { max_rows, max_cols } => format!(
            "a matrix [[…], …] of 1 to {max_rows} rows of 1 to {max_cols} numbers each, every row as long{unit}"
        ),
        Kind::Options { max_len } => format!("a list of 1 to {max_len} distinct strings"),
    }
}

pub(crate) fn quoted(opts: &[&str]) -> String {
    opts.iter()
        .map(|o| format!("\"{o}\""))
        .collect::<Vec<_>>()
        .join(", ")
}

fn parse_int(text: &str, radix: u32) -> Option<i64> {
    let clean: String = text.chars().filter(|c| *c != '_').collect();
    let (neg, digits) = match clean.strip_prefix('-') {
        Some(d) => (true, d),
        None => (false, clean.strip_prefix('+').unwrap_or(&clean)),
    };
    let digits = if radix == 10 {
        digits
    } else {
        digits.get(2..)?
    };
    let v = i64::from_str_radix(digits, radix).ok()?;
    Some(if neg { -v } else { v })
}

/// A number in a TOML value (integer or float).
fn number(v: &DeValue<'_>) -> Option<f64> {
    match v {
        DeValue::Integer(i) => parse_int(i.as_str(), i.radix()).map(|x| x as f64),
        DeValue::Float(f) => f.as_str().replace('_', "").parse::<f64>().ok(),
        _ => None,
    }
}

/// One table of the document under a dotted path.
pub(crate) struct Table<'a, 'i> {
    pub src: &'a Source<'a>,
    pub path: String,
    span: Range<usize>,
    map: Option<&'a DeTable<'i>>,
    /// Values set over the document's ([`Table::with_set`]).
    set: &'a [(&'a str, toml::Value)],
    /// Which of `set` a typed read took.
    set_read: Vec<bool>,
    used: Vec<String>,
    /// Resolved values, in read order.
    pub out: toml::Table,
}

/// A key's value as read: from the document, or set over it.
enum Raw<'a, 'i> {
    Doc(&'a Spanned<DeValue<'i>>),
    Set(&'a toml::Value),
}

impl<'a, 'i> Table<'a, 'i> {
    pub fn new(
        src: &'a Source<'a>,
        path: &str,
        span: Range<usize>,
        map: Option<&'a DeTable<'i>>,
    ) -> Self {
        Self {
            src,
            path: path.to_owned(),
            span,
            map,
            set: &[],
            set_read: Vec::new(),
            used: Vec::new(),
            out: toml::Table::new(),
        }
    }

    /// The table with `set` read in place of the document's values of those keys (real,
    /// integer and choice keys): a study's sample reads its changed values through the parser
    /// of the table, without a text to parse (`perturbation.rs`).
    pub fn with_set(mut self, set: &'a [(&'a str, toml::Value)]) -> Self {
        self.set = set;
        self.set_read = vec![false; set.len()];
        self
    }

    pub fn full_key(&self, key: &str) -> String {
        if self.path.is_empty() {
            key.to_owned()
        } else {
            format!("{}.{key}", self.path)
        }
    }

    /// Whether the table appears in the document.
    pub fn present(&self) -> bool {
        self.map.is_some()
    }

    pub fn span(&self) -> Range<usize> {
        self.span.clone()
    }

    /// The raw value of `name`, marking it used.
    pub fn raw(&mut self, name: &str) -> Option<&'a Spanned<DeValue<'i>>> {
        let (_, v) = self
            .map?
            .iter()
            .find(|(k, _)| k.get_ref().as_ref() == name)?;
        self.used.push(name.to_owned());
        Some(v)
    }

    pub fn has(&self, name: &str) -> bool {
        self.set.iter().any(|(k, _)| *k == name)
            || self
                .map
                .is_some_and(|m| m.iter().any(|(k, _)| k.get_ref().as_ref() == name))
    }

    /// The value of `name`, set or from the document, marking it used.
    fn value(&mut self, name: &str) -> Option<Raw<'a, 'i>> {
        let set = self.set;
        match set.iter().position(|(k, _)| *k == name) {
            Some(i) => {
                self.set_read[i] = true;
                self.used.push(name.to_owned());
                Some(Raw::Set(&set[i].1))
            }
            None => self.raw(name).map(Raw::Doc),
        }
    }

    /// A set value of the wrong type: the study that set it checked its key's kind, so this is
    /// reported like a wrong value in the file.
    fn wrong_set(&self, key: &Key, v: &toml::Value) -> ScenarioError {
        self.error(
            key.name,
            format!(
                "expected {} ({}), got {} {v}",
                describe(key),
                key.doc,
                v.type_str()
            ),
            None,
        )
    }

    /// Span of `name`'s value, or of the table when absent.
    pub fn span_of(&self, name: &str) -> Range<usize> {
        self.map
            .and_then(|m| m.iter().find(|(k, _)| k.get_ref().as_ref() == name))
            .map_or(self.span.clone(), |(_, v)| v.span())
    }

    pub fn error(&self, name: &str, message: String, help: Option<String>) -> ScenarioError {
        self.src
            .error(&self.span_of(name), &self.full_key(name), message, help)
    }

    fn missing(&self, key: &Key) -> ScenarioError {
        let table = if self.path.is_empty() {
            "the top level".to_owned()
        } else {
            format!("[{}]", self.path)
        };
        // A misspelt key (`dutation`) is the likelier cause than an omission: point at it.
        let typo = self.map.into_iter().flat_map(|m| m.iter()).find(|(k, _)| {
            let name: &str = k.get_ref().as_ref();
            !self.used.iter().any(|u| u == name)
                && !(self.src.known)(name)
                && nearest(name, [key.name]).is_some()
        });
        if let Some((k, _)) = typo {
            let name: &str = k.get_ref().as_ref();
            return self.src.error(
                &k.span(),
                &self.full_key(name),
                format!(
                    "unknown key `{name}` in {table}, and the required key `{}` is missing ({}: {})",
                    key.name,
                    key.doc,
                    describe(key)
                ),
                Some(format!("did you mean `{}`?", key.name)),
            );
        }
        self.src.error(
            &self.span,
            &self.full_key(key.name),
            format!(
                "missing required key `{}` in {table} ({}: {})",
                key.name,
                key.doc,
                describe(key)
            ),
            None,
        )
    }

    fn wrong(&self, key: &Key, v: &Spanned<DeValue<'_>>) -> ScenarioError {
        self.src.error(
            &v.span(),
            &self.full_key(key.name),
            format!(
                "expected {} ({}), got {} {}",
                describe(key),
                key.doc,
                v.get_ref().type_str(),
                render(v.get_ref())
            ),
            None,
        )
    }

    /// A real-valued key; `preset` supplies `Default::Preset`.
    pub fn real(&mut self, key: &Key, preset: Option<f64>) -> Result<Option<f64>, ScenarioError> {
        let Kind::Real { min, max, min_open } = key.kind else {
            unreachable!("{} is not real", key.name)
        };
        let value = match self.value(key.name) {
            Some(raw) => {
                let (x, span) = match raw {
                    Raw::Doc(v) => (
                        number(v.get_ref()).ok_or_else(|| self.wrong(key, v))?,
                        v.span(),
                    ),
                    Raw::Set(v) => (
                        v.as_float()
                            .or(v.as_integer().map(|i| i as f64))
                            .ok_or_else(|| self.wrong_set(key, v))?,
                        self.span_of(key.name),
                    ),
                };
                let below = if min_open { x <= min } else { x < min };
                if !x.is_finite() || below || x > max {
                    let unit = if key.unit.is_empty() {
                        String::new()
                    } else {
                        format!(" {}", key.unit)
                    };
                    return Err(self.src.error(
                        &span,
                        &self.full_key(key.name),
                        format!(
                            "{}{unit} is out of range: {} must be {}",
                            number_text(x),
                            key.doc,
                            describe(key)
                        ),
                        None,
                    ));
                }
                Some(x)
            }
            None => match key.default {
                Default::Required => return Err(self.missing(key)),
                Default::Real(d) => Some(d),
                Default::Preset => preset,
                _ => None,
            },
        };
        if let Some(x) = value {
            self.out.insert(key.name.into(), toml::Value::Float(x));
        }
        Ok(value)
    }

    /// A required real (or one with a default).
    pub fn real_req(&mut self, key: &Key) -> Result<f64, ScenarioError> {
        self.real(key, None)?.ok_or_else(|| self.missing(key))
    }

    pub fn int(&mut self, key: &Key) -> Result<Option<i64>, ScenarioError> {
        let Kind::Int { min, max } = key.kind else {
            unreachable!("{} is not an integer", key.name)
        };
        let value = match self.value(key.name) {
            Some(raw) => {
                let (x, span) = match raw {
                    Raw::Doc(v) => (
                        match v.get_ref() {
                            DeValue::Integer(i) => parse_int(i.as_str(), i.radix()),
                            _ => None,
                        }
                        .ok_or_else(|| self.wrong(key, v))?,
                        v.span(),
                    ),
                    Raw::Set(v) => (
                        v.as_integer().ok_or_else(|| self.wrong_set(key, v))?,
                        self.span_of(key.name),
                    ),
                };
                if x < min || x > max {
                    return Err(self.src.error(
                        &span,
                        &self.full_key(key.name),
                        format!("{x} is out of range: {} must be {}", key.doc, describe(key)),
                        None,
                    ));
                }
                Some(x)
            }
            None => match key.default {
                Default::Required => return Err(self.missing(key)),
                Default::Int(d) => Some(d),
                _ => None,
            },
        };
        if let Some(x) = value {
            self.out.insert(key.name.into(), toml::Value::Integer(x));
        }
        Ok(value)
    }

    /// A choice key, returning the static option.
    pub fn choice(&mut self, key: &Key) -> Result<Option<&'static str>, ScenarioError> {
        let Kind::Choice(opts) = key.kind else {
            unreachable!("{} is not a choice", key.name)
        };
        let value = match self.value(key.name) {
            Some(raw) => {
                let (s, span) = match raw {
                    Raw::Doc(v) => (
                        v.get_ref().as_str().ok_or_else(|| self.wrong(key, v))?,
                        v.span(),
                    ),
                    Raw::Set(v) => (
                        v.as_str().ok_or_else(|| self.wrong_set(key, v))?,
                        self.span_of(key.name),
                    ),
                };
                match opts.iter().find(|o| **o == s) {
                    Some(o) => Some(*o),
                    None => {
                        let help = nearest(s, opts.iter().copied())
                            .map(|n| format!("did you mean \"{n}\"?"));
                        return Err(self.src.error(
                            &span,
                            &self.full_key(key.name),
                            format!("unknown {} \"{s}\": expected {}", key.doc, describe(key)),
                            help,
                        ));
                    }
                }
            }
            None => match key.default {
                Default::Required => return Err(self.missing(key)),
                Default::Str(d) => Some(opts.iter().copied().find(|o| *o == d).unwrap_or(d)),
                _ => None,
            },
        };
        if let Some(x) = value {
            self.out
                .insert(key.name.into(), toml::Value::String(x.into()));
        }
        Ok(value)
    }

    pub fn text(&mut self, key: &Key) -> Result<Option<String>, ScenarioError> {
        let value = match self.raw(key.name) {
            Some(v) => Some(
                v.get_ref()
                    .as_str()
                    .ok_or_else(|| self.wrong(key, v))?
                    .to_owned(),
            ),
            None => match key.default {
                Default::Required => return Err(self.missing(key)),
                Default::Str(d) => Some(d.to_owned()),
                _ => None,
            },
        };
        if let Some(x) = &value {
            self.out
                .insert(key.name.into(), toml::Value::String(x.clone()));
        }
        Ok(value)
    }

    pub fn pair(&mut self, key: &Key) -> Result<Option<(f64, f64)>, ScenarioError> {
        let Some(v) = self.raw(key.name) else {
            return match key.default {
                Default::Required => Err(self.missing(key)),
                _ => Ok(None),
            };
        };
        let pair = v
            .get_ref()
            .as_array()
            .filter(|a| a.len() == 2)
            .and_then(|a| Some((number(a[0].get_ref())?, number(a[1].get_ref())?)))
            .filter(|(a, b)| a.is_finite() && b.is_finite() && a < b)
            .ok_or_else(|| self.wrong(key, v))?;
        self.out.insert(
            key.name.into(),
            toml::Value::Array(vec![pair.0.into(), pair.1.into()]),
        );
        Ok(Some(pair))
    }

    /// The entries of the array `key` (`len` of them; another value or length is the key's
    /// type error), or None when it is absent and optional.
    fn list(
        &mut self,
        key: &Key,
        len: std::ops::RangeInclusive<usize>,
    ) -> Result<Option<&'a [Spanned<DeValue<'i>>]>, ScenarioError> {
        let Some(v) = self.raw(key.name) else {
            return match key.default {
                Default::Required => Err(self.missing(key)),
                _ => Ok(None),
            };
        };
        let items = v
            .get_ref()
            .as_array()
            .filter(|a| len.contains(&a.len()))
            .ok_or_else(|| self.wrong(key, v))?;
        Ok(Some(items.as_ref()))
    }

    /// A strictly increasing list of finite reals ([`Kind::Increasing`]); an entry out of order
    /// is reported at its own position in the file.
    pub fn increasing(&mut self, key: &Key) -> Result<Option<Vec<f64>>, ScenarioError> {
        let Kind::Increasing { max_len } = key.kind else {
            unreachable!("{} is not an increasing list", key.name)
        };
        let Some(items) = self.list(key, 2..=max_len)? else {
            return Ok(None);
        };
        let mut out = Vec::with_capacity(items.len());
        for (i, item) in items.iter().enumerate() {
            let x = number(item.get_ref())
                .filter(|x| x.is_finite())
                .ok_or_else(|| self.wrong(key, item))?;
            if let Some(&prev) = out.last()
                && x <= prev
            {
                return Err(self.src.error(
                    &item.span(),
                    &format!("{}[{i}]", self.full_key(key.name)),
                    format!(
                        "{} is not greater than the entry before it, {}: {} must be {}",
                        number_text(x),
                        number_text(prev),
                        key.doc,
                        describe(key)
                    ),
                    None,
                ));
            }
            out.push(x);
        }
        self.out.insert(
            key.name.into(),
            toml::Value::Array(out.iter().map(|&x| x.into()).collect()),
        );
        Ok(Some(out))
    }

    /// A list of options ([`Kind::Options`]) of the choice key `of`: each entry one of `of`'s
    /// options, none twice; an entry outside them is reported at its own position with the
    /// options `of` allows (as the choice key itself would be).
    pub fn options(
        &mut self,
        key: &Key,
        of: &Key,
    ) -> Result<Option<Vec<&'static str>>, ScenarioError> {
        let (Kind::Options { max_len }, Kind::Choice(allowed)) = (key.kind, of.kind) else {
            unreachable!("{} is not a list of {}'s options", key.name, of.name)
        };
        let Some(items) = self.list(key, 1..=max_len)? else {
            return Ok(None);
        };
        let mut out: Vec<&'static str> = Vec::with_capacity(items.len());
        for (i, item) in items.iter().enumerate() {
            let at = format!("{}[{i}]", self.full_key(key.name));
            let s = item
                .get_ref()
                .as_str()
                .ok_or_else(|| self.wrong(key, item))?;
            let Some(&o) = allowed.iter().find(|o| **o == s) else {
                return Err(self.src.error(
                    &item.span(),
                    &at,
                    format!(
                        "`{}` has no option \"{s}\" ({}): expected {}",
                        of.name,
                        of.doc,
                        describe(of)
                    ),
                    nearest(s, allowed.iter().copied()).map(|n| format!("did you mean \"{n}\"?")),
                ));
            };
            if out.contains(&o) {
                return Err(self.src.error(
                    &item.span(),
                    &at,
                    format!("\"{o}\" is listed twice"),
                    None,
                ));
            }
            out.push(o);
        }
        self.out.insert(
            key.name.into(),
            toml::Value::Array(out.iter().map(|&o| o.into()).collect()),
        );
        Ok(Some(out))
    }

    /// A matrix of finite reals ([`Kind::Matrix`]), as its rows; an entry that is not a finite
    /// number, or a row of another length than the first, is reported at its own position.
    pub fn matrix(&mut self, key: &Key) -> Result<Option<Vec<Vec<f64>>>, ScenarioError> {
        let Kind::Matrix { max_rows, max_cols } = key.kind else {
            unreachable!("{} is not a matrix", key.name)
        };
        let Some(rows) = self.list(key, 1..=max_rows)? else {
            return Ok(None);
        };
        let mut out: Vec<Vec<f64>> = Vec::with_capacity(rows.len());
        for (i, row) in rows.iter().enumerate() {
            let items = row
                .get_ref()
                .as_array()
                .filter(|a| (1..=max_cols).contains(&a.len()))
                .ok_or_else(|| self.wrong(key, row))?;
            if let Some(first) = out.first()
                && first.len() != items.len()
            {
                return Err(self.src.error(
                    &row.span(),
                    &format!("{}[{i}]", self.full_key(key.name)),
                    format!(
                        "row {i} has {} entries, row 0 has {}: {} must be {}",
                        items.len(),
                        first.len(),
                        key.doc,
                        describe(key)
                    ),
                    None,
                ));
            }
            let mut values = Vec::with_capacity(items.len());
            for (j, item) in items.iter().enumerate() {
                let x = number(item.get_ref())
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| {
                        self.src.error(
                            &item.span(),
                            &format!("{}[{i}][{j}]", self.full_key(key.name)),
                            format!(
                                "expected a finite number, got {} {}: {} must be {}",
                                item.get_ref().type_str(),
                                render(item.get_ref()),
                                key.doc,
                                describe(key)
                            ),
                            None,
                        )
                    })?;
                values.push(x);
            }
            out.push(values);
        }
        self.out.insert(
            key.name.into(),
            toml::Value::Array(
                out.iter()
                    .map(|r| toml::Value::Array(r.iter().map(|&x| x.into()).collect()))
                    .collect(),
            ),
        );
        Ok(Some(out))
    }

    /// Rejects every key that was not read, suggesting the nearest of `valid`.
    pub fn finish(self, valid: &[&[Key]], context: &str) -> Result<toml::Table, ScenarioError> {
        // A set value that no typed read took (a key this scenario does not read, or one read
        // as text or a list) would leave the document's value in force unnoticed.
        if let Some(((k, _), _)) = self.set.iter().zip(&self.set_read).find(|(_, r)| !**r) {
            return Err(self.error(
                k,
                format!("`{k}` is not read as a number or an option{context}"),
                None,
            ));
        }
        if let Some(map) = self.map {
            for (k, _) in map.iter() {
                let name: &str = k.get_ref().as_ref();
                if self.used.iter().any(|u| u == name) {
                    continue;
                }
                let names = valid.iter().flat_map(|ks| ks.iter().map(|k| k.name));
                let help = match nearest(name, names) {
                    Some(n) => Some(format!("did you mean `{n}`?")),
                    None => Some(format!(
                        "valid keys here: {}",
                        valid
                            .iter()
                            .flat_map(|ks| ks.iter().map(|k| k.name))
                            .collect::<Vec<_>>()
                            .join(", ")
                    )),
                };
                return Err(self.src.error(
                    &k.span(),
                    &self.full_key(name),
                    format!("unknown key `{name}`{context}"),
                    help,
                ));
            }
        }
        Ok(self.out)
    }
}

fn render(v: &DeValue<'_>) -> String {
    match v {
        DeValue::String(s) => format!("\"{s}\""),
        DeValue::Integer(i) => i.as_str().to_owned(),
        DeValue::Float(f) => f.as_str().to_owned(),
        DeValue::Boolean(b) => b.to_string(),
        DeValue::Datetime(d) => d.to_string(),
        DeValue::Array(_) => "[…]".into(),
        DeValue::Table(_) => "{…}".into(),
    }
}
