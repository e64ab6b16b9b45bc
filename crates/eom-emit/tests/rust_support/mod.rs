//! Helpers of the generated-Rust tests: a small deterministic random
//! source, and the floating-point operation counter that reads generated
//! code.

/// xorshift64*: deterministic, no dependency.
pub struct Random(u64);

impl Random {
    pub fn new(seed: u64) -> Random {
        Random(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1)
    }

    fn next(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    /// Uniform in [lo, hi).
    pub fn between(&mut self, lo: f64, hi: f64) -> f64 {
        let unit = (self.next() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * unit
    }

    pub fn coin(&mut self) -> bool {
        self.next() & 1 == 1
    }
}

/// The text with string literals and `//` comments blanked out.
fn code_only(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for line in text.lines() {
        let mut in_string = false;
        let mut escaped = false;
        let mut chars = line.chars().peekable();
        while let Some(c) = chars.next() {
            if in_string {
                if escaped {
                    escaped = false;
                } else if c == '\\' {
                    escaped = true;
                } else if c == '"' {
                    in_string = false;
                }
                out.push(' ');
                continue;
            }
            if c == '/' && chars.peek() == Some(&'/') {
                break;
            }
            if c == '"' {
                in_string = true;
                out.push(' ');
                continue;
            }
            out.push(c);
        }
        out.push('\n');
    }
    out
}

/// The body (between its braces) of `pub fn name`.
fn body<'a>(code: &'a str, name: &str) -> Option<&'a str> {
    let start = code.find(&format!("pub fn {name}("))?;
    let rest = &code[start..];
    let open = rest.find('{')?;
    let mut depth = 0;
    for (i, c) in rest[open..].char_indices() {
        match c {
            '{' => depth += 1,
            '}' => {
                depth -= 1;
                if depth == 0 {
                    return Some(&rest[open + 1..open + i]);
                }
            }
            _ => {}
        }
    }
    None
}

/// The names of the module's functions.
fn functions(code: &str) -> Vec<String> {
    code.match_indices("pub fn ")
        .map(|(i, _)| {
            code[i + 7..]
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect()
        })
        .collect()
}

/// The floating-point operations of one call of `name`: `+ - * /` (binary
/// or unary) and square, cube and other roots in its body, plus those of
/// every module function it calls, per call. `sin_cos`, `abs` and
/// comparisons are not counted; neither are `Params` (computed once).
pub fn count_flops(text: &str, name: &str) -> usize {
    let code = code_only(text);
    let functions = functions(&code);
    count_in(&code, name, &functions, 0)
}

fn count_in(code: &str, name: &str, functions: &[String], depth: usize) -> usize {
    assert!(depth < 16, "recursion in the generated code");
    let body = body(code, name).unwrap_or_else(|| panic!("no function `{name}`"));
    let bytes = body.as_bytes();
    let mut count = 0;
    for (i, &b) in bytes.iter().enumerate() {
        let previous = |k: usize| i.checked_sub(k).map(|j| bytes[j]);
        match b {
            b'+' | b'*' | b'/' => count += 1,
            b'-' => {
                let arrow = bytes.get(i + 1) == Some(&b'>');
                let exponent = previous(1) == Some(b'e')
                    && previous(2).is_some_and(|c| c.is_ascii_digit() || c == b'.');
                if !arrow && !exponent {
                    count += 1;
                }
            }
            _ => {}
        }
    }
    for root in [
        ".sqrt(",
        ".cbrt(",
        ".powf(",
        "libm::sqrt(",
        "libm::cbrt(",
        "libm::pow(",
    ] {
        count += body.matches(root).count();
    }
    for f in functions {
        let calls = body
            .match_indices(&format!("{f}("))
            .filter(|(i, _)| {
                *i == 0
                    || !body.as_bytes()[i - 1].is_ascii_alphanumeric()
                        && body.as_bytes()[i - 1] != b'_'
                        && body.as_bytes()[i - 1] != b'.'
            })
            .count();
        for _ in 0..calls {
            count += count_in(code, f, functions, depth + 1);
        }
    }
    count
}

#[test]
fn the_counter_counts_operators_and_calls() {
    let text = "pub fn f(x: f64) -> f64 {\n    // a - b * c\n    let y = x * 2.0 + 1e-3;\n    g(y) - \"a*b\".len() as f64\n}\npub fn g(x: f64) -> f64 {\n    x.sqrt() / 2.0\n}\n";
    assert_eq!(count_flops(text, "g"), 2);
    assert_eq!(count_flops(text, "f"), 3 + 2);
}
