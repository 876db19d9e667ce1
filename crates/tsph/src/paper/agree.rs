//! Whether two reports agree: the same words, and numbers within a tolerance.

/// The numbers of a Markdown text, in order, and the text without them: to
/// compare two reports within a tolerance.
fn numbers_and_words(text: &str) -> (Vec<f64>, String) {
    let mut numbers = Vec::new();
    let mut words = String::new();
    let bytes = text.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        let starts_number = bytes[i].is_ascii_digit()
            || (bytes[i] == b'-'
                && i + 1 < bytes.len()
                && bytes[i + 1].is_ascii_digit()
                && (i == 0 || !bytes[i - 1].is_ascii_alphanumeric()));
        if starts_number
            && (i == 0
                || !(bytes[i - 1].is_ascii_alphanumeric()
                    || bytes[i - 1] == b'_'
                    || bytes[i - 1] == b'.'))
        {
            let mut j = i + 1;
            while j < bytes.len()
                && (bytes[j].is_ascii_digit()
                    || bytes[j] == b'.'
                    || ((bytes[j] == b'e' || bytes[j] == b'E')
                        && j + 1 < bytes.len()
                        && (bytes[j + 1].is_ascii_digit() || bytes[j + 1] == b'-'))
                    || (bytes[j] == b'-' && (bytes[j - 1] == b'e' || bytes[j - 1] == b'E')))
            {
                j += 1;
            }
            let token = text[i..j].trim_end_matches('.');
            if let Ok(v) = token.parse::<f64>() {
                numbers.push(v);
                words.push('#');
                i += token.len();
                continue;
            }
        }
        words.push(bytes[i] as char);
        i += 1;
    }
    (numbers, words)
}

/// Whether two reports agree: the same words, and numbers equal within a
/// relative `tolerance`; numbers below 1e-9 are round-off (exact results) and
/// only need to stay below it.
pub(super) fn reports_agree(a: &str, b: &str, tolerance: f64) -> Result<(), String> {
    let (na, wa) = numbers_and_words(a);
    let (nb, wb) = numbers_and_words(b);
    if wa != wb {
        let line = wa
            .lines()
            .zip(wb.lines())
            .position(|(x, y)| x != y)
            .unwrap_or(0);
        return Err(format!("the texts differ at line {}", line + 1));
    }
    for (k, (x, y)) in na.iter().zip(&nb).enumerate() {
        let close =
            (x - y).abs() <= tolerance * x.abs().max(y.abs()) || (x.abs() < 1e-9 && y.abs() < 1e-9);
        if !close {
            return Err(format!("number {k} differs: {x} vs {y}"));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_read_out_of_the_text() {
        let (n, w) = numbers_and_words("C = 0.606, error 1.341e-12 % at t = 7.5 ms; fig03 x-1");
        assert_eq!(n, [0.606, 1.341e-12, 7.5, 1.0]);
        assert_eq!(w, "C = #, error # % at t = # ms; fig03 x-#");
        assert!(reports_agree("a 1.0000 b", "a 1.0004 b", 1e-3).is_ok());
        assert!(reports_agree("a 1.0 b", "a 1.1 b", 1e-3).is_err());
        assert!(reports_agree("a 1e-13 b", "a 3e-14 b", 1e-3).is_ok());
        assert!(reports_agree("a 1 b", "a 1 c", 1e-3).is_err());
    }
}
