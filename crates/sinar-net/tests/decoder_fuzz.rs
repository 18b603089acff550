//! Property tests of the frame decoder: arbitrary bytes, cut into arbitrary reads, never make
//! the reader or the message decoders panic, and every returned message respects the limit.

use proptest::prelude::*;
use sinar_net::codec::{CodecError, Encoding, FrameReader};
use sinar_net::messages::{decode_client, decode_server};
use std::io::Read;

/// A reader that hands out its bytes in the given chunk sizes (partial reads, as TCP does).
struct Chunked {
    bytes: Vec<u8>,
    pos: usize,
    sizes: Vec<usize>,
    next: usize,
}

impl Read for Chunked {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let size = self
            .sizes
            .get(self.next % self.sizes.len().max(1))
            .copied()
            .unwrap_or(1)
            .max(1);
        self.next += 1;
        let n = size.min(buf.len()).min(self.bytes.len() - self.pos);
        buf[..n].copy_from_slice(&self.bytes[self.pos..self.pos + n]);
        self.pos += n;
        Ok(n)
    }
}

fn drain(bytes: Vec<u8>, sizes: Vec<usize>, limit: usize, encoding: Encoding) {
    let mut reader = FrameReader::new(
        Chunked {
            bytes,
            pos: 0,
            sizes,
            next: 0,
        },
        limit,
    );
    for _ in 0..10_000 {
        match reader.read_message(encoding) {
            Ok(payload) => {
                assert!(payload.len() <= limit);
                let _ = decode_client(payload, encoding);
                let _ = decode_server(payload, encoding);
            }
            Err(CodecError::TooLarge { .. }) => {}
            Err(_) => return,
        }
    }
    panic!("the reader did not reach the end of its input");
}

/// Bytes that look like protocol traffic more often than uniform noise would.
fn protocolish() -> impl Strategy<Value = Vec<u8>> {
    let pieces = prop_oneof![
        any::<u8>().prop_map(|b| vec![b]),
        Just(b"\n".to_vec()),
        Just(br#"{"type":"frame","frame":"#.to_vec()),
        Just(
            br#"{"type":"command","command":{"direction_deg":1e308,"velocity_delta":-0}}"#.to_vec()
        ),
        Just(br#"{"type":"hello","protocol":1}"#.to_vec()),
        Just(vec![1, 0, 0, 0, 0]),
        Just(vec![0xff, 0xff, 0xff, 0xff]),
        Just(vec![18, 0, 0, 0, 2]),
    ];
    proptest::collection::vec(pieces, 0..64).prop_map(|v| v.concat())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn arbitrary_bytes_never_panic(
        bytes in proptest::collection::vec(any::<u8>(), 0..4096),
        sizes in proptest::collection::vec(1usize..600, 1..8),
        limit in 1usize..2048,
    ) {
        drain(bytes.clone(), sizes.clone(), limit, Encoding::Json);
        drain(bytes, sizes, limit, Encoding::Binary);
    }

    #[test]
    fn protocol_like_bytes_never_panic(
        bytes in protocolish(),
        sizes in proptest::collection::vec(1usize..64, 1..8),
        limit in 1usize..512,
    ) {
        drain(bytes.clone(), sizes.clone(), limit, Encoding::Json);
        drain(bytes, sizes, limit, Encoding::Binary);
    }
}
