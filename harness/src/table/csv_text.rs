//! Tables as plain CSV: the header on line 1, one line per row, no comments.
//!
//! Numbers: integers as they are; reals per column either as the shortest decimal that reads
//! back as the same `f64` (times: exact at any time step) or rounded to a fixed number of
//! decimals, all printed (positions: 6 decimals, 1 µm). Zero never prints as `-0`. An
//! undefined value is an empty cell, which pandas reads as NaN. Text is quoted only when it
//! holds a comma, a quote or a line break.
//!
//! Tracks are most of what the commands write, so the number formatting is written for speed:
//! fixed decimals and short exact decimals are printed from integers, and only the rest goes
//! to `ryu`.

use super::{Digits, Kind, Table, Values};
use std::io::{self, Write};
use std::ops::Range;

/// Writes the header line of `table`'s columns.
pub fn header(table: &Table, w: &mut dyn Write) -> io::Result<()> {
    let mut line = Vec::new();
    for (i, (column, _)) in table.columns().iter().enumerate() {
        if i > 0 {
            line.push(b',');
        }
        push_text(&mut line, column.name);
    }
    line.push(b'\n');
    w.write_all(&line)
}

/// Appends rows `rows` of `table` to `out`.
pub fn rows(table: &Table, rows: Range<usize>, out: &mut Vec<u8>) {
    let columns: Vec<(Kind, &Values, u64)> = table
        .columns()
        .iter()
        .map(|(c, v)| {
            let scale = match c.kind {
                Kind::Float(Digits::Fixed(n)) => 10u64.pow(u32::from(n)),
                _ => 1,
            };
            (c.kind, v, scale)
        })
        .collect();
    let mut ryu = ryu::Buffer::new();
    for row in rows {
        for (i, &(kind, values, scale)) in columns.iter().enumerate() {
            if i > 0 {
                out.push(b',');
            }
            match values {
                Values::Int(v) => {
                    let n = v[row];
                    push_decimal(out, n < 0, n.unsigned_abs(), 0);
                }
                Values::Text(v) => {
                    if let Some(s) = &v[row] {
                        push_text(out, s);
                    }
                }
                Values::Category { codes, levels } => {
                    out.extend_from_slice(levels[usize::from(codes[row])].as_bytes());
                }
                Values::Bool(v) => out.push(if v[row] { b'1' } else { b'0' }),
                Values::Float(v) => {
                    let x = v[row];
                    if x.is_finite() {
                        match kind {
                            Kind::Float(Digits::Fixed(n)) => push_fixed(out, x, n, scale),
                            _ => push_shortest(out, x, &mut ryu),
                        }
                    }
                }
            }
        }
        out.push(b'\n');
    }
}

/// The shortest round-trip decimal of a finite `x`, `0` for ±0, an integer without `.0`: the
/// text `ryu` prints (`1`, `2.5`, `0.0001`, `1e-7`), without its `.0`.
fn push_shortest(out: &mut Vec<u8>, x: f64, ryu: &mut ryu::Buffer) {
    if x == 0.0 {
        out.push(b'0');
    } else if let Some((n, decimals)) = short_exact_decimal(x.abs()) {
        push_decimal(out, x < 0.0, n, decimals);
    } else {
        let text = ryu.format_finite(x);
        out.extend_from_slice(text.strip_suffix(".0").unwrap_or(text).as_bytes());
    }
}

/// Most decimals [`short_exact_decimal`] tries before leaving a value to `ryu`.
const SHORT_DECIMALS: u32 = 9;

/// For `a` in [1e-4, 1e15), the fewest decimals `d` ≤ [`SHORT_DECIMALS`] and the integer `n`
/// such that the decimal n·10⁻ᵈ reads back as `a`, if there are any: the same digits `ryu`
/// picks, found with cheap arithmetic.
///
/// Why it is exact: for n < 2⁵³ and d ≤ 22 both n and 10ᵈ are exact `f64`s, so `n as f64 /
/// 10ᵈ` is the correctly rounded value of the decimal, which is what parsing it gives (the
/// fast path of Clinger's algorithm). Below 2⁵⁰ at most one integer lies within half an ulp of
/// `a`·10ᵈ, so a digit string of that length, if it exists, is unique: it is the one `ryu`
/// prints, and `round(a·10ᵈ)` finds it (a wrongly rounded product is then more than a quarter
/// from every integer, so it fails the check and never gives other digits).
fn short_exact_decimal(a: f64) -> Option<(u64, u32)> {
    if !(1e-4..1e15).contains(&a) {
        return None;
    }
    let mut scale = 1.0;
    for decimals in 0..=SHORT_DECIMALS {
        let scaled = a * scale;
        if scaled >= (1u64 << 50) as f64 {
            return None;
        }
        let n = round_half_away(scaled) as u64;
        if n as f64 / scale == a {
            // A trailing zero would mean fewer decimals read back too; leave it to ryu.
            return (decimals == 0 || !n.is_multiple_of(10)).then_some((n, decimals));
        }
        scale *= 10.0;
    }
    None
}

/// `x` rounded half away from zero, as [`f64::round`], for |x| < 2⁵³, without a libm call:
/// `x - trunc(x)` is exact, so the comparison with ½ is too.
fn round_half_away(x: f64) -> i64 {
    let whole = x as i64;
    let rest = x - whole as f64;
    if rest >= 0.5 {
        whole + 1
    } else if rest <= -0.5 {
        whole - 1
    } else {
        whole
    }
}

/// A finite `x` rounded to `decimals` decimals (`scale` = 10^decimals), all printed; a value
/// that rounds to zero prints without a sign.
fn push_fixed(out: &mut Vec<u8>, x: f64, decimals: u8, scale: u64) {
    let scaled = x * scale as f64;
    // Below 2^53 the scaled value rounds to an exact integer; beyond, fall back to the formatter.
    if scaled.abs() >= 9.0e15 {
        let _ = write!(out, "{x:.prec$}", prec = usize::from(decimals));
        return;
    }
    let n = round_half_away(scaled);
    push_decimal(out, n < 0, n.unsigned_abs(), u32::from(decimals));
}

/// The decimal n·10⁻ᵈ with all `decimals` digits after the point (none and no point for 0),
/// and a minus sign if `negative` and n ≠ 0.
fn push_decimal(out: &mut Vec<u8>, negative: bool, mut n: u64, decimals: u32) {
    /// "00", "01", … "99": two digits a division.
    const PAIRS: &[u8; 200] = b"0001020304050607080910111213141516171819\
                                2021222324252627282930313233343536373839\
                                4041424344454647484950515253545556575859\
                                6061626364656667686970717273747576777879\
                                8081828384858687888990919293949596979899";
    // 20 digits of a u64, leading zeros up to 19 decimals (a scale 10^decimals fits a u64), a
    // point and a sign; written from the end.
    let mut text = [0u8; 42];
    let mut start = text.len();
    let sign = negative && n != 0;
    let pair = |text: &mut [u8; 42], start: &mut usize, n: &mut u64| {
        let r = (*n % 100) as usize * 2;
        *n /= 100;
        *start -= 2;
        text[*start..*start + 2].copy_from_slice(&PAIRS[r..r + 2]);
    };
    for _ in 0..decimals / 2 {
        pair(&mut text, &mut start, &mut n);
    }
    if decimals % 2 == 1 {
        start -= 1;
        text[start] = b'0' + (n % 10) as u8;
        n /= 10;
    }
    if decimals > 0 {
        start -= 1;
        text[start] = b'.';
    }
    while n >= 100 {
        pair(&mut text, &mut start, &mut n);
    }
    if n >= 10 {
        pair(&mut text, &mut start, &mut n);
    } else {
        start -= 1;
        text[start] = b'0' + n as u8;
    }
    if sign {
        start -= 1;
        text[start] = b'-';
    }
    out.extend_from_slice(&text[start..]);
}

/// A text cell, quoted when it needs to be.
fn push_text(out: &mut Vec<u8>, s: &str) {
    if s.contains([',', '"', '\n', '\r']) || s.starts_with(' ') || s.ends_with(' ') {
        out.push(b'"');
        out.extend_from_slice(s.replace('"', "\"\"").as_bytes());
        out.push(b'"');
    } else {
        out.extend_from_slice(s.as_bytes());
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::{Column, Schema};

    static SCHEMA: Schema = Schema {
        name: "demo",
        doc: "a demonstration",
        columns: &[
            Column {
                name: "id",
                kind: Kind::Id,
                unit: "",
                doc: "identifier",
            },
            Column {
                name: "t",
                kind: Kind::Float(Digits::Shortest),
                unit: "s",
                doc: "time",
            },
            Column {
                name: "x",
                kind: Kind::Float(Digits::Fixed(6)),
                unit: "m",
                doc: "position",
            },
            Column {
                name: "note",
                kind: Kind::Text,
                unit: "",
                doc: "free text",
            },
            Column {
                name: "on",
                kind: Kind::Bool,
                unit: "",
                doc: "a flag",
            },
        ],
    };

    fn text(table: &Table) -> String {
        let mut out = Vec::new();
        header(table, &mut out).unwrap();
        rows(table, 0..table.rows(), &mut out);
        String::from_utf8(out).unwrap()
    }

    #[test]
    fn prints_exact_times_micrometres_and_no_negative_zero() {
        let dt = 1.0 / 75.0;
        let t: Vec<f64> = [0.0, 1.0, 7.0, -0.0].iter().map(|k| k * dt).collect();
        let table = Table::new(&SCHEMA)
            .with("id", Values::ids(["3", "3", "10", "10"].into_iter()))
            .with("t", Values::floats(t.clone()))
            .with(
                "x",
                Values::floats([-0.0000004, 2.0, -1.2345676, 1234.5678914]),
            )
            .with(
                "note",
                Values::Text(vec![None, Some("a, \"b\"".into()), Some("c".into()), None]),
            )
            .with("on", Values::Bool(vec![true, false, true, false]));
        let out = text(&table);
        let lines: Vec<&str> = out.lines().collect();
        assert_eq!(lines[0], "id,t,x,note,on");
        // -4e-7 m rounds to zero and prints unsigned; the times read back exactly.
        assert_eq!(lines[1], "3,0,0.000000,,1");
        assert_eq!(
            lines[2],
            "3,0.013333333333333334,2.000000,\"a, \"\"b\"\"\",0"
        );
        assert_eq!(lines[3], "10,0.09333333333333334,-1.234568,c,1");
        assert_eq!(lines[4], "10,0,1234.567891,,0");
        for (line, t) in lines[1..].iter().zip(&t) {
            let cell: f64 = line.split(',').nth(1).unwrap().parse().unwrap();
            assert_eq!(cell.to_bits(), (t + 0.0).to_bits());
        }
    }

    /// What the shortest-decimal cells printed before the fast path: `ryu`, without `.0`.
    fn ryu_text(x: f64) -> String {
        if x == 0.0 {
            return "0".into();
        }
        let mut b = ryu::Buffer::new();
        let text = b.format_finite(x);
        text.strip_suffix(".0").unwrap_or(text).to_string()
    }

    fn shortest(x: f64) -> String {
        let mut out = Vec::new();
        push_shortest(&mut out, x, &mut ryu::Buffer::new());
        String::from_utf8(out).unwrap()
    }

    #[test]
    fn shortest_decimals_are_ryus_digits() {
        use rand::{Rng, SeedableRng};
        // Times at the step sizes a scenario allows, decimals near the fast path's edges, and
        // random doubles of every magnitude: the text must be ryu's, byte for byte.
        let mut values = Vec::new();
        for dt in [0.01, 1.0 / 75.0, 0.001, 0.02, 0.005, 1.0 / 3.0, 0.1] {
            values.extend((0..20_000).map(|k| f64::from(k) * dt));
        }
        values.extend([
            1e-4,
            0.99999e-4,
            1e15,
            0.99999999e15,
            1.5,
            2.5,
            123.456,
            0.1 + 0.2,
            1e-5,
            5e-324,
            f64::MAX,
            9_007_199_254_740_993.0,
            1_125_899_906_842_624.5,
            0.000_123_456_789,
        ]);
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(7);
        for _ in 0..200_000 {
            let exponent = rng.random_range(-8..17);
            let digits = rng.random_range(1..12);
            let mantissa = rng.random_range(0..10u64.pow(digits)) as f64;
            values.push(mantissa * 10f64.powi(exponent - digits as i32));
            values.push(f64::from_bits(rng.random::<u64>()));
        }
        for x in values.into_iter().filter(|x| x.is_finite()) {
            for x in [x, -x] {
                assert_eq!(shortest(x), ryu_text(x), "{x:e}");
            }
        }
    }

    #[test]
    fn rounding_is_half_away_from_zero_like_f64_round() {
        use rand::{Rng, SeedableRng};
        let mut xs = vec![
            0.5,
            1.5,
            2.5,
            0.499_999_999_999_999_94,
            4_503_599_627_370_495.5,
            9e15,
            0.0,
            1e-300,
        ];
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(8);
        xs.extend((0..100_000).map(|_| rng.random_range(-1e7..1e7)));
        xs.extend((0..100_000).map(|_| f64::from(rng.random_range(-100_000..100_000)) + 0.5));
        for x in xs {
            for x in [x, -x] {
                assert_eq!(round_half_away(x), x.round() as i64, "{x:e}");
            }
        }
    }

    #[test]
    fn fixed_decimals_match_std_formatting_of_the_rounded_integer() {
        use rand::{Rng, SeedableRng};
        // The reference: f64::round of the scaled value, split and printed with std's `{}`.
        let reference = |x: f64, decimals: u8| {
            let scale = 10u64.pow(u32::from(decimals));
            let n = (x * scale as f64).round() as i64;
            let sign = if n < 0 { "-" } else { "" };
            let (whole, frac) = (n.unsigned_abs() / scale, n.unsigned_abs() % scale);
            if decimals == 0 {
                format!("{sign}{whole}")
            } else {
                format!(
                    "{sign}{whole}.{frac:0width$}",
                    width = usize::from(decimals)
                )
            }
        };
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(9);
        for _ in 0..100_000 {
            let decimals = rng.random_range(0..10u8);
            let x = rng.random_range(-1e4..1e4) * 10f64.powi(rng.random_range(-6..3));
            let scale = 10u64.pow(u32::from(decimals));
            let mut out = Vec::new();
            push_fixed(&mut out, x, decimals, scale);
            assert_eq!(
                String::from_utf8(out).unwrap(),
                reference(x, decimals),
                "{x:e}"
            );
        }
        let mut out = Vec::new();
        push_decimal(&mut out, false, u64::MAX, 19);
        assert_eq!(out, b"1.8446744073709551615");
        out.clear();
        push_decimal(&mut out, true, 7, 3);
        assert_eq!(out, b"-0.007");
    }

    #[test]
    fn text_ids_and_undefined_values() {
        let table = Table::new(&SCHEMA)
            .with("id", Values::ids(["a", "07"].into_iter()))
            .with("t", Values::optional_floats([None, Some(f64::NAN)]));
        assert_eq!(text(&table), "id,t\na,\n07,\n");
    }
}
