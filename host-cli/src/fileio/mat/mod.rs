//! MATLAB MAT-files, level 4 (MATLAB 4, what FDC 1.3 saved its `.tri` and `.lin` files as) and
//! level 5 (MATLAB 5 to today's `save`, v6 uncompressed and v7 compressed), read and written.
//!
//! A file is a list of named variables ([`MatVar`]); a variable is a real matrix, a character
//! matrix (one string per row) or, in level 5, a cell array. That is what operating points,
//! linear models and simulation results need (`docs/file-formats.md`, *MAT-files*); other
//! MATLAB classes (structs, sparse and complex matrices, objects) are refused by name. Why the
//! project has its own reader and writer: `docs/design-notes.md`, *MAT-files*.

pub mod level4;
pub mod level5;

use std::path::Path;

/// The most bytes a file may have: 2 GiB, the size of a recording kept in memory.
pub const MAX_BYTES: u64 = 2 << 30;

/// The most memory the variables of one file may take once decoded (values as f64, characters,
/// cells) together with its compressed variables once inflated: 2 GiB. A file's values may be
/// stored as bytes and its variables deflated, so a small file could otherwise ask for far more
/// memory than it has bytes (a 600 KB file of deflated `uint8` zeros decodes to gigabytes of
/// f64); every size a file declares is charged against this before anything is allocated.
pub const MAX_DECODED_BYTES: u64 = 2 << 30;

/// What is left of [`MAX_DECODED_BYTES`] while a file is decoded.
pub(crate) struct Budget {
    left: u64,
}

impl Budget {
    /// A budget of `bytes`.
    pub fn new(bytes: u64) -> Self {
        Self { left: bytes }
    }
    /// Takes `bytes` from the budget, or says what would exceed it.
    pub fn charge(&mut self, bytes: u64, what: &str) -> Result<(), String> {
        if bytes > self.left {
            return Err(format!(
                "{what} would take {bytes} bytes of memory, more than the {} left of what a MAT-file may decode to here ({MAX_DECODED_BYTES} bytes: is the file damaged, or a decompression bomb?)",
                self.left
            ));
        }
        self.left -= bytes;
        Ok(())
    }
}

/// A variable's value.
#[derive(Clone, Debug, PartialEq)]
pub enum MatValue {
    /// A real matrix of `rows` × `cols`, stored column by column (MATLAB's order). Any numeric
    /// class (double, single, integers, logical) reads as f64.
    Numeric {
        /// Rows.
        rows: usize,
        /// Columns.
        cols: usize,
        /// The values, column-major: element (i, j) is `data[i + j * rows]`.
        data: Vec<f64>,
    },
    /// A character matrix: one string per row (written padded with spaces to the longest;
    /// read with the trailing spaces removed).
    Text(Vec<String>),
    /// A cell array of `rows` × `cols` values, column-major (level 5 only).
    Cell {
        /// Rows.
        rows: usize,
        /// Columns.
        cols: usize,
        /// The cells, column-major.
        items: Vec<MatValue>,
    },
}

impl MatValue {
    /// A column vector.
    pub fn column(values: &[f64]) -> Self {
        Self::Numeric {
            rows: values.len(),
            cols: 1,
            data: values.to_vec(),
        }
    }
    /// A scalar.
    pub fn scalar(v: f64) -> Self {
        Self::column(&[v])
    }
    /// A matrix from its rows (all of `cols` values).
    pub fn from_rows(rows: &[Vec<f64>], cols: usize) -> Self {
        let r = rows.len();
        let mut data = vec![0.0; r * cols];
        for (i, row) in rows.iter().enumerate() {
            for (j, v) in row.iter().take(cols).enumerate() {
                data[i + j * r] = *v;
            }
        }
        Self::Numeric { rows: r, cols, data }
    }
    /// A column cell array of strings (level 5), MATLAB's `{'V'; 'alpha'; …}`.
    pub fn strings(names: &[String]) -> Self {
        Self::Cell {
            rows: names.len(),
            cols: 1,
            items: names.iter().map(|n| Self::Text(vec![n.clone()])).collect(),
        }
    }
    /// A single string.
    pub fn text(s: &str) -> Self {
        Self::Text(vec![s.to_string()])
    }
    /// The matrix as rows, or None if this is not a numeric matrix.
    pub fn rows(&self) -> Option<Vec<Vec<f64>>> {
        match self {
            Self::Numeric { rows, cols, data } => Some(
                (0..*rows)
                    .map(|i| (0..*cols).map(|j| data[i + j * rows]).collect())
                    .collect(),
            ),
            _ => None,
        }
    }
    /// The values of a vector (a row, a column, or a scalar), or None.
    pub fn vector(&self) -> Option<&[f64]> {
        match self {
            Self::Numeric { rows, cols, data } if *rows <= 1 || *cols <= 1 => Some(data),
            _ => None,
        }
    }
    /// A list of strings: a cell array of strings (any shape, column-major), or the rows of a
    /// character matrix.
    pub fn string_list(&self) -> Option<Vec<String>> {
        match self {
            Self::Text(rows) => Some(rows.clone()),
            Self::Cell { items, .. } => items
                .iter()
                .map(|i| match i {
                    Self::Text(r) if r.len() <= 1 => Some(r.first().cloned().unwrap_or_default()),
                    _ => None,
                })
                .collect(),
            _ => None,
        }
    }
    /// What the value is, for messages: `12×1 double`, `char`, `3×1 cell`.
    pub fn describe(&self) -> String {
        match self {
            Self::Numeric { rows, cols, .. } => format!("{rows}×{cols} double"),
            Self::Text(r) => format!("{}-row char", r.len()),
            Self::Cell { rows, cols, .. } => format!("{rows}×{cols} cell"),
        }
    }
}

/// A named variable.
#[derive(Clone, Debug, PartialEq)]
pub struct MatVar {
    /// The variable's name (a MATLAB identifier: a letter, then letters, digits, `_`; at most
    /// 63 characters).
    pub name: String,
    /// Its value.
    pub value: MatValue,
}

impl MatVar {
    /// A variable.
    pub fn new(name: &str, value: MatValue) -> Self {
        Self {
            name: name.to_string(),
            value,
        }
    }
}

/// The MAT-file level (and, for level 5, compression).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Level {
    /// Level 4 (MATLAB 4, FDC 1.3): matrices and character matrices only.
    V4,
    /// Level 5 without compression (MATLAB's `save -v6`).
    V5,
    /// Level 5 with each variable zlib-compressed (MATLAB's default `save`, `-v7`).
    V5Compressed,
}

impl Level {
    /// Parses `4`, `5`, `6` (level 5 uncompressed) or `7` (level 5 compressed).
    pub fn parse(s: &str) -> Result<Self, String> {
        match s.trim() {
            "4" => Ok(Self::V4),
            "5" | "6" => Ok(Self::V5),
            "7" => Ok(Self::V5Compressed),
            other => Err(format!(
                "MAT-file level `{other}`: give 4 (MATLAB 4, FDC), 6 (level 5 uncompressed) or 7 (level 5 compressed, MATLAB's default)"
            )),
        }
    }
}

/// Checks a variable name: a MATLAB identifier of at most 63 characters.
pub fn check_name(name: &str) -> Result<(), String> {
    let mut chars = name.chars();
    let ok = chars.next().is_some_and(|c| c.is_ascii_alphabetic())
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && name.len() <= 63;
    if ok {
        Ok(())
    } else {
        Err(format!(
            "`{name}` is not a MATLAB variable name (a letter, then letters, digits or `_`, at most 63 characters)"
        ))
    }
}

/// The bytes of a file holding `vars` at `level`.
pub fn encode(vars: &[MatVar], level: Level) -> Result<Vec<u8>, String> {
    for (i, v) in vars.iter().enumerate() {
        check_name(&v.name)?;
        if vars[..i].iter().any(|w| w.name == v.name) {
            return Err(format!("the variable `{}` is given twice", v.name));
        }
    }
    match level {
        Level::V4 => level4::encode(vars),
        Level::V5 => level5::encode(vars, false),
        Level::V5Compressed => level5::encode(vars, true),
    }
}

/// Writes `vars` to `path` at `level`, atomically (`files::write_atomic`).
pub fn write(path: &Path, vars: &[MatVar], level: Level) -> Result<(), String> {
    let bytes = encode(vars, level).map_err(|e| format!("{}: {e}", path.display()))?;
    super::write_atomic(path, &bytes).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// The variables of a file's bytes, level 4 or 5 (told apart as MATLAB does: a level-5 file
/// starts with 116 bytes of text, a level-4 file with a 4-byte type code that holds a zero byte).
pub fn decode(bytes: &[u8]) -> Result<Vec<MatVar>, String> {
    decode_within(bytes, MAX_DECODED_BYTES)
}

/// [`decode`] with a budget of `limit` bytes of decoded memory instead of [`MAX_DECODED_BYTES`].
pub(crate) fn decode_within(bytes: &[u8], limit: u64) -> Result<Vec<MatVar>, String> {
    if bytes.len() as u64 > MAX_BYTES {
        return Err(format!("the file is larger than {} bytes", MAX_BYTES));
    }
    let mut budget = Budget::new(limit);
    if bytes.len() >= 128 && bytes[..4].iter().all(|b| *b != 0) {
        level5::decode(bytes, &mut budget)
    } else {
        level4::decode(bytes, &mut budget)
    }
}

/// Reads the variables of the MAT-file at `path`, with errors naming the file.
pub fn read(path: &Path) -> Result<Vec<MatVar>, String> {
    let p = path.display();
    let meta = std::fs::metadata(path).map_err(|e| format!("cannot read {p}: {e}"))?;
    if meta.len() > MAX_BYTES {
        return Err(format!(
            "{p}: the file has {} bytes, more than the {MAX_BYTES} a MAT-file may have here",
            meta.len()
        ));
    }
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read {p}: {e}"))?;
    decode(&bytes).map_err(|e| format!("{p}: {e}"))
}

/// The variable `name` of `vars`, or an error listing the ones there are.
pub fn find<'a>(vars: &'a [MatVar], name: &str, file: &str) -> Result<&'a MatValue, String> {
    vars.iter().find(|v| v.name == name).map(|v| &v.value).ok_or_else(|| {
        let all: Vec<&str> = vars.iter().map(|v| v.name.as_str()).collect();
        format!(
            "{file}: no variable `{name}`; the file holds: {}",
            if all.is_empty() {
                "nothing".to_string()
            } else {
                all.join(", ")
            }
        )
    })
}

/// A bounds-checked reader over bytes in a given byte order.
pub(crate) struct Reader<'a> {
    pub bytes: &'a [u8],
    pub pos: usize,
    pub big_endian: bool,
}

impl<'a> Reader<'a> {
    pub fn new(bytes: &'a [u8], big_endian: bool) -> Self {
        Self {
            bytes,
            pos: 0,
            big_endian,
        }
    }
    pub fn remaining(&self) -> usize {
        self.bytes.len().saturating_sub(self.pos)
    }
    pub fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        if n > self.remaining() {
            return Err(format!(
                "cut short: {what} needs {n} bytes at byte {}, only {} are left",
                self.pos,
                self.remaining()
            ));
        }
        let s = &self.bytes[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }
    pub fn u32(&mut self, what: &str) -> Result<u32, String> {
        let b: [u8; 4] = self.take(4, what)?.try_into().map_err(|_| what.to_string())?;
        Ok(if self.big_endian {
            u32::from_be_bytes(b)
        } else {
            u32::from_le_bytes(b)
        })
    }
    pub fn i32(&mut self, what: &str) -> Result<i32, String> {
        Ok(self.u32(what)? as i32)
    }
}

/// A stored number type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Num {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    I64,
    U64,
    F32,
    F64,
}

impl Num {
    /// Bytes per number.
    pub fn size(self) -> usize {
        match self {
            Num::I8 | Num::U8 => 1,
            Num::I16 | Num::U16 => 2,
            Num::I32 | Num::U32 | Num::F32 => 4,
            Num::I64 | Num::U64 | Num::F64 => 8,
        }
    }
}

/// The numbers in `bytes` (a whole number of them: the caller checks), as f64.
pub(crate) fn decode_numbers(bytes: &[u8], kind: Num, big: bool) -> Vec<f64> {
    macro_rules! conv {
        ($t:ty, $c:expr) => {{
            let a: [u8; std::mem::size_of::<$t>()] = $c.try_into().unwrap_or([0; std::mem::size_of::<$t>()]);
            (if big {
                <$t>::from_be_bytes(a)
            } else {
                <$t>::from_le_bytes(a)
            }) as f64
        }};
    }
    bytes
        .chunks_exact(kind.size())
        .map(|c| match kind {
            Num::I8 => conv!(i8, c),
            Num::U8 => conv!(u8, c),
            Num::I16 => conv!(i16, c),
            Num::U16 => conv!(u16, c),
            Num::I32 => conv!(i32, c),
            Num::U32 => conv!(u32, c),
            Num::I64 => conv!(i64, c),
            Num::U64 => conv!(u64, c),
            Num::F32 => conv!(f32, c),
            Num::F64 => conv!(f64, c),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Vec<MatVar> {
        vec![
            MatVar::new(
                "A",
                MatValue::from_rows(&[vec![1.0, 2.0, 3.0], vec![4.0, 5.0, 6.5e-300]], 3),
            ),
            MatVar::new("x", MatValue::column(&[f64::MAX, -0.0, 1e-310])),
            MatVar::new("empty", MatValue::from_rows(&[], 12)),
            MatVar::new("names", MatValue::strings(&["V".into(), "alpha".into(), "".into()])),
            MatVar::new("label", MatValue::text("Beaver 45 m/s, 6000 ft")),
        ]
    }

    /// Every level writes and reads back the same values bit for bit (level 4: cells of
    /// strings come back as a character matrix, the same strings).
    #[test]
    fn every_level_round_trips() {
        for level in [Level::V4, Level::V5, Level::V5Compressed] {
            let back = decode(&encode(&sample(), level).unwrap()).unwrap();
            assert_eq!(back.len(), sample().len(), "{level:?}");
            for (a, b) in sample().iter().zip(&back) {
                assert_eq!(a.name, b.name);
                match (&a.value, &b.value) {
                    (
                        MatValue::Numeric {
                            data: x,
                            rows: r1,
                            cols: c1,
                        },
                        MatValue::Numeric {
                            data: y,
                            rows: r2,
                            cols: c2,
                        },
                    ) => {
                        assert_eq!((r1, c1), (r2, c2), "{level:?} {}", a.name);
                        assert!(
                            x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits()),
                            "{level:?} {}",
                            a.name
                        );
                    }
                    (p, q) => assert_eq!(p.string_list(), q.string_list(), "{level:?} {}", a.name),
                }
            }
        }
    }

    /// Every prefix and every single-byte corruption of valid files gives an error or values,
    /// never a panic; bad names and duplicates are refused.
    #[test]
    fn damaged_files_never_panic() {
        for level in [Level::V4, Level::V5, Level::V5Compressed] {
            let bytes = encode(&sample(), level).unwrap();
            for n in 0..bytes.len() {
                let _ = decode(&bytes[..n]);
                let mut b = bytes.clone();
                b[n] ^= 0xA5;
                let _ = decode(&b);
            }
        }
        assert!(encode(&[MatVar::new("1x", MatValue::scalar(1.0))], Level::V5).is_err());
        let twice = [
            MatVar::new("x", MatValue::scalar(1.0)),
            MatVar::new("x", MatValue::scalar(2.0)),
        ];
        assert!(encode(&twice, Level::V4).unwrap_err().contains("twice"));
        let nested = MatValue::Cell {
            rows: 1,
            cols: 1,
            items: vec![MatValue::scalar(1.0)],
        };
        assert!(encode(&[MatVar::new("c", nested)], Level::V4)
            .unwrap_err()
            .contains("level 5"));
    }
}
