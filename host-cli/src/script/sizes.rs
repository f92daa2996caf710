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

/// Registers the checked versions of the calls that allocate by a length.
pub fn register(e: &mut Engine) {
    e.register_fn("pad", |a: &mut Array, len: INT, item: Dynamic| -> R<()> {
        let n = within("Size of array", len, limits::ARRAY)?;
        if n > a.len() {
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
