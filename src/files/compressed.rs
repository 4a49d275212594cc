//! Files kept gzip-compressed (`x.gz` beside where `x` was: `sweep
//! compact`), read as if they were `x`: a reader of `x` that finds only
//! `x.gz` streams it through the decompressor, so a compacted run reads as
//! before. The format is gzip's, so `gunzip -k x.gz` gives `x` back, byte
//! for byte.

use std::io::{BufReader, Read};
use std::path::{Path, PathBuf};

use flate2::read::MultiGzDecoder;
use flate2::write::GzEncoder;
use flate2::Compression;

use super::{open_regular, Confined};
use crate::error::{Error, Result};

/// The compressed file's suffix.
pub const GZ: &str = ".gz";

/// `path` with [`GZ`] appended (`x.history` → `x.history.gz`).
pub fn gz_path(path: &Path) -> PathBuf {
    let mut name = path.as_os_str().to_os_string();
    name.push(GZ);
    PathBuf::from(name)
}

/// Whether `path` is absent (not even a link) and `x.gz` is there.
pub fn only_compressed(path: &Path) -> bool {
    std::fs::symlink_metadata(path).is_err() && std::fs::symlink_metadata(gz_path(path)).is_ok()
}

/// Opens `path` for reading ([`open_regular`]), or when it is absent and
/// its `.gz` is there, that file decompressed (the size limit then bounds
/// the compressed file).
pub fn open_plain_or_gz(path: &Path, limit: u64, what: &str) -> Result<Box<dyn Read>> {
    if only_compressed(path) {
        let file = open_regular(&gz_path(path), limit, what)?;
        return Ok(Box::new(MultiGzDecoder::new(BufReader::new(file))));
    }
    Ok(Box::new(open_regular(path, limit, what)?))
}

/// The text of `path`, or of its `.gz` decompressed when only that is
/// there: at most `limit` bytes of text; `None` when neither can be read.
pub fn read_plain_or_gz(path: &Path, limit: u64) -> Option<String> {
    if !only_compressed(path) {
        return super::read_no_follow(path, limit);
    }
    let reader = open_plain_or_gz(path, limit, "file").ok()?;
    let mut text = String::new();
    reader.take(limit + 1).read_to_string(&mut text).ok()?;
    (text.len() as u64 <= limit).then_some(text)
}

impl Confined {
    /// Writes `rel` gzip-compressed to `to` atomically ([`write_with`]),
    /// then reads `to` back and checks it decompresses to `rel`'s bytes;
    /// returns the compressed size. `rel` is left as it was.
    ///
    /// [`write_with`]: Confined::write_with
    pub fn compress_to(&self, rel: &Path, to: &Path) -> Result<u64> {
        let open = |r: &Path| {
            self.open_read(r)?
                .ok_or_else(|| Error::input(format!("{}: no such file", self.shown(r).display())))
        };
        let mut plain = open(rel)?;
        self.write_with(to, |w| {
            let mut gz = GzEncoder::new(w, Compression::default());
            std::io::copy(&mut plain, &mut gz)?;
            gz.finish()?.flush()
        })?;
        let (a, b) = (open(rel)?, open(to)?);
        let same = same_bytes(BufReader::new(a), MultiGzDecoder::new(BufReader::new(b)));
        let size = self.metadata(to).map_or(0, |m| m.len());
        match same {
            Ok(true) => Ok(size),
            Ok(false) | Err(_) => {
                let _ = self.remove(to);
                Err(Error::failure(format!(
                    "{}: does not read back as {}; removed, {} kept",
                    self.shown(to).display(),
                    self.shown(rel).display(),
                    self.shown(rel).display()
                )))
            }
        }
    }

    /// Whether the compressed `gz` decompresses to the bytes of `rel`.
    pub fn gz_holds(&self, rel: &Path, gz: &Path) -> bool {
        match (self.open_read(rel), self.open_read(gz)) {
            (Ok(Some(a)), Ok(Some(b))) => {
                same_bytes(BufReader::new(a), MultiGzDecoder::new(BufReader::new(b)))
                    .unwrap_or(false)
            }
            _ => false,
        }
    }
}

/// Whether two streams hold the same bytes (read in blocks).
fn same_bytes(mut a: impl Read, mut b: impl Read) -> std::io::Result<bool> {
    let (mut x, mut y) = (vec![0u8; 1 << 16], vec![0u8; 1 << 16]);
    loop {
        let n = read_full(&mut a, &mut x)?;
        let m = read_full(&mut b, &mut y)?;
        if n != m || x[..n] != y[..m] {
            return Ok(false);
        }
        if n == 0 {
            return Ok(true);
        }
    }
}

/// Reads until `buf` is full or the stream ends; the bytes read.
fn read_full(r: &mut impl Read, buf: &mut [u8]) -> std::io::Result<usize> {
    let mut n = 0;
    while n < buf.len() {
        match r.read(&mut buf[n..]) {
            Ok(0) => break,
            Ok(k) => n += k,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(n)
}
