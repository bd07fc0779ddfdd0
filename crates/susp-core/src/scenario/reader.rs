//! Reads a spanned TOML document through the key descriptions of [`super::keys`], recording
//! every resolved value (defaults and preset values included) and rejecting unknown keys with
//! the nearest valid one as a suggestion.

use std::ops::Range;

use toml::Spanned;
use toml::de::{DeTable, DeValue};

use super::ScenarioError;
use super::keys::{Default, Key, Kind};

/// The text being parsed, for turning byte offsets into lines and columns.
pub(crate) struct Source<'a> {
    pub text: &'a str,
    pub file: Option<&'a str>,
}

impl Source<'_> {
    fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text.len());
        let before = &self.text[..offset];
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
        let (line, column) = if self.text.is_empty() {
            (0, 0)
        } else {
            self.line_col(span.start)
        };
        ScenarioError {
            file: self.file.map(str::to_owned),
            line,
            column,
            key: key.to_owned(),
            message,
            help,
        }
    }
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
        .filter(|(d, v)| *d <= 2.max(v.len() / 3))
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
            format!("a number in {lo}{min}, {max}]{unit}")
        }
        Kind::Int { min, max } => format!("an integer in [{min}, {max}]"),
        Kind::Choice(opts) => format!("one of {}", quoted(opts)),
        Kind::Text => "a string".into(),
        Kind::Pair => format!("a pair [t0, t1] with t0 < t1{unit}"),
        Kind::Bool => "true or false".into(),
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
    used: Vec<String>,
    /// Resolved values, in read order.
    pub out: toml::Table,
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
            used: Vec::new(),
            out: toml::Table::new(),
        }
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
        self.map
            .is_some_and(|m| m.iter().any(|(k, _)| k.get_ref().as_ref() == name))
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
                && !super::keys::is_known(name)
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
        let value = match self.raw(key.name) {
            Some(v) => {
                let x = number(v.get_ref()).ok_or_else(|| self.wrong(key, v))?;
                let below = if min_open { x <= min } else { x < min };
                if !x.is_finite() || below || x > max {
                    let unit = if key.unit.is_empty() {
                        String::new()
                    } else {
                        format!(" {}", key.unit)
                    };
                    return Err(self.src.error(
                        &v.span(),
                        &self.full_key(key.name),
                        format!(
                            "{x}{unit} is out of range: {} must be {}",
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
        let value = match self.raw(key.name) {
            Some(v) => {
                let x = match v.get_ref() {
                    DeValue::Integer(i) => parse_int(i.as_str(), i.radix()),
                    _ => None,
                }
                .ok_or_else(|| self.wrong(key, v))?;
                if x < min || x > max {
                    return Err(self.src.error(
                        &v.span(),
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
        let value = match self.raw(key.name) {
            Some(v) => {
                let s = v.get_ref().as_str().ok_or_else(|| self.wrong(key, v))?;
                match opts.iter().find(|o| **o == s) {
                    Some(o) => Some(*o),
                    None => {
                        let help = nearest(s, opts.iter().copied())
                            .map(|n| format!("did you mean \"{n}\"?"));
                        return Err(self.src.error(
                            &v.span(),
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

    /// Rejects every key that was not read, suggesting the nearest of `valid`.
    pub fn finish(self, valid: &[&[Key]], context: &str) -> Result<toml::Table, ScenarioError> {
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
