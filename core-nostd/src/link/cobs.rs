//! Consistent Overhead Byte Stuffing (Cheshire & Baker, 1999): a frame of any bytes becomes a
//! frame without zero bytes, at most one byte longer per 254, so a single 0x00 can delimit
//! frames on a byte stream and a receiver resynchronises at the next zero.

/// Why a COBS operation failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CobsError {
    /// The output buffer is too small.
    Overflow,
    /// The encoded data holds a zero byte or a code that runs past its end.
    Malformed,
}

/// Largest encoded length of `n` input bytes (without the delimiter).
pub const fn max_encoded_len(n: usize) -> usize {
    n + n / 254 + 1
}

/// Encodes `src` into `dst` (no delimiter); returns the encoded length.
pub fn encode(src: &[u8], dst: &mut [u8]) -> Result<usize, CobsError> {
    if dst.is_empty() {
        return Err(CobsError::Overflow);
    }
    let mut code_at = 0;
    let mut out = 1;
    let mut code: u8 = 1;
    for (i, &b) in src.iter().enumerate() {
        if b == 0 {
            *dst.get_mut(code_at).ok_or(CobsError::Overflow)? = code;
            code_at = out;
            out += 1;
            code = 1;
        } else {
            *dst.get_mut(out).ok_or(CobsError::Overflow)? = b;
            out += 1;
            code += 1;
            if code == 0xFF {
                *dst.get_mut(code_at).ok_or(CobsError::Overflow)? = code;
                if i + 1 == src.len() {
                    // A full block ends the input: no empty block after it (canonical COBS).
                    return Ok(out);
                }
                code_at = out;
                out += 1;
                code = 1;
            }
        }
        if out > dst.len() {
            return Err(CobsError::Overflow);
        }
    }
    *dst.get_mut(code_at).ok_or(CobsError::Overflow)? = code;
    Ok(out)
}

/// Decodes `src` (without the delimiter) into `dst`; returns the decoded length.
pub fn decode(src: &[u8], dst: &mut [u8]) -> Result<usize, CobsError> {
    let mut i = 0;
    let mut out = 0;
    while i < src.len() {
        let code = src[i];
        if code == 0 {
            return Err(CobsError::Malformed);
        }
        i += 1;
        let run = code as usize - 1;
        if i + run > src.len() {
            return Err(CobsError::Malformed);
        }
        for &b in &src[i..i + run] {
            if b == 0 {
                return Err(CobsError::Malformed);
            }
            *dst.get_mut(out).ok_or(CobsError::Overflow)? = b;
            out += 1;
        }
        i += run;
        if code != 0xFF && i < src.len() {
            *dst.get_mut(out).ok_or(CobsError::Overflow)? = 0;
            out += 1;
        }
    }
    Ok(out)
}
