//! Level-5 MAT-files (MATLAB 5 to today's `save`; `-v6` uncompressed, `-v7` compressed).
//!
//! A 128-byte header (116 bytes of text, 8 of subsystem offset, the version 0x0100 and the
//! byte-order mark `IM`), then data elements, each an 8-byte tag (type, byte count; or a
//! 4-byte tag with up to 4 bytes of data, the small format) and its data padded to 8 bytes.
//! A variable is an `miMATRIX` element: array flags (class, complex/logical bits), dimensions,
//! name, then the values; `miCOMPRESSED` holds one such element deflated with zlib.

use super::{decode_numbers, Budget, MatValue, MatVar, Num, Reader};
use std::io::{Read, Write};

const MI_INT8: u32 = 1;
const MI_UINT8: u32 = 2;
const MI_INT16: u32 = 3;
const MI_UINT16: u32 = 4;
const MI_INT32: u32 = 5;
const MI_UINT32: u32 = 6;
const MI_SINGLE: u32 = 7;
const MI_DOUBLE: u32 = 9;
const MI_INT64: u32 = 12;
const MI_UINT64: u32 = 13;
const MI_MATRIX: u32 = 14;
const MI_COMPRESSED: u32 = 15;
const MI_UTF8: u32 = 16;
const MI_UTF16: u32 = 17;
const MI_UTF32: u32 = 18;

/// What the decoder charges a row of a matrix of `cols` columns beyond its values: a string
/// (its header and allocation) for a character matrix, a list for a numeric matrix read by rows
/// (`MatValue::rows`; not for a column, read as a vector), nothing for a cell array.
pub(crate) fn row_bytes(class: u8, cols: usize) -> u64 {
    match class {
        CLASS_CHAR => 64,
        CLASS_CELL => 0,
        _ if cols == 1 => 0,
        _ => 24,
    }
}

const CLASS_CELL: u8 = 1;
const CLASS_CHAR: u8 = 4;
const CLASS_DOUBLE: u8 = 6;

fn element(out: &mut Vec<u8>, ty: u32, data: &[u8]) {
    out.extend_from_slice(&ty.to_le_bytes());
    out.extend_from_slice(&(data.len() as u32).to_le_bytes());
    out.extend_from_slice(data);
    out.resize(out.len().next_multiple_of(8), 0);
}

fn matrix(out: &mut Vec<u8>, name: &str, value: &MatValue) -> Result<(), String> {
    let mut c = vec![];
    let (class, rows, cols) = match value {
        MatValue::Numeric { rows, cols, .. } => (CLASS_DOUBLE, *rows, *cols),
        MatValue::Text(t) => (
            CLASS_CHAR,
            t.len(),
            t.iter().map(|s| s.chars().count()).max().unwrap_or(0),
        ),
        MatValue::Cell { rows, cols, .. } => (CLASS_CELL, *rows, *cols),
    };
    let dim = |n: usize| i32::try_from(n).map_err(|_| format!("`{name}`: dimension {n} is too large"));
    let mut flags = [0u8; 8];
    flags[0] = class;
    element(&mut c, MI_UINT32, &flags);
    let mut dims = dim(rows)?.to_le_bytes().to_vec();
    dims.extend_from_slice(&dim(cols)?.to_le_bytes());
    element(&mut c, MI_INT32, &dims);
    element(&mut c, MI_INT8, name.as_bytes());
    match value {
        MatValue::Numeric { data, .. } => {
            if data.len() != rows * cols {
                return Err(format!("`{name}`: {} values for a {rows}×{cols} matrix", data.len()));
            }
            let bytes: Vec<u8> = data.iter().flat_map(|v| v.to_le_bytes()).collect();
            element(&mut c, MI_DOUBLE, &bytes);
        }
        MatValue::Text(t) => {
            let mut codes = vec![u16::from(b' '); rows * cols];
            for (i, s) in t.iter().enumerate() {
                for (j, ch) in s.chars().enumerate() {
                    codes[i + j * rows] = u16::try_from(u32::from(ch)).unwrap_or(0xFFFD);
                }
            }
            let bytes: Vec<u8> = codes.iter().flat_map(|v| v.to_le_bytes()).collect();
            element(&mut c, MI_UINT16, &bytes);
        }
        MatValue::Cell { items, .. } => {
            if items.len() != rows * cols {
                return Err(format!(
                    "`{name}`: {} cells for a {rows}×{cols} cell array",
                    items.len()
                ));
            }
            for item in items {
                matrix(&mut c, "", item)?;
            }
        }
    }
    element(out, MI_MATRIX, &c);
    Ok(())
}

/// The bytes of a level-5 file; `compress` deflates each variable (MATLAB's `-v7`).
pub fn encode(vars: &[MatVar], compress: bool) -> Result<Vec<u8>, String> {
    let mut out = Vec::with_capacity(128);
    let text = format!(
        "MATLAB 5.0 MAT-file, Platform: dasmat {}, Created by: dasmat-rs",
        env!("CARGO_PKG_VERSION")
    );
    out.extend_from_slice(text.as_bytes());
    out.resize(116, b' ');
    out.extend_from_slice(&[0; 8]);
    out.extend_from_slice(&0x0100u16.to_le_bytes());
    out.extend_from_slice(b"IM");
    for v in vars {
        if compress {
            let mut m = vec![];
            matrix(&mut m, &v.name, &v.value)?;
            let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::default());
            z.write_all(&m).map_err(|e| format!("compressing `{}`: {e}", v.name))?;
            let z = z.finish().map_err(|e| format!("compressing `{}`: {e}", v.name))?;
            out.extend_from_slice(&MI_COMPRESSED.to_le_bytes());
            out.extend_from_slice(
                &u32::try_from(z.len())
                    .map_err(|_| format!("`{}` is too large for a MAT-file", v.name))?
                    .to_le_bytes(),
            );
            out.extend_from_slice(&z);
        } else {
            matrix(&mut out, &v.name, &v.value)?;
        }
    }
    Ok(out)
}

/// One data element: (type, data), the reader moved past its padding.
fn sub<'a>(r: &mut Reader<'a>, what: &str) -> Result<(u32, &'a [u8]), String> {
    let first = r.u32(what)?;
    if first >> 16 != 0 {
        // Small element: byte count in the upper half, type in the lower; 4 bytes of data.
        let (ty, n) = (first & 0xFFFF, (first >> 16) as usize);
        let data = r.take(4, what)?;
        if n > 4 {
            return Err(format!("{what}: a small data element of {n} bytes (at most 4)"));
        }
        return Ok((ty, &data[..n]));
    }
    let n = r.u32(what)? as usize;
    let data = r.take(n, what)?;
    // Compressed variables are not padded (MATLAB and scipy write them back to back).
    if first != MI_COMPRESSED {
        let pad = n.next_multiple_of(8) - n;
        r.take(pad.min(r.remaining()), what)?;
    }
    Ok((first, data))
}

fn num_kind(ty: u32) -> Option<Num> {
    Some(match ty {
        MI_INT8 => Num::I8,
        MI_UINT8 => Num::U8,
        MI_INT16 => Num::I16,
        MI_UINT16 => Num::U16,
        MI_INT32 => Num::I32,
        MI_UINT32 => Num::U32,
        MI_INT64 => Num::I64,
        MI_UINT64 => Num::U64,
        MI_SINGLE => Num::F32,
        MI_DOUBLE => Num::F64,
        _ => return None,
    })
}

fn class_name(class: u8) -> &'static str {
    match class {
        2 => "a struct (save its fields as variables)",
        3 => "an object",
        5 => "a sparse matrix (save it full: `full(x)`)",
        16 => "a function handle",
        17 => "an opaque object (string, table, datetime: save it as char or double)",
        _ => "of a class that is not read",
    }
}

/// Parses the contents of an `miMATRIX` element: (name, value).
fn parse_matrix(
    bytes: &[u8],
    big: bool,
    depth: usize,
    shown: &str,
    budget: &mut Budget,
) -> Result<(String, MatValue), String> {
    if bytes.is_empty() {
        return Ok((
            String::new(),
            MatValue::Numeric {
                rows: 0,
                cols: 0,
                data: vec![],
            },
        ));
    }
    if depth > 16 {
        return Err(format!("{shown}: cells nested deeper than 16 levels"));
    }
    let mut r = Reader::new(bytes, big);
    let (ty, flags) = sub(&mut r, "the array flags")?;
    if ty != MI_UINT32 || flags.len() < 4 {
        return Err(format!("{shown}: an array without its array flags"));
    }
    let word = if big {
        u32::from_be_bytes([flags[0], flags[1], flags[2], flags[3]])
    } else {
        u32::from_le_bytes([flags[0], flags[1], flags[2], flags[3]])
    };
    let class = (word & 0xFF) as u8;
    let complex = (word >> 8) & 0x08 != 0;
    let (ty, dims) = sub(&mut r, "the dimensions")?;
    if ty != MI_INT32 || dims.len() < 8 || dims.len() % 4 != 0 {
        return Err(format!("{shown}: an array without valid dimensions"));
    }
    let dims = decode_numbers(dims, Num::I32, big);
    if dims.iter().any(|d| *d < 0.0) || dims[2..].iter().any(|d| *d != 1.0) {
        return Err(format!(
            "{shown}: an array of dimensions {dims:?}: only matrices (2-D) are read"
        ));
    }
    let (rows, cols) = (dims[0] as usize, dims[1] as usize);
    let (_, name) = sub(&mut r, "the name")?;
    if name.len() > 4096 {
        return Err(format!(
            "{shown}: a variable name of {} bytes (MATLAB's have at most 63)",
            name.len()
        ));
    }
    let name = String::from_utf8_lossy(name).into_owned();
    let shown = if name.is_empty() {
        shown.to_string()
    } else {
        format!("`{name}`")
    };
    // A row costs its own (`MatValue::rows` makes one list a row, a character matrix one
    // string a row) even with no columns: a 2³¹ × 0 matrix holds no value and would still make
    // 2³¹ lists.
    budget.charge(
        name.len() as u64 + rows as u64 * row_bytes(class, cols),
        &format!("{shown} ({rows}×{cols}, with its name)"),
    )?;
    let count = rows
        .checked_mul(cols)
        .filter(|n| *n <= bytes.len())
        .ok_or_else(|| format!("{shown}: {rows}×{cols} does not fit in the file"))?;
    let value = match class {
        CLASS_CELL => {
            // Each cell is an element of at least its 8-byte tag.
            if count > bytes.len() / 8 {
                return Err(format!("{shown}: {rows}×{cols} cells do not fit in the file"));
            }
            budget.charge(
                (count * std::mem::size_of::<MatValue>()) as u64,
                &format!("{shown} ({rows}×{cols} cells)"),
            )?;
            let mut items = Vec::with_capacity(count);
            for k in 0..count {
                let (ty, data) = sub(&mut r, "a cell")?;
                if ty != MI_MATRIX {
                    return Err(format!("{shown}: cell {} is not an array", k + 1));
                }
                items.push(parse_matrix(data, big, depth + 1, &format!("{shown}{{{}}}", k + 1), budget)?.1);
            }
            MatValue::Cell { rows, cols, items }
        }
        CLASS_CHAR => {
            let (ty, data) = sub(&mut r, "the characters")?;
            // A char, and the string it goes into.
            budget.charge(
                (data.len() + count) as u64 * 5,
                &format!("{shown} ({rows}×{cols} characters)"),
            )?;
            let chars: Vec<char> = match ty {
                MI_UTF8 | MI_UINT8 | MI_INT8 => String::from_utf8_lossy(data).chars().collect(),
                MI_UTF16 | MI_UINT16 => {
                    let units = decode_numbers(data, Num::U16, big);
                    char::decode_utf16(units.iter().map(|u| *u as u16))
                        .map(|c| c.unwrap_or('\u{fffd}'))
                        .collect()
                }
                MI_UTF32 | MI_UINT32 => decode_numbers(data, Num::U32, big)
                    .iter()
                    .map(|u| char::from_u32(*u as u32).unwrap_or('\u{fffd}'))
                    .collect(),
                _ => return Err(format!("{shown}: characters stored as type {ty}")),
            };
            if chars.len() != count {
                return Err(format!(
                    "{shown}: {} characters for a {rows}×{cols} char array",
                    chars.len()
                ));
            }
            MatValue::Text(
                (0..rows)
                    .map(|i| {
                        (0..cols)
                            .map(|j| chars[i + j * rows])
                            .collect::<String>()
                            .trim_end()
                            .to_string()
                    })
                    .collect(),
            )
        }
        6..=15 => {
            if complex {
                return Err(format!("{shown}: a complex matrix; save its real part (`real(x)`)"));
            }
            let (ty, data) = sub(&mut r, "the values")?;
            let kind = num_kind(ty).ok_or_else(|| format!("{shown}: values stored as type {ty}"))?;
            if data.len() != count * kind.size() {
                return Err(format!(
                    "{shown}: {} bytes of values for a {rows}×{cols} matrix",
                    data.len()
                ));
            }
            budget.charge(count as u64 * 8, &format!("{shown} ({rows}×{cols} values)"))?;
            MatValue::Numeric {
                rows,
                cols,
                data: decode_numbers(data, kind, big),
            }
        }
        other => return Err(format!("{shown} is {}", class_name(other))),
    };
    Ok((name, value))
}

/// Inflates the compressed variable at byte `at`: no more than the element its first tag
/// declares (and the padding to 8 bytes), that size charged against `budget` before it is
/// inflated. A stream that holds more than its tag declares, or whose tag is cut short, is
/// refused with where it is.
fn inflate(data: &[u8], big: bool, at: usize, budget: &mut Budget) -> Result<Vec<u8>, String> {
    let cannot = |e: std::io::Error| format!("the compressed variable at byte {at} cannot be inflated: {e}");
    let mut z = flate2::read::ZlibDecoder::new(data);
    let mut tag = [0u8; 8];
    z.read_exact(&mut tag).map_err(cannot)?;
    let word = |b: &[u8]| {
        let b = [b[0], b[1], b[2], b[3]];
        u64::from(if big {
            u32::from_be_bytes(b)
        } else {
            u32::from_le_bytes(b)
        })
    };
    // A small element (its count in the tag's upper half) is the tag alone.
    let declared = if word(&tag[..4]) >> 16 != 0 { 0 } else { word(&tag[4..]) };
    budget.charge(
        8 + declared,
        &format!("the compressed variable at byte {at}, whose element declares {declared} bytes,"),
    )?;
    // Grown as the bytes come: a tag may declare more than the stream holds.
    let mut out = Vec::with_capacity((8 + declared).min(1 << 20) as usize);
    out.extend_from_slice(&tag);
    // At most 7 bytes of padding may follow the declared element; one more byte is too many.
    let most = declared.next_multiple_of(8) + 1;
    z.take(most).read_to_end(&mut out).map_err(cannot)?;
    if (out.len() as u64 - 8) >= most {
        return Err(format!(
            "the compressed variable at byte {at} inflates to more than the {declared} bytes its element declares"
        ));
    }
    Ok(out)
}

/// The variables of a level-5 file.
pub(crate) fn decode(bytes: &[u8], budget: &mut Budget) -> Result<Vec<MatVar>, String> {
    let big = match &bytes[126..128] {
        b"IM" => false,
        b"MI" => true,
        _ => return Err("not a MAT-file (no level-5 byte-order mark `IM` at byte 126, and no level-4 header)".into()),
    };
    let mut r = Reader::new(bytes, big);
    r.pos = 128;
    let mut vars = vec![];
    while r.remaining() >= 8 {
        let at = r.pos;
        let (ty, data) = sub(&mut r, "a variable")?;
        let shown = format!("the variable at byte {at}");
        let inflated;
        let matrix = match ty {
            MI_MATRIX => data,
            MI_COMPRESSED => {
                inflated = inflate(data, big, at, budget)?;
                let mut inner = Reader::new(&inflated, big);
                match sub(&mut inner, "a compressed variable")? {
                    (MI_MATRIX, data) => data,
                    _ => continue, // a compressed element that is not a variable
                }
            }
            _ => continue, // other top-level elements (none in practice) carry no variable
        };
        budget.charge(std::mem::size_of::<MatVar>() as u64, &shown)?;
        let (name, value) = parse_matrix(matrix, big, 0, &shown, budget)?;
        vars.push(MatVar { name, value });
    }
    Ok(vars)
}

#[cfg(test)]
mod tests {
    use super::super::{decode_within, MAX_DECODED_BYTES};
    use super::*;

    /// A level-5 file of one compressed `uint8` column of `n` zeros, whose inner element
    /// declares `declared` bytes (its true size when `None`), followed by `extra` zero bytes in
    /// the deflated stream: a few hundred bytes that decode to 8 bytes a value.
    fn deflated_zeros(n: usize, declared: Option<u32>, extra: usize) -> Vec<u8> {
        let mut c = vec![];
        element(&mut c, MI_UINT32, &[9, 0, 0, 0, 0, 0, 0, 0]); // class 9: uint8
        let mut dims = (n as i32).to_le_bytes().to_vec();
        dims.extend_from_slice(&1i32.to_le_bytes());
        element(&mut c, MI_INT32, &dims);
        element(&mut c, MI_INT8, b"z");
        element(&mut c, MI_UINT8, &vec![0; n]);
        let mut m = vec![];
        element(&mut m, MI_MATRIX, &c);
        if let Some(d) = declared {
            m[4..8].copy_from_slice(&d.to_le_bytes());
        }
        m.extend(std::iter::repeat_n(0, extra));
        let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::best());
        z.write_all(&m).unwrap();
        let z = z.finish().unwrap();
        let mut out = encode(&[], false).unwrap();
        out.extend_from_slice(&MI_COMPRESSED.to_le_bytes());
        out.extend_from_slice(&(z.len() as u32).to_le_bytes());
        out.extend_from_slice(&z);
        out
    }

    /// A file whose values are stored as bytes and deflated decodes to 8 bytes a value: what
    /// it would take is charged before it is allocated, and a file that asks for more than the
    /// budget is refused with a message that says so (issue 30, item 5: a 583 KB file asked for
    /// one 4.8 GB allocation). Within the budget the same file reads.
    #[test]
    fn a_decompression_bomb_is_refused_before_it_is_allocated() {
        let n = 400_000;
        let bomb = deflated_zeros(n, None, 0);
        assert!(bomb.len() < 2_000, "{} bytes", bomb.len());
        let err = decode_within(&bomb, 3_000_000).unwrap_err();
        assert!(err.contains("`z` (400000×1 values) would take 3200000 bytes"), "{err}");
        assert!(err.contains("decompression bomb"), "{err}");
        let vars = decode_within(&bomb, 4_000_000).unwrap();
        assert_eq!(vars[0].value.vector().map(<[f64]>::len), Some(n));
        // The inflated bytes count too: a budget below the element itself stops the inflation.
        let err = decode_within(&bomb, 100_000).unwrap_err();
        assert!(err.contains("whose element declares"), "{err}");
        // A tag that declares more than the budget is refused before anything is inflated.
        let err = decode_within(&deflated_zeros(16, Some(u32::MAX - 8), 0), MAX_DECODED_BYTES).unwrap_err();
        assert!(err.contains("declares 4294967287 bytes"), "{err}");
    }

    /// A deflated stream may hold its element and its padding, no more; one whose tag declares
    /// less than it holds is refused, with where it is.
    #[test]
    fn a_stream_longer_than_its_element_is_refused() {
        assert!(decode_within(&deflated_zeros(16, None, 0), 1 << 20).is_ok());
        // The element is 72 bytes, a whole number of 8: no padding may follow.
        let err = decode_within(&deflated_zeros(16, None, 1), 1 << 20).unwrap_err();
        assert!(err.contains("at byte 128 inflates to more than the 72 bytes"), "{err}");
        let err = decode_within(&deflated_zeros(16, None, 1 << 20), 1 << 20).unwrap_err();
        assert!(err.contains("inflates to more than"), "{err}");
    }

    /// A cell array whose dimensions claim more cells than its element can hold (each cell is
    /// an element of 8 bytes or more) is refused before its list is allocated: in a 2 GiB file,
    /// a list of 2³¹ cells would have asked for ~100 GB.
    #[test]
    fn a_cell_array_larger_than_its_file_is_refused() {
        let mut c = vec![];
        element(&mut c, MI_UINT32, &[CLASS_CELL, 0, 0, 0, 0, 0, 0, 0]);
        let mut dims = 500_000i32.to_le_bytes().to_vec();
        dims.extend_from_slice(&1i32.to_le_bytes());
        element(&mut c, MI_INT32, &dims);
        element(&mut c, MI_INT8, b"c");
        // Bytes enough for 500,000 values, not for 500,000 elements of 8 bytes or more.
        c.extend(std::iter::repeat_n(0, 1 << 20));
        let mut file = encode(&[], false).unwrap();
        element(&mut file, MI_MATRIX, &c);
        let err = decode_within(&file, MAX_DECODED_BYTES).unwrap_err();
        assert!(err.contains("`c`: 500000×1 cells do not fit in the file"), "{err}");
    }

    /// Rows and columns are charged even when the other dimension is 0 (red-team review: a
    /// 22-byte level-4 file and a small level-5 one of 2³¹−1 × 0 made every reader abort).
    #[test]
    fn a_matrix_of_no_values_and_many_rows_is_refused() {
        let mut l4 = vec![];
        for v in [1i32, 0x7fff_ffff, 0, 0, 2] {
            l4.extend_from_slice(&v.to_le_bytes());
        }
        l4.extend_from_slice(b"x\0");
        let err = decode_within(&l4, MAX_DECODED_BYTES).unwrap_err();
        assert!(err.contains("`x` (2147483647×0) would take"), "{err}");
        for class in [CLASS_CHAR, CLASS_DOUBLE] {
            let mut c = vec![];
            element(&mut c, MI_UINT32, &[class, 0, 0, 0, 0, 0, 0, 0]);
            let mut dims = 0x7fff_ffffi32.to_le_bytes().to_vec();
            dims.extend_from_slice(&0i32.to_le_bytes());
            element(&mut c, MI_INT32, &dims);
            element(&mut c, MI_INT8, b"A");
            element(&mut c, if class == CLASS_CHAR { MI_UTF8 } else { MI_DOUBLE }, &[]);
            let mut file = encode(&[], false).unwrap();
            element(&mut file, MI_MATRIX, &c);
            let err = decode_within(&file, MAX_DECODED_BYTES).unwrap_err();
            assert!(err.contains("`A` (2147483647×0, with its name) would take"), "{err}");
        }
    }
}
