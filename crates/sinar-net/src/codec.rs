//! Framing: how messages are cut out of a byte stream, and the compact binary encoding.
//!
//! Two framings exist (see `docs/protocol.md`):
//! - **JSON** (always available): one JSON object per line, UTF-8, terminated by `\n`
//!   (a `\r` before it is tolerated, for hand-typed sessions).
//! - **binary** (negotiated in the handshake): each message is a little-endian `u32` payload
//!   length followed by the payload; the payload's first byte says what it holds
//!   ([`TAG_JSON`], [`TAG_FRAME`], [`TAG_COMMAND`]).
//!
//! The reader bounds every message by a size limit so that a hostile or broken peer cannot make
//! us allocate without end, keeps partial input across read timeouts (so a timeout never loses
//! or corrupts bytes), and never panics on any input.

use sensorimotor::{Command, Contact, ContactKind, SensorFrame};
use serde::{Deserialize, Serialize};
use std::io::{self, Read};

/// How messages are framed after the handshake. The handshake itself is always JSON lines.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Encoding {
    /// Newline-delimited JSON: speakable by a few lines of any language's standard library.
    #[default]
    Json,
    /// Length-prefixed little-endian frames: no number formatting or parsing on the hot path.
    Binary,
}

impl std::fmt::Display for Encoding {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Encoding::Json => "json",
            Encoding::Binary => "binary",
        })
    }
}

impl std::str::FromStr for Encoding {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "json" => Ok(Encoding::Json),
            "binary" => Ok(Encoding::Binary),
            other => Err(format!(
                "unknown encoding `{other}` (expected json or binary)"
            )),
        }
    }
}

/// Binary payload tag: the rest is a JSON message (control messages keep their JSON form).
pub const TAG_JSON: u8 = 0;
/// Binary payload tag: a sensor frame (server to client).
pub const TAG_FRAME: u8 = 1;
/// Binary payload tag: a command (client to server).
pub const TAG_COMMAND: u8 = 2;

/// Default bound on one message: 1 MiB, far above a 67-ray frame (about 3 KiB as JSON).
pub const DEFAULT_MAX_FRAME: usize = 1 << 20;

/// Why no message could be read.
#[derive(Debug, thiserror::Error)]
pub enum CodecError {
    /// The peer closed the connection between two messages.
    #[error("the peer closed it")]
    Closed,
    /// The peer closed the connection in the middle of a message.
    #[error("connection closed in the middle of a message ({0} bytes received)")]
    Truncated(usize),
    /// The read timeout expired; input received so far is kept for the next call.
    #[error("timed out")]
    Timeout,
    /// A message longer than the limit. The reader skips it; the stream stays usable.
    #[error("message of {size} bytes or more exceeds the limit of {limit} bytes")]
    TooLarge {
        /// The message's size in bytes: the declared length, or a lower bound (the bytes
        /// received of a line not yet ended).
        size: usize,
        /// The limit, bytes.
        limit: usize,
    },
    /// Reading from the connection failed.
    #[error(transparent)]
    Io(#[from] io::Error),
}

impl CodecError {}

/// Cuts messages out of a byte stream, within a size limit.
#[derive(Debug)]
pub struct FrameReader<R> {
    inner: R,
    buf: Vec<u8>,
    /// Start of the unconsumed input in `buf`.
    pos: usize,
    /// Where the search for a newline resumes (everything before it was searched).
    scanned: usize,
    limit: usize,
    /// Bytes of an oversized message still to be thrown away: `Some(None)` for a JSON line (up
    /// to its newline), `Some(Some(n))` for `n` bytes of a binary payload.
    skipping: Option<Option<usize>>,
}

impl<R: Read> FrameReader<R> {
    /// A reader whose messages may be at most `limit` bytes (excluding the newline or prefix).
    pub fn new(inner: R, limit: usize) -> Self {
        Self {
            inner,
            buf: Vec::with_capacity(8192),
            pos: 0,
            scanned: 0,
            limit: limit.max(1),
            skipping: None,
        }
    }

    /// The underlying stream (to set its timeouts).
    pub fn get_ref(&self) -> &R {
        &self.inner
    }

    /// The underlying stream, mutably (to change its deadline).
    pub fn get_mut(&mut self) -> &mut R {
        &mut self.inner
    }

    /// The size limit.
    pub fn limit(&self) -> usize {
        self.limit
    }

    /// Bytes received and not yet returned as a message.
    pub fn buffered(&self) -> usize {
        self.buf.len() - self.pos
    }

    /// Reads more input into the buffer; `Ok(false)` at end of stream.
    fn fill(&mut self) -> Result<bool, CodecError> {
        // Reclaim consumed space first, so the buffer never grows past limit + one read.
        if self.pos > 0 {
            self.buf.drain(..self.pos);
            self.scanned -= self.pos;
            self.pos = 0;
        }
        let len = self.buf.len();
        self.buf.resize(len + 8192, 0);
        loop {
            match self.inner.read(&mut self.buf[len..]) {
                Ok(n) => {
                    self.buf.truncate(len + n);
                    return Ok(n > 0);
                }
                Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
                Err(e) => {
                    self.buf.truncate(len);
                    return Err(
                        if matches!(
                            e.kind(),
                            io::ErrorKind::WouldBlock | io::ErrorKind::TimedOut
                        ) {
                            CodecError::Timeout
                        } else {
                            CodecError::Io(e)
                        },
                    );
                }
            }
        }
    }

    fn eof_error(&self) -> CodecError {
        match self.buffered() {
            0 if self.skipping.is_none() => CodecError::Closed,
            n => CodecError::Truncated(n),
        }
    }

    /// The next JSON line, without its terminator. An oversized line is reported once, as soon
    /// as it exceeds the limit, and the rest of it is skipped on the following calls.
    pub fn read_line(&mut self) -> Result<&[u8], CodecError> {
        loop {
            if let Some(at) = self.buf[self.scanned..].iter().position(|&b| b == b'\n') {
                let end = self.scanned + at;
                let start = self.pos;
                self.pos = end + 1;
                self.scanned = self.pos;
                if self.skipping.take().is_some() {
                    continue;
                }
                if end - start > self.limit {
                    // The whole line arrived in one read: too long all the same.
                    return Err(CodecError::TooLarge {
                        size: end - start,
                        limit: self.limit,
                    });
                }
                let line = &self.buf[start..end];
                return Ok(line.strip_suffix(b"\r").unwrap_or(line));
            }
            self.scanned = self.buf.len();
            if self.skipping.is_some() {
                // Throw away the oversized line's bytes as they come.
                self.pos = self.buf.len();
            } else if self.buffered() > self.limit {
                let size = self.buffered();
                self.pos = self.buf.len();
                self.skipping = Some(None);
                return Err(CodecError::TooLarge {
                    size,
                    limit: self.limit,
                });
            }
            if !self.fill()? {
                return Err(self.eof_error());
            }
        }
    }

    /// The next binary payload (length prefix removed). An oversized payload is reported when
    /// its prefix arrives and its bytes are skipped on the following calls.
    pub fn read_binary(&mut self) -> Result<&[u8], CodecError> {
        loop {
            if let Some(Some(left)) = self.skipping {
                let here = self.buffered().min(left);
                self.pos += here;
                self.scanned = self.pos;
                self.skipping = if left == here {
                    None
                } else {
                    Some(Some(left - here))
                };
                if self.skipping.is_none() {
                    continue;
                }
            } else if self.buffered() >= 4 {
                let p = self.pos;
                let size = u32::from_le_bytes([
                    self.buf[p],
                    self.buf[p + 1],
                    self.buf[p + 2],
                    self.buf[p + 3],
                ]) as usize;
                if size > self.limit {
                    self.pos += 4;
                    self.scanned = self.pos;
                    self.skipping = Some(Some(size));
                    return Err(CodecError::TooLarge {
                        size,
                        limit: self.limit,
                    });
                }
                if self.buffered() >= 4 + size {
                    self.pos += 4 + size;
                    self.scanned = self.pos;
                    return Ok(&self.buf[p + 4..p + 4 + size]);
                }
            }
            if !self.fill()? {
                return Err(self.eof_error());
            }
        }
    }

    /// The next message in `encoding`'s framing.
    pub fn read_message(&mut self, encoding: Encoding) -> Result<&[u8], CodecError> {
        match encoding {
            Encoding::Json => self.read_line(),
            Encoding::Binary => self.read_binary(),
        }
    }
}

/// Why a binary payload could not be decoded.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum BinaryError {
    /// The payload has no tag byte.
    #[error("empty binary message")]
    Empty,
    /// The tag is none of [`TAG_JSON`], [`TAG_FRAME`], [`TAG_COMMAND`]; the tag.
    #[error("unknown binary message tag {0}")]
    UnknownTag(u8),
    /// The payload's length does not match its kind (or, for a frame, its ray count).
    #[error("binary {what} has {got} bytes, expected {expected}")]
    Length {
        /// The kind of payload: `"frame"` or `"command"`.
        what: &'static str,
        /// The payload's length, bytes.
        got: usize,
        /// The length it should have, bytes.
        expected: usize,
    },
    /// A frame's contact code is not 0 (none), 1 (attractive) or 2 (repulsive); the code.
    #[error("binary frame has an unknown contact code {0}")]
    Contact(u8),
    /// A command's monotony flag is neither 0 nor 1; the byte.
    #[error("binary command has a monotony byte of {0} (0 or 1 expected)")]
    Monotony(u8),
}

/// Size of a binary frame payload of `n` rays: tag, iteration, count, 2n readings, contact
/// code and sensor (18 + 16n bytes).
pub fn binary_frame_len(n: usize) -> usize {
    1 + 8 + 4 + 16 * n + 1 + 4
}

/// Size of a binary command payload: tag, direction, velocity, monotony.
pub const BINARY_COMMAND_LEN: usize = 1 + 8 + 8 + 1;

/// Size of a binary command payload that echoes the iteration of the frame it answers: the
/// same bytes as [`BINARY_COMMAND_LEN`], then that iteration as a `u64`.
pub const BINARY_COMMAND_ECHO_LEN: usize = BINARY_COMMAND_LEN + 8;

/// Starts a length-prefixed binary message in `out`; [`finish_binary`] writes its length.
fn begin_binary(out: &mut Vec<u8>) -> usize {
    let at = out.len();
    out.extend_from_slice(&[0; 4]);
    at
}

fn finish_binary(out: &mut [u8], at: usize) {
    let len = (out.len() - at - 4) as u32;
    out[at..at + 4].copy_from_slice(&len.to_le_bytes());
}

/// Appends a framed binary sensor frame to `out`.
pub fn encode_binary_frame(frame: &SensorFrame, out: &mut Vec<u8>) {
    let at = begin_binary(out);
    out.push(TAG_FRAME);
    out.extend_from_slice(&frame.iteration.to_le_bytes());
    // A frame's two arrays have equal lengths when it is valid; encode the shorter so that the
    // payload is always self-consistent.
    let n = frame.distances.len().min(frame.colours.len());
    out.extend_from_slice(&(n as u32).to_le_bytes());
    for v in frame
        .distances
        .iter()
        .take(n)
        .chain(frame.colours.iter().take(n))
    {
        out.extend_from_slice(&v.to_le_bytes());
    }
    let (code, sensor) = match frame.contact {
        None => (0u8, u32::MAX),
        Some(Contact { kind, sensor }) => (
            match kind {
                ContactKind::Attractive => 1,
                ContactKind::Repulsive => 2,
            },
            sensor.map_or(u32::MAX, |s| s as u32),
        ),
    };
    out.push(code);
    out.extend_from_slice(&sensor.to_le_bytes());
    finish_binary(out, at);
}

/// Appends a framed binary command to `out`, echoing `iteration` (the iteration of the frame it
/// answers) if given.
pub fn encode_binary_command(command: &Command, iteration: Option<u64>, out: &mut Vec<u8>) {
    let at = begin_binary(out);
    out.push(TAG_COMMAND);
    out.extend_from_slice(&command.direction_deg.to_le_bytes());
    out.extend_from_slice(&command.velocity_delta.to_le_bytes());
    out.push(u8::from(command.monotony));
    if let Some(iteration) = iteration {
        out.extend_from_slice(&iteration.to_le_bytes());
    }
    finish_binary(out, at);
}

/// Appends a framed binary envelope around a JSON message to `out`.
pub fn encode_binary_json(json: &[u8], out: &mut Vec<u8>) {
    let at = begin_binary(out);
    out.push(TAG_JSON);
    out.extend_from_slice(json);
    finish_binary(out, at);
}

fn f64_at(bytes: &[u8], at: usize) -> f64 {
    let mut b = [0u8; 8];
    b.copy_from_slice(&bytes[at..at + 8]);
    f64::from_le_bytes(b)
}

/// Decodes a binary frame payload (tag included) into `frame`, reusing its vectors.
pub fn decode_binary_frame_into(
    payload: &[u8],
    frame: &mut SensorFrame,
) -> Result<(), BinaryError> {
    match payload.first() {
        None => return Err(BinaryError::Empty),
        Some(&TAG_FRAME) => {}
        Some(&tag) => return Err(BinaryError::UnknownTag(tag)),
    }
    if payload.len() < binary_frame_len(0) {
        return Err(BinaryError::Length {
            what: "frame",
            got: payload.len(),
            expected: binary_frame_len(0),
        });
    }
    let mut iteration = [0u8; 8];
    iteration.copy_from_slice(&payload[1..9]);
    let n = u32::from_le_bytes([payload[9], payload[10], payload[11], payload[12]]) as usize;
    // Checked so that a huge count cannot overflow the expected length.
    let expected = n
        .checked_mul(16)
        .and_then(|b| b.checked_add(binary_frame_len(0)))
        .unwrap_or(usize::MAX);
    if payload.len() != expected {
        return Err(BinaryError::Length {
            what: "frame",
            got: payload.len(),
            expected,
        });
    }
    let readings = &payload[13..13 + 16 * n];
    frame.iteration = u64::from_le_bytes(iteration);
    frame.distances.clear();
    frame.colours.clear();
    frame
        .distances
        .extend((0..n).map(|i| f64_at(readings, 8 * i)));
    frame
        .colours
        .extend((0..n).map(|i| f64_at(readings, 8 * (n + i))));
    let tail = &payload[13 + 16 * n..];
    let sensor = u32::from_le_bytes([tail[1], tail[2], tail[3], tail[4]]);
    let sensor = (sensor != u32::MAX).then_some(sensor as usize);
    frame.contact = match tail[0] {
        0 => None,
        1 => Some(Contact {
            kind: ContactKind::Attractive,
            sensor,
        }),
        2 => Some(Contact {
            kind: ContactKind::Repulsive,
            sensor,
        }),
        code => return Err(BinaryError::Contact(code)),
    };
    Ok(())
}

/// Decodes a binary command payload (tag included): the command, and the iteration it echoes
/// if it is the longer form.
pub fn decode_binary_command(payload: &[u8]) -> Result<(Command, Option<u64>), BinaryError> {
    match payload.first() {
        None => return Err(BinaryError::Empty),
        Some(&TAG_COMMAND) => {}
        Some(&tag) => return Err(BinaryError::UnknownTag(tag)),
    }
    if payload.len() != BINARY_COMMAND_LEN && payload.len() != BINARY_COMMAND_ECHO_LEN {
        return Err(BinaryError::Length {
            what: "command",
            got: payload.len(),
            expected: BINARY_COMMAND_LEN,
        });
    }
    let monotony = match payload[17] {
        0 => false,
        1 => true,
        byte => return Err(BinaryError::Monotony(byte)),
    };
    let command = Command {
        direction_deg: f64_at(payload, 1),
        velocity_delta: f64_at(payload, 9),
        monotony,
    };
    let iteration = (payload.len() == BINARY_COMMAND_ECHO_LEN).then(|| {
        let mut b = [0u8; 8];
        b.copy_from_slice(&payload[BINARY_COMMAND_LEN..]);
        u64::from_le_bytes(b)
    });
    Ok((command, iteration))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reader(bytes: &[u8], limit: usize) -> FrameReader<&[u8]> {
        FrameReader::new(bytes, limit)
    }

    #[test]
    fn lines_are_cut_at_newlines_and_crlf_is_tolerated() {
        let mut r = reader(b"{\"a\":1}\n{\"b\":2}\r\n\n", 100);
        assert_eq!(r.read_line().unwrap(), b"{\"a\":1}");
        assert_eq!(r.read_line().unwrap(), b"{\"b\":2}");
        assert_eq!(r.read_line().unwrap(), b"");
        assert!(matches!(r.read_line(), Err(CodecError::Closed)));
    }

    #[test]
    fn an_oversized_line_is_reported_then_skipped() {
        let mut input = vec![b'x'; 50_000];
        input.extend_from_slice(b"\nok\n");
        let mut r = reader(&input, 1000);
        assert!(matches!(
            r.read_line(),
            Err(CodecError::TooLarge { limit: 1000, .. })
        ));
        assert_eq!(r.read_line().unwrap(), b"ok");
        assert!(matches!(r.read_line(), Err(CodecError::Closed)));
    }

    #[test]
    fn a_line_cut_by_the_end_of_stream_is_truncated() {
        let mut r = reader(b"{\"half", 100);
        assert!(matches!(r.read_line(), Err(CodecError::Truncated(6))));
    }

    #[test]
    fn binary_frames_and_commands_round_trip() {
        let mut frame = SensorFrame::empty(67);
        frame.iteration = 12345;
        frame.distances[3] = 0.25;
        frame.colours[66] = 0.5;
        frame.contact = Some(Contact {
            kind: ContactKind::Repulsive,
            sensor: Some(7),
        });
        let command = Command {
            direction_deg: -3.5,
            velocity_delta: 0.0,
            monotony: true,
        };
        let mut bytes = Vec::new();
        encode_binary_frame(&frame, &mut bytes);
        encode_binary_command(&command, None, &mut bytes);
        encode_binary_command(&command, Some(12345), &mut bytes);
        encode_binary_json(b"{\"type\":\"report\"}", &mut bytes);
        let mut r = reader(&bytes, 1 << 20);
        let mut back = SensorFrame::empty(0);
        decode_binary_frame_into(r.read_binary().unwrap(), &mut back).unwrap();
        assert_eq!(back, frame);
        assert_eq!(
            decode_binary_command(r.read_binary().unwrap()).unwrap(),
            (command, None)
        );
        assert_eq!(
            decode_binary_command(r.read_binary().unwrap()).unwrap(),
            (command, Some(12345))
        );
        assert_eq!(r.read_binary().unwrap(), b"\0{\"type\":\"report\"}");
        assert!(matches!(r.read_binary(), Err(CodecError::Closed)));
    }

    #[test]
    fn an_oversized_binary_payload_is_skipped() {
        let mut bytes = 2000u32.to_le_bytes().to_vec();
        bytes.extend(vec![7u8; 2000]);
        encode_binary_command(&Command::turn(1.0), None, &mut bytes);
        let mut r = reader(&bytes, 100);
        assert!(matches!(
            r.read_binary(),
            Err(CodecError::TooLarge { size: 2000, .. })
        ));
        assert_eq!(
            decode_binary_command(r.read_binary().unwrap()).unwrap(),
            (Command::turn(1.0), None)
        );
    }

    #[test]
    fn binary_decoders_reject_bad_lengths_and_tags() {
        let mut frame = SensorFrame::empty(0);
        assert_eq!(
            decode_binary_frame_into(&[], &mut frame),
            Err(BinaryError::Empty)
        );
        assert_eq!(
            decode_binary_frame_into(&[9], &mut frame),
            Err(BinaryError::UnknownTag(9))
        );
        let mut huge = vec![TAG_FRAME; binary_frame_len(0)];
        huge[9..13].copy_from_slice(&u32::MAX.to_le_bytes());
        assert!(matches!(
            decode_binary_frame_into(&huge, &mut frame),
            Err(BinaryError::Length { .. })
        ));
        assert!(matches!(
            decode_binary_command(&[TAG_COMMAND, 1]),
            Err(BinaryError::Length { .. })
        ));
        let mut monotony_2 = vec![TAG_COMMAND; BINARY_COMMAND_LEN];
        monotony_2[17] = 2;
        assert_eq!(
            decode_binary_command(&monotony_2),
            Err(BinaryError::Monotony(2))
        );
    }

    /// The worked example of `docs/protocol.md`: a 2-ray frame, byte for byte.
    #[test]
    fn the_documented_binary_frame_is_these_bytes() {
        let mut frame = SensorFrame::empty(2);
        frame.iteration = 7;
        frame.distances = vec![1.0, 0.5];
        frame.colours = vec![0.0, 0.25];
        frame.contact = Some(Contact {
            kind: ContactKind::Repulsive,
            sensor: Some(1),
        });
        let mut bytes = Vec::new();
        encode_binary_frame(&frame, &mut bytes);
        let hex: Vec<String> = bytes.iter().map(|b| format!("{b:02x}")).collect();
        assert_eq!(bytes.len(), 4 + binary_frame_len(2));
        assert_eq!(binary_frame_len(2), 50);
        assert_eq!(
            hex.join(" "),
            "32 00 00 00 01 07 00 00 00 00 00 00 00 02 00 00 00 \
             00 00 00 00 00 00 f0 3f 00 00 00 00 00 00 e0 3f \
             00 00 00 00 00 00 00 00 00 00 00 00 00 00 d0 3f \
             02 01 00 00 00"
        );
    }
}
