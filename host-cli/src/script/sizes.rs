//! The sizes of a script's values, bounded without walking them.
//!
//! Rhai's own limits (`Engine::set_max_array_size` and its string and map kin) are checked by
//! walking the whole value after every call that may change it: each `a.push(x)` on an array of
//! n elements costs n steps, so 160,000 pushes took 22 s, and the operation budget, which counts
//! the pushes, does not see it. Those limits are therefore off; instead:
//!
//! - the memory of all of a script's values together is held to its budget at every operation
//!   (`crate::memory`, `dasmat run --max-memory-mb`): a value can only grow step by step up to it;
//! - the calls that allocate a value of a length they are given, in one step, are replaced here
//!   by versions that refuse a length over [`limits::ARRAY`](super::limits::ARRAY) or
//!   [`limits::STRING`](super::limits::STRING) before they allocate: arrays' and BLOBs' `pad`,
//!   `blob(len)`, `blob(len, value)` and strings' `pad`.
//!
//! Functions registered on the engine take precedence over Rhai's packages of the same name and
//! parameters, so these replace the built-in ones.

use super::limits;
use rhai::{Array, Blob, Dynamic, Engine, EvalAltResult, ImmutableString, Position, INT};

type R<T> = Result<T, Box<EvalAltResult>>;

fn too_large(what: &str, len: INT, most: usize) -> Box<EvalAltResult> {
    EvalAltResult::ErrorDataTooLarge(
        format!("{what} of {len} (a script's values may have at most {most})"),
        Position::NONE,
    )
    .into()
}

/// The length `len` as a size within `most`, or the error that names it.
fn within(what: &str, len: INT, most: usize) -> R<usize> {
    usize::try_from(len.max(0))
        .ok()
        .filter(|n| *n <= most)
        .ok_or_else(|| too_large(what, len, most))
}

/// The bytes `v` stands for once written out or copied: 16 for the value, a string's and a
/// BLOB's length, an array's and a map's elements (keys too), all counted through shared
/// parts (a string shared by many elements counts for each). Walked by reference, stopped once
/// past `most`; nesting deeper than 256 levels counts as past it.
pub fn logical_bytes(v: &Dynamic, most: usize) -> usize {
    fn walk(d: &Dynamic, depth: usize, total: &mut usize, most: usize) {
        *total = total.saturating_add(16);
        if *total > most {
            return;
        }
        if depth > 256 {
            *total = most.saturating_add(1);
            return;
        }
        if let Ok(s) = d.as_immutable_string_ref() {
            *total = total.saturating_add(s.len());
        } else if let Ok(b) = d.as_blob_ref() {
            *total = total.saturating_add(b.len());
        } else if let Ok(a) = d.as_array_ref() {
            for x in a.iter() {
                walk(x, depth + 1, total, most);
                if *total > most {
                    return;
                }
            }
        } else if let Ok(m) = d.as_map_ref() {
            for (k, x) in m.iter() {
                *total = total.saturating_add(k.len());
                walk(x, depth + 1, total, most);
                if *total > most {
                    return;
                }
            }
        }
    }
    let mut total = 0;
    walk(v, 0, &mut total, most);
    total
}

/// The most bytes one `pad` may make (its copies of the item counted whole): the script's memory
/// budget left when there is one, else 2 GiB.
fn pad_budget() -> usize {
    crate::memory::left().unwrap_or(2 << 30)
}

/// Registers the checked versions of the calls that allocate by a length.
pub fn register(e: &mut Engine) {
    e.register_fn("pad", |a: &mut Array, len: INT, item: Dynamic| -> R<()> {
        let n = within("Size of array", len, limits::ARRAY)?;
        if n > a.len() {
            // Each copy of the item is a copy of all it holds (an array, a map) or, for a
            // string, shared but written out whole by `to_string`, `print` and the files.
            let most = pad_budget();
            let need = (n - a.len()).saturating_mul(logical_bytes(&item, most));
            if let Some(m) = crate::memory::over_budget_by(need) {
                return Err(EvalAltResult::ErrorRuntime(m.into(), Position::NONE).into());
            }
            if need > most {
                return Err(EvalAltResult::ErrorDataTooLarge(
                    format!(
                        "Size of array: {} copies of an item of about {} bytes would take more than the {} MB one call may make",
                        n - a.len(),
                        logical_bytes(&item, most),
                        most >> 20
                    ),
                    Position::NONE,
                )
                .into());
            }
            a.resize(n, item);
        }
        Ok(())
    });
    e.register_fn("pad", |b: &mut Blob, len: INT, value: INT| -> R<()> {
        let n = within("Size of BLOB", len, limits::ARRAY)?;
        if n > b.len() {
            b.resize(n, (value & 0xff) as u8);
        }
        Ok(())
    });
    e.register_fn("blob", |len: INT| -> R<Blob> {
        Ok(vec![0; within("Size of BLOB", len, limits::ARRAY)?])
    });
    e.register_fn("blob", |len: INT, value: INT| -> R<Blob> {
        Ok(vec![(value & 0xff) as u8; within("Size of BLOB", len, limits::ARRAY)?])
    });
    e.register_fn("pad", |s: &mut ImmutableString, len: INT, c: char| -> R<()> {
        // `len` counts characters; a character takes up to 4 bytes.
        let n = within("Length of string", len, limits::STRING / 4)?;
        let have = s.chars().count();
        if n > have {
            let mut t = s.to_string();
            t.extend(std::iter::repeat_n(c, n - have));
            *s = t.into();
        }
        Ok(())
    });
    e.register_fn("pad", |s: &mut ImmutableString, len: INT, with: &str| -> R<()> {
        let n = within("Length of string", len, limits::STRING / 4)?;
        let have = s.chars().count();
        if n > have && !with.is_empty() {
            let mut t = s.to_string();
            t.extend(with.chars().cycle().take(n - have));
            *s = t.into();
        }
        Ok(())
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    fn engine() -> Engine {
        let mut e = Engine::new();
        register(&mut e);
        e
    }

    /// The replacements do what Rhai's own do within the limits, refuse beyond them before
    /// allocating, and take precedence over Rhai's.
    #[test]
    fn the_checked_calls_replace_rhais_own() {
        let e = engine();
        assert_eq!(e.eval::<INT>("let a = [1]; a.pad(3, 7); a[2]").unwrap(), 7);
        assert_eq!(e.eval::<INT>("let a = [1, 2, 3]; a.pad(2, 7); a.len()").unwrap(), 3);
        assert_eq!(e.eval::<INT>("let b = blob(4, 0x142); b[3]").unwrap(), 0x42);
        assert_eq!(
            e.eval::<INT>("let b = blob(2); b.pad(5, 9); b[4] + b.len()").unwrap(),
            14
        );
        assert_eq!(e.eval::<String>(r#"let s = "ab"; s.pad(5, '.'); s"#).unwrap(), "ab...");
        assert_eq!(e.eval::<String>(r#"let s = "é"; s.pad(4, "xy"); s"#).unwrap(), "éxyx");
        for (src, what) in [
            ("let a = []; a.pad(20000000, 0);", "Size of array of 20000000"),
            ("let a = []; a.pad(9223372036854775807, 0);", "Size of array"),
            // The item's copies count (red-team review: 10⁷ copies of a 10⁷-byte BLOB).
            (
                "let a = []; a.pad(10000000, blob(10000000));",
                "copies of an item of about 10000016 bytes",
            ),
            (
                "let s = \"x\"; for i in 0..24 { s += s; } let a = []; a.pad(10000000, s);",
                "copies of an item",
            ),
            (
                "let n = []; n.pad(1000, 0); let a = []; a.pad(10000000, n);",
                "copies of an item",
            ),
            ("let b = blob(1000000000000);", "Size of BLOB"),
            ("let b = blob(10000000000, 1);", "Size of BLOB"),
            ("let b = blob(); b.pad(100000000000, 1);", "Size of BLOB"),
            (r#"let s = ""; s.pad(1000000000000, 'x');"#, "Length of string"),
            (r#"let s = ""; s.pad(1000000000000, "xy");"#, "Length of string"),
        ] {
            let err = e.run(src).unwrap_err().to_string();
            assert!(err.contains(what), "{src}: {err}");
        }
    }
}
