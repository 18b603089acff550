//! One TCP connection, as both sides use it: buffered framed reads with a deadline, and one
//! `write` per message (with `TCP_NODELAY`, so a lockstep round trip is not held up by Nagle's
//! algorithm waiting for an acknowledgement that the peer delays).

use crate::codec::{CodecError, Encoding, FrameReader};
use std::io::{self, Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::time::{Duration, Instant};

/// The read half: sets the socket's read timeout to what is left of the deadline before every
/// read, so a peer that trickles bytes cannot stretch a deadline.
#[derive(Debug)]
pub(crate) struct DeadlineStream {
    stream: TcpStream,
    deadline: Option<Instant>,
    /// The timeout last given to the socket, to skip redundant system calls.
    current: Option<Duration>,
}

impl Read for DeadlineStream {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let wanted = match self.deadline {
            None => None,
            Some(deadline) => {
                let left = deadline.saturating_duration_since(Instant::now());
                if left.is_zero() {
                    return Err(io::ErrorKind::TimedOut.into());
                }
                Some(left)
            }
        };
        // Re-arm only when it changes by more than a millisecond: a fresh deadline is re-armed,
        // the common case (the answer arrives in one read) costs no extra system call.
        let differs = match (self.current, wanted) {
            (Some(a), Some(b)) => a.abs_diff(b) > Duration::from_millis(1),
            (a, b) => a != b,
        };
        if differs {
            self.stream.set_read_timeout(wanted)?;
            self.current = wanted;
        }
        self.stream.read(buf)
    }
}

pub(crate) struct Connection {
    writer: TcpStream,
    reader: FrameReader<DeadlineStream>,
    pub(crate) encoding: Encoding,
    pub(crate) out: Vec<u8>,
    pub(crate) peer: SocketAddr,
}

impl Connection {
    pub(crate) fn new(stream: TcpStream, limit: usize) -> io::Result<Self> {
        stream.set_nodelay(true)?;
        let peer = stream.peer_addr()?;
        let reader = DeadlineStream {
            stream: stream.try_clone()?,
            deadline: None,
            current: None,
        };
        Ok(Self {
            writer: stream,
            reader: FrameReader::new(reader, limit),
            encoding: Encoding::Json,
            out: Vec::with_capacity(4096),
            peer,
        })
    }

    /// Messages read from now on must arrive within `timeout` (`None`: wait for ever).
    pub(crate) fn set_deadline(&mut self, timeout: Option<Duration>) {
        self.reader_stream_mut().deadline = timeout.map(|t| Instant::now() + t);
    }

    fn reader_stream_mut(&mut self) -> &mut DeadlineStream {
        // FrameReader exposes only a shared reference; the deadline lives behind it.
        self.reader.get_mut()
    }

    /// Sends what was encoded into `out`, in one write.
    pub(crate) fn flush(&mut self) -> io::Result<()> {
        let result = self.writer.write_all(&self.out);
        self.out.clear();
        result
    }

    /// The next message's payload, in the connection's encoding.
    pub(crate) fn read(&mut self) -> Result<&[u8], CodecError> {
        self.reader.read_message(self.encoding)
    }

    /// Best-effort close of both directions (the peer sees end of stream at once).
    pub(crate) fn close(&mut self) {
        let _ = self.writer.shutdown(std::net::Shutdown::Both);
    }

    /// Closes after a last message: stops sending, then drains what the peer still sends for a
    /// moment, so that unread input does not make TCP reset the connection and destroy the
    /// last message before the peer read it. Used on handshake threads only (it may block
    /// for up to 200 ms).
    pub(crate) fn linger_close(&mut self) {
        let _ = self.writer.shutdown(std::net::Shutdown::Write);
        let _ = self
            .writer
            .set_read_timeout(Some(Duration::from_millis(200)));
        let mut sink = [0u8; 4096];
        let mut drained = 0;
        while drained < (1 << 20) {
            match self.writer.read(&mut sink) {
                Ok(0) | Err(_) => break,
                Ok(n) => drained += n,
            }
        }
        self.close();
    }

    pub(crate) fn limit(&self) -> usize {
        self.reader.limit()
    }
}
