//! Tables as plain CSV: the header on line 1, one line per row, no comments.
//!
//! Numbers: integers as they are; reals per column either as the shortest decimal that reads
//! back as the same `f64` (times: exact at any time step) or rounded to a fixed number of
//! decimals, all printed (positions: 6 decimals, 1 µm). Zero never prints as `-0`. An
//! undefined value is an empty cell, which pandas reads as NaN. Text is quoted only when it
//! holds a comma, a quote or a line break.

use super::{Digits, Kind, Table, Values};
use std::io::{self, Write};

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

/// Appends every row of `table` to `out`.
pub fn rows(table: &Table, out: &mut Vec<u8>) {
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
    let mut itoa = itoa::Buffer::new();
    for row in 0..table.rows() {
        for (i, &(kind, values, scale)) in columns.iter().enumerate() {
            if i > 0 {
                out.push(b',');
            }
            match values {
                Values::Int(v) => out.extend_from_slice(itoa.format(v[row]).as_bytes()),
                Values::Text(v) => {
                    if let Some(s) = &v[row] {
                        push_text(out, s);
                    }
                }
                Values::Category { codes, levels } => {
                    out.extend_from_slice(levels[usize::from(codes[row])].as_bytes());
                }
                Values::Bool(v) => out.push(if v[row] { b'1' } else { b'0' }),
                Values::Float(v) => match v[row].filter(|x| x.is_finite()) {
                    None => {}
                    Some(x) => match kind {
                        Kind::Float(Digits::Fixed(n)) => push_fixed(out, x, n, scale, &mut itoa),
                        _ => push_shortest(out, x, &mut ryu),
                    },
                },
            }
        }
        out.push(b'\n');
    }
}

/// The shortest round-trip decimal of a finite `x`, `0` for ±0, an integer without `.0` (as
/// Rust's `Display` prints it: `1`, `2.5`).
fn push_shortest(out: &mut Vec<u8>, x: f64, ryu: &mut ryu::Buffer) {
    if x == 0.0 {
        out.push(b'0');
    } else {
        let text = ryu.format_finite(x);
        out.extend_from_slice(text.strip_suffix(".0").unwrap_or(text).as_bytes());
    }
}

/// A finite `x` rounded to `decimals` decimals (`scale` = 10^decimals), all printed; a value
/// that rounds to zero prints without a sign.
fn push_fixed(out: &mut Vec<u8>, x: f64, decimals: u8, scale: u64, itoa: &mut itoa::Buffer) {
    let scaled = (x * scale as f64).round();
    // Below 2^53 the scaled value is an exact integer; beyond, fall back to the formatter.
    if scaled.abs() >= 9.0e15 {
        let _ = write!(out, "{x:.prec$}", prec = usize::from(decimals));
        return;
    }
    let n = scaled as i64;
    if n < 0 {
        out.push(b'-');
    }
    let n = n.unsigned_abs();
    out.extend_from_slice(itoa.format(n / scale).as_bytes());
    if decimals > 0 {
        out.push(b'.');
        let frac = itoa.format(n % scale);
        out.extend(std::iter::repeat_n(
            b'0',
            usize::from(decimals) - frac.len(),
        ));
        out.extend_from_slice(frac.as_bytes());
    }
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
        rows(table, &mut out);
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

    #[test]
    fn text_ids_and_undefined_values() {
        let table = Table::new(&SCHEMA)
            .with("id", Values::ids(["a", "07"].into_iter()))
            .with("t", Values::Float(vec![None, Some(f64::NAN)]));
        assert_eq!(text(&table), "id,t\na,\n07,\n");
    }
}
