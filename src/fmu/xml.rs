//! Text helpers for the model descriptions of both FMI versions: XML escaping, numbers as written,
//! and the FNV-1a 128 hash that turns a description into its GUID or instantiation token.

use super::variables::Value;

/// XML attribute escaping.
pub fn escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            c => o.push(c),
        }
    }
    o
}

/// A real number as written to XML: Rust's shortest round-trip form (`{:?}`), a valid xs:double.
pub fn real(v: f64) -> String {
    format!("{v:?}")
}

/// A value as written to a `start` attribute.
pub fn value_text(v: Value) -> String {
    match v {
        Value::Real(x) => real(x),
        Value::Integer(i) => i.to_string(),
        Value::Boolean(b) => b.to_string(),
    }
}

/// FNV-1a, 128 bit.
pub fn fnv1a_128(bytes: &[u8]) -> u128 {
    const OFFSET: u128 = 0x6c62272e07bb014262b821756295c58d;
    const PRIME: u128 = 0x0000000001000000000000000000013B;
    let mut h = OFFSET;
    for b in bytes {
        h ^= *b as u128;
        h = h.wrapping_mul(PRIME);
    }
    h
}

/// A 128-bit hash as a GUID text, `{8-4-4-4-12}` (38 ASCII bytes).
pub fn guid_text(h: u128) -> [u8; 38] {
    let hex = format!("{h:032x}");
    let text = format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    );
    let mut b = [0u8; 38];
    b.copy_from_slice(text.as_bytes());
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    /// FNV-1a's published offset basis: the hash of no bytes is the offset itself, and one byte
    /// 'a' gives the value listed for FNV-1a 128 in the reference tables (draft-eastlake-fnv).
    #[test]
    fn fnv1a_128_reference_values() {
        assert_eq!(fnv1a_128(b""), 0x6c62272e07bb014262b821756295c58d);
        assert_eq!(fnv1a_128(b"a"), 0xd228cb696f1a8caf78912b704e4a8964);
    }
}
