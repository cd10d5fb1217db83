//! A sweep's rows as CSV or JSON (or raw doubles for a caller in the same process), written block by block as the sweep produces them, each block
//! formatted on all cores (numbers by `ryu`: the shortest text that reads back to the same
//! double, several times faster than `format!`, which was most of a sweep's time).

use crate::series_range::{RangeExcess, SERIES_RANGE_TOLERANCE};
use rayon::prelude::*;
use std::io::{self, Write};

/// Rows as text, `values` reading each row's numbers, `sep` between values, `open`/`close`
/// around each row, one row per line.
fn format_values<R: Sync, V: AsRef<[f64]>>(
    rows: &[R],
    values: impl Fn(&R) -> V + Sync,
    open: &[u8],
    sep: &[u8],
    close: &[u8],
) -> Vec<u8> {
    let chunks: Vec<Vec<u8>> = rows
        .par_chunks(4096)
        .map(|chunk| {
            let mut buf = Vec::with_capacity(chunk.len() * 160);
            let mut number = ryu::Buffer::new();
            for r in chunk {
                buf.extend_from_slice(open);
                for (i, x) in values(r).as_ref().iter().enumerate() {
                    if i > 0 {
                        buf.extend_from_slice(sep);
                    }
                    // -0 as 0; values are finite (the solutions and the simulator refuse the rest).
                    let text = if *x == 0.0 { "0" } else { number.format(*x) };
                    buf.extend_from_slice(text.as_bytes());
                }
                buf.extend_from_slice(close);
            }
            buf
        })
        .collect();
    chunks.concat()
}

/// Writes a sweep's rows (columns named by the caller) as they come: a header, then blocks in
/// order.
pub trait TableWriter {
    /// The next rows, in grid order.
    fn rows(&mut self, rows: &[Vec<f64>]) -> io::Result<()>;
    /// After the last block.
    fn finish(&mut self) -> io::Result<()>;
    /// Before [`TableWriter::finish`], where a truncated series was out of its range (the
    /// worst place): JSON records it, CSV has no place for it (the CLI says it on stderr).
    fn out_of_range(&mut self, _excess: &RangeExcess) -> io::Result<()> {
        Ok(())
    }
}

/// A sweep as CSV: a header line of the given columns, one line per row.
pub struct TableCsv<W: Write> {
    out: W,
}

impl<W: Write> TableCsv<W> {
    /// Writes the header.
    pub fn new(mut out: W, columns: &[String]) -> io::Result<Self> {
        writeln!(out, "{}", columns.join(","))?;
        Ok(Self { out })
    }

    /// Rows only, no header: a shard after the first, so that the shards concatenated are the
    /// whole table.
    pub fn continuing(out: W) -> Self {
        Self { out }
    }
}

impl<W: Write> TableWriter for TableCsv<W> {
    fn rows(&mut self, rows: &[Vec<f64>]) -> io::Result<()> {
        self.out.write_all(&format_values(rows, Vec::clone, b"", b",", b"\n"))
    }
    fn finish(&mut self) -> io::Result<()> {
        self.out.flush()
    }
}

/// A sweep as numbers: each row's values as native-endian `f64` bytes, row after row, no
/// header (the caller knows the columns): for a caller in the same process that wants arrays,
/// not text (the Python package). −0 is written as 0, as CSV and JSON write it.
pub struct TableBinary<W: Write> {
    out: W,
}

impl<W: Write> TableBinary<W> {
    /// Rows to come into `out`.
    pub fn new(out: W) -> Self {
        Self { out }
    }
}

impl<W: Write> TableWriter for TableBinary<W> {
    fn rows(&mut self, rows: &[Vec<f64>]) -> io::Result<()> {
        let mut buf = Vec::with_capacity(rows.iter().map(Vec::len).sum::<usize>() * 8);
        for x in rows.iter().flatten() {
            buf.extend_from_slice(&(if *x == 0.0 { 0.0f64 } else { *x }).to_ne_bytes());
        }
        self.out.write_all(&buf)
    }
    fn finish(&mut self) -> io::Result<()> {
        self.out.flush()
    }
}

/// A sweep as JSON: `{"source": ..., "columns": [...], "rows": [[...], ...]}`, and where a
/// truncated series was out of its range, `"series_out_of_range": {"order", "tolerance",
/// "at": {column: value, ...}, "quantity", "last_term_fraction"}` after the rows.
pub struct TableJson<W: Write> {
    out: W,
    first: bool,
    columns: Vec<String>,
    excess: Option<String>,
}

impl<W: Write> TableJson<W> {
    /// Writes the opening; `source` describes what was evaluated.
    pub fn new(mut out: W, source: &str, columns: &[String]) -> io::Result<Self> {
        json_open(&mut out, source, columns.iter().map(String::as_str))?;
        Ok(Self { out, first: true, columns: columns.to_vec(), excess: None })
    }
}

impl<W: Write> TableWriter for TableJson<W> {
    fn rows(&mut self, rows: &[Vec<f64>]) -> io::Result<()> {
        json_rows(&mut self.out, &mut self.first, rows, Vec::clone)
    }
    fn finish(&mut self) -> io::Result<()> {
        match self.excess.take() {
            Some(field) => {
                write!(self.out, "\n], \"series_out_of_range\": {field}}}\n")?;
                self.out.flush()
            }
            None => json_close(&mut self.out),
        }
    }
    fn out_of_range(&mut self, excess: &RangeExcess) -> io::Result<()> {
        let name = |i: usize| self.columns.get(i).map_or_else(|| format!("column {i}"), |c| c.replace('"', "'"));
        let number = |x: f64| ryu::Buffer::new().format(x).to_string();
        let mut at: Vec<String> =
            excess.point.iter().enumerate().map(|(i, v)| format!("\"{}\": {}", name(i), number(*v))).collect();
        at.push(format!("\"eps\": {}", number(excess.eps)));
        at.push(format!("\"t\": {}", number(excess.t)));
        self.excess = Some(format!(
            "{{\"order\": {}, \"tolerance\": {}, \"at\": {{{}}}, \"quantity\": \"{}\", \"last_term_fraction\": {}}}",
            excess.order,
            number(SERIES_RANGE_TOLERANCE),
            at.join(", "),
            name(excess.point.len() + 2 + excess.quantity),
            number(excess.fraction)
        ));
        Ok(())
    }
}

/// The JSON document's opening: its source and column names (quotes in them made single).
fn json_open<'c>(out: &mut impl Write, source: &str, columns: impl Iterator<Item = &'c str>) -> io::Result<()> {
    let quoted: Vec<String> = columns.map(|c| format!("\"{}\"", c.replace('"', "'"))).collect();
    let source = source.replace('\\', "/").replace('"', "'");
    write!(out, "{{\"source\": \"{source}\", \"columns\": [{}], \"rows\": [", quoted.join(", "))
}

/// One block of JSON rows: every row opens with ",\n  [" but the document's first, which opens
/// with "\n  [".
fn json_rows<R: Sync, V: AsRef<[f64]>>(
    out: &mut impl Write,
    first: &mut bool,
    rows: &[R],
    values: impl Fn(&R) -> V + Sync,
) -> io::Result<()> {
    if rows.is_empty() {
        return Ok(());
    }
    let block = format_values(rows, values, b",\n  [", b", ", b"]");
    let skip = if *first { 1 } else { 0 };
    *first = false;
    out.write_all(&block[skip..])
}

/// The JSON document's end.
fn json_close(out: &mut impl Write) -> io::Result<()> {
    out.write_all(b"\n]}\n")?;
    out.flush()
}
