//! Conversions between Rhai values and native ones, with messages that say what was expected.

use rhai::{Array, Dynamic, EvalAltResult, Map};

/// The error type of registered functions.
pub type R<T> = Result<T, Box<EvalAltResult>>;

/// A runtime error with this message.
pub fn fail<T>(msg: impl Into<String>) -> R<T> {
    Err(msg.into().into())
}

/// Wraps a `Result<T, String>` into a script error.
pub fn lift<T>(r: Result<T, String>) -> R<T> {
    r.map_err(|m| m.into())
}

/// A number (integer or float) as f64.
pub fn num(v: &Dynamic, what: &str) -> R<f64> {
    if let Ok(f) = v.as_float() {
        return Ok(f);
    }
    if let Ok(i) = v.as_int() {
        return Ok(i as f64);
    }
    fail(format!("{what} must be a number, got {} `{v}`", v.type_name()))
}

/// A finite number.
pub fn finite(v: &Dynamic, what: &str) -> R<f64> {
    let x = num(v, what)?;
    if !x.is_finite() {
        return fail(format!("{what} must be finite, got {x}"));
    }
    Ok(x)
}

/// An array of numbers.
pub fn numbers(v: &Dynamic, what: &str) -> R<Vec<f64>> {
    let a = v
        .read_lock::<Array>()
        .ok_or_else(|| format!("{what} must be an array of numbers, got {}", v.type_name()))?;
    a.iter()
        .enumerate()
        .map(|(i, x)| finite(x, &format!("{what}[{i}]")))
        .collect()
}

/// An array of strings.
pub fn strings(v: &Dynamic, what: &str) -> R<Vec<String>> {
    let a = v
        .read_lock::<Array>()
        .ok_or_else(|| format!("{what} must be an array of strings, got {}", v.type_name()))?;
    a.iter()
        .enumerate()
        .map(|(i, x)| {
            x.clone()
                .into_string()
                .map_err(|t| format!("{what}[{i}] must be a string, got {t}").into())
        })
        .collect()
}

/// A map field, if present.
pub fn field<'a>(m: &'a Map, key: &str) -> Option<&'a Dynamic> {
    m.get(key)
}

/// Checks that a map has only the given keys.
pub fn only_keys(m: &Map, allowed: &[&str], what: &str) -> R<()> {
    for k in m.keys() {
        if !allowed.contains(&k.as_str()) {
            return fail(format!(
                "{what}: unknown key `{k}`{}; the keys are: {}",
                crate::names::suggest(k, allowed),
                allowed.join(", ")
            ));
        }
    }
    Ok(())
}

/// A number field, with a default.
pub fn num_or(m: &Map, key: &str, default: f64, what: &str) -> R<f64> {
    match m.get(key) {
        Some(v) => finite(v, &format!("{what}.{key}")),
        None => Ok(default),
    }
}

/// A number field, if present.
pub fn num_opt(m: &Map, key: &str, what: &str) -> R<Option<f64>> {
    m.get(key).map(|v| finite(v, &format!("{what}.{key}"))).transpose()
}

/// A string field, if present.
pub fn str_opt(m: &Map, key: &str, what: &str) -> R<Option<String>> {
    m.get(key)
        .map(|v| {
            v.clone()
                .into_string()
                .map_err(|t| format!("{what}.{key} must be a string, got {t}").into())
        })
        .transpose()
}

/// One of a few named values: `key` absent gives the first; an unknown name is an error that
/// lists them (`{what}: {key} must be "a", "b" or "c", got "x"`).
pub fn choice<T: Copy>(m: &Map, key: &str, what: &str, options: &[(&str, T)]) -> R<T> {
    let Some(given) = str_opt(m, key, what)? else {
        return match options.first() {
            Some(o) => Ok(o.1),
            None => fail(format!("{what}: {key} has no options")),
        };
    };
    if let Some(o) = options.iter().find(|o| o.0 == given) {
        return Ok(o.1);
    }
    let names: Vec<String> = options.iter().map(|o| format!("\"{}\"", o.0)).collect();
    let list = match names.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
        _ => names.concat(),
    };
    fail(format!("{what}: {key} must be {list}, got \"{given}\""))
}

/// Numbers into a Rhai array.
pub fn array(v: &[f64]) -> Array {
    v.iter().map(|x| Dynamic::from_float(*x)).collect()
}
