//! One TCP connection, as both sides use it: buffered framed reads with a deadline, and one
//! `write` per message within a write deadline (with `TCP_NODELAY`, so a lockstep round trip is
//! not held up by Nagle's algorithm waiting for an acknowledgement that the peer delays).

use crate::codec::{CodecError, Encoding, FrameReader};
use std::io::{self, Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// One place in a count of open connections (or of handshakes in progress), given back when
/// dropped.
pub(crate) struct Slot(Arc<AtomicUsize>);

impl Slot {
    pub(crate) fn take(count: &Arc<AtomicUsize>) -> Slot {
        count.fetch_add(1, Ordering::SeqCst);
        Slot(Arc::clone(count))
    }
}

impl Drop for Slot {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::SeqCst);
    }
}

/// Sets a socket timeout through `set` when `wanted` differs from the one last set by more than
/// a millisecond: a fresh deadline is re-armed, the common case (the message goes through in
/// one call) costs no extra system call.
fn rearm(
    current: &mut Option<Duration>,
    wanted: Option<Duration>,
    set: impl FnOnce(Option<Duration>) -> io::Result<()>,
) -> io::Result<()> {
    let differs = match (*current, wanted) {
        (Some(a), Some(b)) => a.abs_diff(b) > Duration::from_millis(1),
        (a, b) => a != b,
    };
    if differs {
        set(wanted)?;
        *current = wanted;
    }
    Ok(())
}

/// The read half: sets the socket's read timeout to what is left of the deadline before every
/// read, so a peer that trickles bytes cannot stretch a deadline.
#[derive(Debug)]
pub(crate) struct DeadlineStream {
    stream: TcpStream,
    deadline: Option<Instant>,
    /// The timeout last given to the socket, to skip redundant system calls.
    current: Option<Duration>,
    /// One read without waiting is still allowed once the deadline has passed: several
    /// connections are read one after another against one deadline, and input that arrived in
    /// time must count even if an earlier connection used up the wait.
    grace: bool,
}

impl DeadlineStream {
    /// Reads what has already arrived, without waiting (`WouldBlock` if nothing has).
    fn read_arrived(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        self.stream.set_nonblocking(true)?;
        let read = self.stream.read(buf);
        self.stream.set_nonblocking(false)?;
        read
    }
}

impl Read for DeadlineStream {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let wanted = match self.deadline {
            None => None,
            Some(deadline) => {
                let left = deadline.saturating_duration_since(Instant::now());
                if left.is_zero() {
                    if std::mem::take(&mut self.grace) {
                        return self.read_arrived(buf);
                    }
                    return Err(io::ErrorKind::TimedOut.into());
                }
                Some(left)
            }
        };
        let stream = &self.stream;
        rearm(&mut self.current, wanted, |t| stream.set_read_timeout(t))?;
        self.stream.read(buf)
    }
}

pub(crate) struct Connection {
    writer: TcpStream,
    /// How long one message may take to leave (`None`: for ever).
    write_timeout: Option<Duration>,
    /// The write timeout last given to the socket.
    write_armed: Option<Duration>,
    reader: FrameReader<DeadlineStream>,
    pub(crate) encoding: Encoding,
    pub(crate) out: Vec<u8>,
    pub(crate) peer: SocketAddr,
    /// The connection's place in the server's count, given back when the connection goes.
    _slot: Option<Slot>,
}

impl Connection {
    /// Wraps `stream`; received messages are bounded by `limit` bytes and every flush by
    /// `write_timeout` (a zero timeout counts as one millisecond).
    pub(crate) fn new(
        stream: TcpStream,
        limit: usize,
        write_timeout: Option<Duration>,
    ) -> io::Result<Self> {
        stream.set_nodelay(true)?;
        let write_timeout = write_timeout.map(|t| t.max(Duration::from_millis(1)));
        stream.set_write_timeout(write_timeout)?;
        let peer = stream.peer_addr()?;
        let reader = DeadlineStream {
            stream: stream.try_clone()?,
            deadline: None,
            current: None,
            grace: false,
        };
        Ok(Self {
            writer: stream,
            write_timeout,
            write_armed: write_timeout,
            reader: FrameReader::new(reader, limit),
            encoding: Encoding::Json,
            out: Vec::with_capacity(4096),
            peer,
            _slot: None,
        })
    }

    /// Counts this connection in `slot`'s count for as long as it lives.
    pub(crate) fn hold(&mut self, slot: Slot) {
        self._slot = Some(slot);
    }

    /// Messages read from now on must arrive within `timeout` (`None`: wait for ever).
    pub(crate) fn set_deadline(&mut self, timeout: Option<Duration>) {
        self.set_deadline_at(timeout.map(|t| Instant::now() + t));
    }

    /// Messages read from now on must arrive by `deadline` (`None`: wait for ever). Input that
    /// arrived by then is read even after it.
    pub(crate) fn set_deadline_at(&mut self, deadline: Option<Instant>) {
        // FrameReader exposes only a shared reference; the deadline lives behind it.
        let stream = self.reader.get_mut();
        stream.deadline = deadline;
        stream.grace = true;
    }

    /// Sends what was encoded into `out`, within the write timeout: a peer that does not read
    /// fills the socket's buffers and then this fails with [`io::ErrorKind::TimedOut`] instead
    /// of blocking. The timeout bounds the whole message, not each system call, so a peer that
    /// reads a byte now and then cannot stretch it.
    pub(crate) fn flush(&mut self) -> io::Result<()> {
        let result = self.write_out();
        self.out.clear();
        result
    }

    fn write_out(&mut self) -> io::Result<()> {
        let deadline = self.write_timeout.map(|t| Instant::now() + t);
        let mut sent = 0;
        while sent < self.out.len() {
            let left = deadline.map(|d| d.saturating_duration_since(Instant::now()));
            if left.is_some_and(|l| l.is_zero()) {
                return Err(io::ErrorKind::TimedOut.into());
            }
            let writer = &self.writer;
            rearm(&mut self.write_armed, left, |t| writer.set_write_timeout(t))?;
            match self.writer.write(&self.out[sent..]) {
                Ok(0) => return Err(io::ErrorKind::WriteZero.into()),
                Ok(n) => sent += n,
                Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
                Err(e) if e.kind() == io::ErrorKind::WouldBlock => {
                    return Err(io::ErrorKind::TimedOut.into());
                }
                Err(e) => return Err(e),
            }
        }
        Ok(())
    }

    /// The write timeout, for messages about it.
    pub(crate) fn write_timeout(&self) -> Option<Duration> {
        self.write_timeout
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

#[cfg(test)]
mod tests {
    use super::*;
    use std::net::TcpListener;

    fn pair(write_timeout: Option<Duration>) -> (Connection, TcpStream) {
        let listener = TcpListener::bind("127.0.0.1:0").unwrap();
        let peer = TcpStream::connect(listener.local_addr().unwrap()).unwrap();
        let (ours, _) = listener.accept().unwrap();
        (Connection::new(ours, 1024, write_timeout).unwrap(), peer)
    }

    #[test]
    fn a_peer_that_does_not_read_makes_a_flush_time_out_instead_of_blocking() {
        let (mut conn, _peer) = pair(Some(Duration::from_millis(100)));
        let started = Instant::now();
        let error = loop {
            conn.out.extend_from_slice(&[b'x'; 64 * 1024]);
            if let Err(e) = conn.flush() {
                break e;
            }
            assert!(started.elapsed() < Duration::from_secs(10), "never blocked");
        };
        assert_eq!(error.kind(), io::ErrorKind::TimedOut);
        // The last flush waited about the timeout, not more.
        assert!(started.elapsed() < Duration::from_secs(5));
    }

    #[test]
    fn input_that_arrived_before_the_deadline_is_read_after_it() {
        let (mut conn, mut peer) = pair(None);
        peer.write_all(b"{\"type\":\"report\"}\n").unwrap();
        std::thread::sleep(Duration::from_millis(50));
        conn.set_deadline_at(Some(Instant::now()));
        assert_eq!(conn.read().unwrap(), b"{\"type\":\"report\"}");
        // Nothing more arrived: the deadline holds.
        assert!(matches!(conn.read(), Err(CodecError::Timeout)));
    }
}
