//! Level-5 MAT-files (MATLAB 5 to today's `save`; `-v6` uncompressed, `-v7` compressed).
//!
//! A 128-byte header (116 bytes of text, 8 of subsystem offset, the version 0x0100 and the
//! byte-order mark `IM`), then data elements, each an 8-byte tag (type, byte count; or a
//! 4-byte tag with up to 4 bytes of data, the small format) and its data padded to 8 bytes.
//! A variable is an `miMATRIX` element: array flags (class, complex/logical bits), dimensions,
//! name, then the values; `miCOMPRESSED` holds one such element deflated with zlib.

use super::{decode_numbers, MatValue, MatVar, Num, Reader, MAX_BYTES};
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
fn parse_matrix(bytes: &[u8], big: bool, depth: usize, shown: &str) -> Result<(String, MatValue), String> {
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
    let name = String::from_utf8_lossy(name).into_owned();
    let shown = if name.is_empty() {
        shown.to_string()
    } else {
        format!("`{name}`")
    };
    let count = rows
        .checked_mul(cols)
        .filter(|n| *n <= bytes.len())
        .ok_or_else(|| format!("{shown}: {rows}×{cols} does not fit in the file"))?;
    let value = match class {
        CLASS_CELL => {
            let mut items = Vec::with_capacity(count);
            for k in 0..count {
                let (ty, data) = sub(&mut r, "a cell")?;
                if ty != MI_MATRIX {
                    return Err(format!("{shown}: cell {} is not an array", k + 1));
                }
                items.push(parse_matrix(data, big, depth + 1, &format!("{shown}{{{}}}", k + 1))?.1);
            }
            MatValue::Cell { rows, cols, items }
        }
        CLASS_CHAR => {
            let (ty, data) = sub(&mut r, "the characters")?;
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

/// The variables of a level-5 file.
pub fn decode(bytes: &[u8]) -> Result<Vec<MatVar>, String> {
    let big = match &bytes[126..128] {
        b"IM" => false,
        b"MI" => true,
        _ => return Err("not a MAT-file (no level-5 byte-order mark `IM` at byte 126, and no level-4 header)".into()),
    };
    let mut r = Reader::new(bytes, big);
    r.pos = 128;
    let mut vars = vec![];
    let mut add = |data: &[u8], at: usize| -> Result<(), String> {
        let (name, value) = parse_matrix(data, big, 0, &format!("the variable at byte {at}"))?;
        vars.push(MatVar { name, value });
        Ok(())
    };
    while r.remaining() >= 8 {
        let at = r.pos;
        let (ty, data) = sub(&mut r, "a variable")?;
        match ty {
            MI_MATRIX => add(data, at)?,
            MI_COMPRESSED => {
                let mut inflated = vec![];
                flate2::read::ZlibDecoder::new(data)
                    .take(MAX_BYTES + 1)
                    .read_to_end(&mut inflated)
                    .map_err(|e| format!("the compressed variable at byte {at} cannot be inflated: {e}"))?;
                if inflated.len() as u64 > MAX_BYTES {
                    return Err(format!(
                        "the compressed variable at byte {at} inflates to more than {MAX_BYTES} bytes"
                    ));
                }
                let mut inner = Reader::new(&inflated, big);
                let (ty, data) = sub(&mut inner, "a compressed variable")?;
                if ty == MI_MATRIX {
                    add(data, at)?;
                }
            }
            _ => {} // other top-level elements (none in practice) carry no variable
        }
    }
    Ok(vars)
}
