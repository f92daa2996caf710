//! Level-4 MAT-files (MATLAB 4; FDC 1.3's `.tri` and `.lin` files).
//!
//! A file is a sequence of matrices, each a 20-byte header of five 32-bit integers — the type
//! code MOPT (M the number format: 0 little-endian, 1 big-endian IEEE; O = 0; P the stored
//! type: 0 double, 1 single, 2 int32, 3 int16, 4 uint16, 5 uint8; T: 0 numeric, 1 text,
//! 2 sparse), rows, columns, a complex flag and the name's length with its NUL — then the name
//! and the values column by column. Written here: doubles, little-endian; text as doubles of
//! the character codes (T = 1).

use super::{decode_numbers, Budget, MatValue, MatVar, Num, Reader};

/// Pads strings to a character matrix (rows × the longest length), column-major codes.
fn char_matrix(rows: &[String]) -> (usize, usize, Vec<f64>) {
    let chars: Vec<Vec<char>> = rows.iter().map(|s| s.chars().collect()).collect();
    let cols = chars.iter().map(Vec::len).max().unwrap_or(0);
    let r = rows.len();
    let mut data = vec![f64::from(b' '); r * cols];
    for (i, row) in chars.iter().enumerate() {
        for (j, c) in row.iter().enumerate() {
            data[i + j * r] = f64::from(u32::from(*c));
        }
    }
    (r, cols, data)
}

/// The bytes of a level-4 file. A cell array of strings is written as a character matrix
/// (level 4 has no cells); other cells are refused.
pub fn encode(vars: &[MatVar]) -> Result<Vec<u8>, String> {
    let mut out = vec![];
    for v in vars {
        let (kind, rows, cols, data) = match &v.value {
            MatValue::Numeric { rows, cols, data } => (0, *rows, *cols, data.clone()),
            MatValue::Text(t) => {
                let (r, c, d) = char_matrix(t);
                (1, r, c, d)
            }
            cell @ MatValue::Cell { .. } => {
                let names = cell.string_list().ok_or_else(|| {
                    format!(
                        "`{}`: a level-4 MAT-file holds no cell arrays (only strings, as a character matrix); write level 5",
                        v.name
                    )
                })?;
                let (r, c, d) = char_matrix(&names);
                (1, r, c, d)
            }
        };
        let dim = |n: usize| i32::try_from(n).map_err(|_| format!("`{}`: {n} is too large for a level-4 file", v.name));
        for x in [kind, dim(rows)?, dim(cols)?, 0, dim(v.name.len() + 1)?] {
            out.extend_from_slice(&x.to_le_bytes());
        }
        out.extend_from_slice(v.name.as_bytes());
        out.push(0);
        for x in data {
            out.extend_from_slice(&x.to_le_bytes());
        }
    }
    Ok(out)
}

/// The variables of a level-4 file.
pub(crate) fn decode(bytes: &[u8], budget: &mut Budget) -> Result<Vec<MatVar>, String> {
    let mut vars = vec![];
    let mut pos = 0;
    while pos < bytes.len() {
        let at = pos;
        let head = bytes
            .get(pos..pos + 4)
            .ok_or_else(|| format!("cut short: a matrix header at byte {at} is incomplete"))?;
        let le = i32::from_le_bytes([head[0], head[1], head[2], head[3]]);
        // The type code tells the byte order: M = 0 little-endian, M = 1 big-endian.
        let big = !(0..1000).contains(&le);
        let mut r = Reader::new(bytes, big);
        r.pos = pos;
        let code = r.i32("the type code")?;
        let (m, o, p, t) = (code / 1000, (code / 100) % 10, (code / 10) % 10, code % 10);
        if !(0..=1).contains(&m) || o != 0 || code < 0 {
            return Err(format!(
                "byte {at}: type code {code} is not a level-4 MAT-file matrix (or uses a VAX or Cray number format, which is not read)"
            ));
        }
        let rows = r.i32("the row count")?;
        let cols = r.i32("the column count")?;
        let imag = r.i32("the complex flag")?;
        let namlen = r.i32("the name length")?;
        if rows < 0 || cols < 0 || !(1..=4096).contains(&namlen) {
            return Err(format!(
                "byte {at}: a matrix header with {rows} rows, {cols} columns and a name of {namlen} bytes is not valid"
            ));
        }
        let name_bytes = r.take(namlen as usize, "the name")?;
        let name = String::from_utf8_lossy(name_bytes.split(|b| *b == 0).next().unwrap_or(&[])).into_owned();
        let kind = match p {
            0 => Num::F64,
            1 => Num::F32,
            2 => Num::I32,
            3 => Num::I16,
            4 => Num::U16,
            5 => Num::U8,
            _ => {
                return Err(format!(
                    "`{name}` (byte {at}): stored number type {p} is not a level-4 type"
                ))
            }
        };
        if t == 2 {
            return Err(format!(
                "`{name}`: sparse matrices are not read; save it full (`full(x)`)"
            ));
        }
        if t > 2 {
            return Err(format!("`{name}` (byte {at}): matrix type {t} is not a level-4 type"));
        }
        if imag != 0 {
            return Err(format!("`{name}`: complex matrices are not read; save its real part"));
        }
        let (rows, cols) = (rows as usize, cols as usize);
        let n = rows
            .checked_mul(cols)
            .and_then(|n| n.checked_mul(kind.size()))
            .ok_or_else(|| format!("`{name}`: {rows}×{cols} is too large"))?;
        let values = r.take(n, &format!("the values of `{name}`"))?;
        budget.charge(
            (rows * cols) as u64 * 8
                + rows as u64 * super::level5::row_bytes(if t == 1 { 4 } else { 6 }, cols)
                + namlen as u64,
            &format!("`{name}` ({rows}×{cols})"),
        )?;
        let data = decode_numbers(values, kind, big);
        pos = r.pos;
        let value = if t == 1 {
            let text = (0..rows)
                .map(|i| {
                    let s: String = (0..cols)
                        .map(|j| char::from_u32(data[i + j * rows] as u32).unwrap_or('\u{fffd}'))
                        .collect();
                    s.trim_end().to_string()
                })
                .collect();
            MatValue::Text(text)
        } else {
            MatValue::Numeric { rows, cols, data }
        };
        budget.charge(std::mem::size_of::<MatVar>() as u64, &format!("`{name}`"))?;
        vars.push(MatVar { name, value });
    }
    Ok(vars)
}
