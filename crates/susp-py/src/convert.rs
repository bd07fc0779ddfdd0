//! Python values of a scenario dict (or a `susp.road` spec) as TOML, with bounded work.
//!
//! Any Python value can arrive here, including a dict or list that contains itself
//! (`d = {}; d["x"] = d`), a nesting thousands of levels deep, or a list shared so often that
//! its expansion has 2^40 items. A naive recursive conversion overflows the native stack on the
//! first two (SIGSEGV: the interpreter dies, `except` cannot catch it) and runs out of memory on
//! the third. So the conversion tracks the containers on the current path (a value that is one
//! of them refers to itself), limits the depth ([`MAX_NESTING`], far deeper than any scenario
//! table) and the number of values ([`MAX_VALUES`]), and reports each as a `ScenarioError`
//! naming the dotted key path.

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use crate::dict_err;

/// The deepest nesting of dicts and lists accepted. A scenario nests three levels (e.g.
/// `perturbation.params[0]`); 64 leaves room for any free-form value and keeps the recursion a
/// few kB of stack.
pub const MAX_NESTING: usize = 64;

/// The most values (numbers, strings, dicts, lists, counting every occurrence of a shared one)
/// a scenario may hold: far more than a 16 MiB file can spell out.
pub const MAX_VALUES: usize = 1_000_000;

/// A conversion in progress.
struct Converter<'py> {
    /// The dicts and lists being converted, outermost first, with their key paths.
    open: Vec<(Bound<'py, PyAny>, String)>,
    /// Values converted so far.
    values: usize,
}

/// The scenario dict `d` as a TOML table; `prefix` is the key path of `d` (`""` for a whole
/// scenario, `"road"` for a `susp.road` spec).
pub fn dict_to_table(d: &Bound<'_, PyDict>, prefix: &str) -> PyResult<toml::Table> {
    let mut c = Converter {
        open: Vec::new(),
        values: 0,
    };
    c.enter(d.as_any(), prefix)?;
    let t = c.table(d, prefix);
    c.open.pop();
    t
}

/// `key`, or a name for the top level when it is empty.
fn shown(key: &str) -> &str {
    if key.is_empty() { "(top level)" } else { key }
}

impl<'py> Converter<'py> {
    /// Pushes the container `v` at `key` on the path, refusing a cycle, too deep a nesting and
    /// too many values.
    fn enter(&mut self, v: &Bound<'py, PyAny>, key: &str) -> PyResult<()> {
        let py = v.py();
        if let Some((_, outer)) = self.open.iter().find(|(o, _)| o.is(v)) {
            let what = if v.is_instance_of::<PyDict>() {
                "dict"
            } else {
                "list"
            };
            let outer = if outer.is_empty() {
                "the scenario dict itself".to_owned()
            } else {
                format!("`{outer}`")
            };
            return Err(dict_err(
                py,
                key,
                format!(
                    "`{}`: this {what} contains itself (it is {outer}); a scenario value cannot refer to itself",
                    shown(key)
                ),
            ));
        }
        if self.open.len() >= MAX_NESTING {
            return Err(dict_err(
                py,
                key,
                format!(
                    "`{}`: dicts and lists nested more than {MAX_NESTING} levels deep (a scenario's tables nest a few levels)",
                    shown(key)
                ),
            ));
        }
        self.count(py, key)?;
        self.open.push((v.clone(), key.to_owned()));
        Ok(())
    }

    fn count(&mut self, py: Python<'_>, key: &str) -> PyResult<()> {
        self.values += 1;
        if self.values > MAX_VALUES {
            return Err(dict_err(
                py,
                key,
                format!(
                    "`{}`: the scenario holds more than {MAX_VALUES} values (counting every use of a shared dict or list)",
                    shown(key)
                ),
            ));
        }
        Ok(())
    }

    fn table(&mut self, d: &Bound<'py, PyDict>, prefix: &str) -> PyResult<toml::Table> {
        let mut t = toml::Table::new();
        // A snapshot of the items: converting a value can run Python code (`__index__`,
        // `__float__`) that mutates the dict, which must not disturb this iteration.
        for item in d.items().iter() {
            let (k, v): (Bound<'py, PyAny>, Bound<'py, PyAny>) = item.extract()?;
            let Ok(k) = k.cast::<PyString>() else {
                let shown = k.repr()?.to_string();
                return Err(dict_err(
                    d.py(),
                    prefix,
                    format!("scenario keys must be strings, not {shown}"),
                ));
            };
            let k = k.to_str()?.to_owned();
            let path = if prefix.is_empty() {
                k.clone()
            } else {
                format!("{prefix}.{k}")
            };
            let value = self.value(&v, &path)?;
            t.insert(k, value);
        }
        Ok(t)
    }

    /// A Python value of a scenario dict as TOML; `key` is its dotted path for errors.
    fn value(&mut self, v: &Bound<'py, PyAny>, key: &str) -> PyResult<toml::Value> {
        let py = v.py();
        if let Ok(d) = v.cast::<PyDict>() {
            self.enter(v, key)?;
            let t = self.table(d, key);
            self.open.pop();
            return t.map(toml::Value::Table);
        }
        if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
            self.enter(v, key)?;
            let a = self.array(v, key);
            self.open.pop();
            return a.map(toml::Value::Array);
        }
        self.count(py, key)?;
        if let Ok(b) = v.cast::<PyBool>() {
            return Ok(toml::Value::Boolean(b.is_true()));
        }
        if v.is_instance_of::<PyInt>() {
            return v.extract::<i64>().map(toml::Value::Integer).map_err(|_| {
                dict_err(py, key, format!("`{key}`: integer out of the 64-bit range"))
            });
        }
        if let Ok(f) = v.cast::<PyFloat>() {
            return Ok(toml::Value::Float(f.value()));
        }
        if let Ok(s) = v.cast::<PyString>() {
            return Ok(toml::Value::String(s.to_str()?.to_owned()));
        }
        // numpy scalars and other numbers: integers by __index__, reals by __float__.
        if v.hasattr("__index__")?
            && let Ok(i) = v.extract::<i64>()
        {
            return Ok(toml::Value::Integer(i));
        }
        if v.hasattr("__float__")?
            && let Ok(f) = v.extract::<f64>()
        {
            return Ok(toml::Value::Float(f));
        }
        let ty = v.get_type().name()?.to_string();
        Err(dict_err(
            py,
            key,
            format!(
                "`{key}`: a value of type {ty} cannot be written in a scenario (use a number, string, bool, list or dict)"
            ),
        ))
    }

    fn array(&mut self, v: &Bound<'py, PyAny>, key: &str) -> PyResult<Vec<toml::Value>> {
        let mut out = Vec::new();
        // The iterator of a list subclass may be endless: the value count bounds it.
        for (i, item) in v.try_iter()?.enumerate() {
            out.push(self.value(&item?, &format!("{key}[{i}]"))?);
        }
        Ok(out)
    }
}
