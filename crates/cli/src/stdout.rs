//! Standard output that a closed pipe ends quietly.
//!
//! Rust's `println!` panics when standard output is a pipe whose reader
//! has gone (`scanlux diff a.png b.png | head -1`), which this tool would
//! report as an internal failure (exit 4). Reports are written through
//! [`line()`] instead, and a closed pipe ([`is_closed_pipe`]) ends the
//! command with success and no message, as a pipeline expects.

use std::io::Write;

/// Writes `args` and a newline to standard output, flushed (long commands
/// such as `bench` print rows as they are measured).
pub(crate) fn line(args: std::fmt::Arguments<'_>) -> std::io::Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_fmt(args)?;
    out.write_all(b"\n")?;
    out.flush()
}

/// Whether `e` is standard output closed by its reader (the only pipe
/// scanlux writes to: image and tile outputs are staged as files).
pub(crate) fn is_closed_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}
