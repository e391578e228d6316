//! Percent-encoding of the shareable link's fragment (`scenario=…&key=value…`).
//!
//! The app writes its fragment as plain `key=value` pairs ([`crate::AppState::fragment`]): keys,
//! numbers and option names need no escapes. Links pasted from a browser or typed by hand may
//! carry escapes (`%3D`, `%E2%88%92` for the minus sign `−`), which [`decode`] undoes.
//!
//! * `+` is a literal plus, as everywhere in a URL fragment (only HTML form bodies and query
//!   strings use it for a space): `1e+5` reads back as written, a space is `%20`.
//! * An escape is `%` and two hex digits. Anything else after a `%` (`%`, `%4`, `%zz`, `%€`) is
//!   not an escape and is kept literally; the value then names what was refused.
//! * The decoded bytes are read as UTF-8; a sequence that is not UTF-8 (`%FF`) becomes U+FFFD.

/// The value of one hex digit.
fn hex(b: u8) -> Option<u8> {
    match b {
        b'0'..=b'9' => Some(b - b'0'),
        b'a'..=b'f' => Some(b - b'a' + 10),
        b'A'..=b'F' => Some(b - b'A' + 10),
        _ => None,
    }
}

/// Undoes the percent escapes of one key or value of a link (see the module notes): never
/// fails, never panics, whatever the text.
pub fn decode(s: &str) -> String {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            // `get` works on bytes: a `%` before a multi-byte character, or at the end, is no escape
            if let (Some(hi), Some(lo)) = (b.get(i + 1).copied().and_then(hex), b.get(i + 2).copied().and_then(hex)) {
                out.push(hi << 4 | lo);
                i += 3;
                continue;
            }
        }
        out.push(b[i]);
        i += 1;
    }
    match String::from_utf8(out) {
        Ok(text) => text,
        Err(e) => String::from_utf8_lossy(e.as_bytes()).into_owned(),
    }
}

/// Escapes what would change the meaning of a key or value in a fragment (`%`, `&`, `=`, `#`,
/// `+`, spaces, controls and every non-ASCII byte), so that `decode(&encode(s)) == s`.
pub fn encode(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for &b in s.as_bytes() {
        if b.is_ascii_alphanumeric() || matches!(b, b'-' | b'.' | b'_' | b'~' | b',' | b':' | b'/') {
            out.push(b as char);
        } else {
            out.push('%');
            out.push(char::from(b"0123456789ABCDEF"[usize::from(b >> 4)]));
            out.push(char::from(b"0123456789ABCDEF"[usize::from(b & 15)]));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_decode_and_everything_else_stays() {
        assert_eq!(decode("a%3Db"), "a=b");
        assert_eq!(decode("a%3db"), "a=b", "lower-case hex");
        // the escape at the very end (the old decoder skipped it)
        assert_eq!(decode("%41"), "A");
        assert_eq!(decode("x%41"), "xA");
        // not escapes: kept literally
        assert_eq!(decode("%"), "%");
        assert_eq!(decode("%4"), "%4");
        assert_eq!(decode("a%"), "a%");
        assert_eq!(decode("%zz"), "%zz");
        assert_eq!(decode("%4g"), "%4g");
        assert_eq!(decode("%%41"), "%A");
        assert_eq!(decode("%-1"), "%-1");
        // a `%` before a multi-byte character (the old decoder panicked slicing inside it)
        assert_eq!(decode("%€"), "%€");
        assert_eq!(decode("%4€"), "%4€");
        assert_eq!(decode("€%"), "€%");
        // multi-byte UTF-8 in escapes, and raw non-ASCII text
        assert_eq!(decode("%E2%82%AC"), "€");
        assert_eq!(decode("%e2%82%ac5"), "€5");
        assert_eq!(decode("%E2%88%921"), "−1");
        assert_eq!(decode("Linköping"), "Linköping");
        // bytes that are not UTF-8: replacement characters, the rest intact
        assert_eq!(decode("a%FFb"), "a\u{fffd}b");
        assert_eq!(decode("%E2%82"), "\u{fffd}");
        // `+` is a plus in a fragment; a space is %20
        assert_eq!(decode("1e+5"), "1e+5");
        assert_eq!(decode("a%20b"), "a b");
        assert_eq!(decode(""), "");
    }

    #[test]
    fn encode_round_trips_and_leaves_the_apps_own_fragments_alone() {
        for s in ["", "a=b&c", "%", "%41", "1e+5", "a b", "€", "−3,5", "#x", "\u{0}\u{7f}", "😀"] {
            assert_eq!(decode(&encode(s)), s, "{s:?} → {}", encode(s));
        }
        for s in [
            "robot-current-step",
            "arm.spring_stiffness",
            "7.5e-5",
            "-3",
            "two-in-series",
            "tr-bdf2",
        ] {
            assert_eq!(encode(s), s);
        }
        assert_eq!(encode("a=b&c#d+e f%"), "a%3Db%26c%23d%2Be%20f%25");
    }
}
