//! The protocol's messages and their two encodings.
//!
//! Every message is a JSON object whose `"type"` names it (serde's internally tagged enums).
//! In the binary encoding, frames and commands have a fixed binary layout and every other
//! message travels as its JSON text inside a binary envelope (see [`crate::codec`]).

use crate::codec::{
    BinaryError, Encoding, TAG_COMMAND, TAG_FRAME, TAG_JSON, decode_binary_command,
    decode_binary_frame_into, encode_binary_command, encode_binary_frame, encode_binary_json,
};
use sensorimotor::{Command, SensorFrame};
use serde::{Deserialize, Serialize};

/// The protocol version this crate speaks. A peer announcing another version is refused.
pub const PROTOCOL_VERSION: u32 = 1;

/// Performance counters a controller reports: any JSON object (names are up to the controller).
pub type Counters = serde_json::Map<String, serde_json::Value>;

/// The client's first message.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Hello {
    /// The protocol version the client speaks ([`PROTOCOL_VERSION`]).
    pub protocol: u32,
    /// A free-form name for logs (`"conar 0.1 variant=full"`).
    #[serde(default)]
    pub client: String,
    /// The encoding the client wants after the handshake; JSON when absent.
    #[serde(default)]
    pub encoding: Encoding,
}

/// The server's answer to an acceptable [`Hello`]: the robot assigned and its sensor layout.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Welcome {
    /// The protocol version the server speaks ([`PROTOCOL_VERSION`]).
    pub protocol: u32,
    /// The robot this connection drives (0-based); also its column in `events.csv`.
    pub robot: usize,
    /// Robots in the run.
    pub robots: usize,
    /// Rays (= distance, colour and contact sensors) per frame.
    pub sensors: usize,
    /// Each ray's angle from the heading, degrees, counter-clockwise positive; ray 0 first.
    pub angles_deg: Vec<f64>,
    /// Sensor range D in world units (a distance reading of 1 means nothing within D).
    pub range: f64,
    /// Robot radius R in world units.
    pub radius: f64,
    /// The encoding used from the next message on (the server may downgrade to JSON).
    pub encoding: Encoding,
    /// The controller seed the server suggests for this robot: with it, a networked run
    /// reproduces the in-process run of the same experiment seed exactly.
    pub seed: u64,
    /// Lockstep iterations the server plans to run.
    pub iterations: u64,
}

/// Start or end of an episode or phase.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PhaseEvent {
    /// The episode or phase starts.
    Start,
    /// The episode or phase has ended.
    End,
}

/// Messages from the simulator to a controller.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "lowercase")]
pub enum ServerMessage {
    /// The connection is accepted: the robot it drives and the run's sensor layout.
    Welcome(Welcome),
    /// The connection is not accepted (full, finished, wrong version, no valid hello); the
    /// server closes it after this message.
    Refused {
        /// Why, for the client's user.
        reason: String,
    },
    /// Answer with a [`ClientMessage::Command`].
    Frame {
        /// What the robot senses at the end of the iteration.
        frame: SensorFrame,
    },
    /// Save your state at `path` (a path on the controller's machine); answer
    /// [`ClientMessage::Saved`] or [`ClientMessage::Error`].
    Save {
        /// The file the server asks for; the client decides where it writes.
        path: String,
    },
    /// Answer with [`ClientMessage::Counters`].
    Report,
    /// An episode or phase starts or ends; no answer.
    Phase {
        /// The episode's or phase's name.
        name: String,
        /// Whether it starts or ends.
        event: PhaseEvent,
    },
    /// The run is over; the server closes the connection after this message.
    Shutdown {
        /// Why the run ended, for logs; may be empty.
        #[serde(default)]
        reason: String,
    },
    /// The server rejected the controller's last message.
    Error {
        /// What was wrong with it.
        message: String,
    },
}

/// Messages from a controller to the simulator.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "lowercase")]
pub enum ClientMessage {
    /// The client's first message: its protocol version and the encoding it wants.
    Hello(Hello),
    /// The answer to a [`ServerMessage::Frame`].
    Command {
        /// What the robot is to do next.
        command: Command,
        /// The iteration of the frame this command answers (optional): when present, the
        /// server rejects a command that answers another frame instead of taking it for the
        /// current one.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        iteration: Option<u64>,
    },
    /// The answer to a [`ServerMessage::Save`]: the state was written.
    Saved {
        /// The local file written.
        path: String,
    },
    /// The answer to a [`ServerMessage::Report`].
    Counters {
        /// The controller's performance counters.
        counters: Counters,
    },
    /// The controller could not do what was asked (save) or rejected the last message.
    Error {
        /// What went wrong.
        message: String,
    },
}

impl ClientMessage {
    /// The message's `"type"`, for messages about it.
    pub fn kind(&self) -> &'static str {
        match self {
            ClientMessage::Hello(_) => "hello",
            ClientMessage::Command { .. } => "command",
            ClientMessage::Saved { .. } => "saved",
            ClientMessage::Counters { .. } => "counters",
            ClientMessage::Error { .. } => "error",
        }
    }
}

/// Why a message could not be decoded.
#[derive(Debug, thiserror::Error)]
pub enum DecodeError {
    /// The text is not JSON of a message of this direction.
    #[error("malformed JSON message: {0}")]
    Json(#[from] serde_json::Error),
    /// The binary payload is malformed.
    #[error(transparent)]
    Binary(#[from] BinaryError),
}

// The hot path: frames and commands are written by us in a fixed key order, so they can be
// parsed without serde's buffering of internally tagged enums (which roughly doubles the cost).
// Messages from other writers (Python's `json.dumps` puts spaces after separators) take the
// general path; both give the same result.
const FRAME_PREFIX: &[u8] = br#"{"type":"frame","frame":"#;
const COMMAND_PREFIX: &[u8] = br#"{"type":"command","command":"#;
const ITERATION_KEY: &[u8] = br#","iteration":"#;

fn inner<'a>(line: &'a [u8], prefix: &[u8]) -> Option<&'a [u8]> {
    line.strip_prefix(prefix)?.strip_suffix(b"}")
}

fn to_json_line<T: Serialize>(value: &T, out: &mut Vec<u8>) {
    serde_json::to_writer(&mut *out, value).expect("protocol messages always serialize");
    out.push(b'\n');
}

fn to_binary_json<T: Serialize>(value: &T, out: &mut Vec<u8>) {
    let json = serde_json::to_vec(value).expect("protocol messages always serialize");
    encode_binary_json(&json, out);
}

/// Appends a frame message to `out` without copying the frame.
pub fn encode_frame(frame: &SensorFrame, encoding: Encoding, out: &mut Vec<u8>) {
    match encoding {
        Encoding::Json => {
            out.extend_from_slice(FRAME_PREFIX);
            serde_json::to_writer(&mut *out, frame).expect("frames always serialize");
            out.extend_from_slice(b"}\n");
        }
        Encoding::Binary => encode_binary_frame(frame, out),
    }
}

/// Appends a command message to `out`, echoing `iteration` (the iteration of the frame it
/// answers) if given.
pub fn encode_command(
    command: &Command,
    iteration: Option<u64>,
    encoding: Encoding,
    out: &mut Vec<u8>,
) {
    match encoding {
        Encoding::Json => {
            out.extend_from_slice(COMMAND_PREFIX);
            serde_json::to_writer(&mut *out, command).expect("commands always serialize");
            if let Some(iteration) = iteration {
                out.extend_from_slice(ITERATION_KEY);
                out.extend_from_slice(iteration.to_string().as_bytes());
            }
            out.extend_from_slice(b"}\n");
        }
        Encoding::Binary => encode_binary_command(command, iteration, out),
    }
}

/// The fast path for a command written by [`encode_command`]: the command object (which holds
/// no nested object, so its first `}` closes it), then nothing or the echoed iteration.
fn decode_own_command(payload: &[u8]) -> Option<(Command, Option<u64>)> {
    let body = payload.strip_prefix(COMMAND_PREFIX)?.strip_suffix(b"}")?;
    let end = body.iter().position(|&b| b == b'}')? + 1;
    let command = serde_json::from_slice::<Command>(&body[..end]).ok()?;
    let rest = &body[end..];
    if rest.is_empty() {
        return Some((command, None));
    }
    let digits = std::str::from_utf8(rest.strip_prefix(ITERATION_KEY)?).ok()?;
    if !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    Some((command, Some(digits.parse().ok()?)))
}

/// Appends any server message to `out`.
pub fn encode_server(message: &ServerMessage, encoding: Encoding, out: &mut Vec<u8>) {
    match (message, encoding) {
        (ServerMessage::Frame { frame }, _) => encode_frame(frame, encoding, out),
        (_, Encoding::Json) => to_json_line(message, out),
        (_, Encoding::Binary) => to_binary_json(message, out),
    }
}

/// Appends any client message to `out`.
pub fn encode_client(message: &ClientMessage, encoding: Encoding, out: &mut Vec<u8>) {
    match (message, encoding) {
        (ClientMessage::Command { command, iteration }, _) => {
            encode_command(command, *iteration, encoding, out)
        }
        (_, Encoding::Json) => to_json_line(message, out),
        (_, Encoding::Binary) => to_binary_json(message, out),
    }
}

/// Decodes one message received from a controller.
pub fn decode_client(payload: &[u8], encoding: Encoding) -> Result<ClientMessage, DecodeError> {
    match encoding {
        Encoding::Json => {
            if let Some((command, iteration)) = decode_own_command(payload) {
                return Ok(ClientMessage::Command { command, iteration });
            }
            Ok(serde_json::from_slice(payload)?)
        }
        Encoding::Binary => match payload.first() {
            Some(&TAG_COMMAND) => {
                let (command, iteration) = decode_binary_command(payload)?;
                Ok(ClientMessage::Command { command, iteration })
            }
            Some(&TAG_JSON) => Ok(serde_json::from_slice(&payload[1..])?),
            Some(&tag) => Err(BinaryError::UnknownTag(tag).into()),
            None => Err(BinaryError::Empty.into()),
        },
    }
}

/// Decodes one message received from the simulator.
pub fn decode_server(payload: &[u8], encoding: Encoding) -> Result<ServerMessage, DecodeError> {
    match encoding {
        Encoding::Json => {
            if let Some(body) = inner(payload, FRAME_PREFIX)
                && let Ok(frame) = serde_json::from_slice::<SensorFrame>(body)
            {
                return Ok(ServerMessage::Frame { frame });
            }
            Ok(serde_json::from_slice(payload)?)
        }
        Encoding::Binary => match payload.first() {
            Some(&TAG_FRAME) => {
                let mut frame = SensorFrame::empty(0);
                decode_binary_frame_into(payload, &mut frame)?;
                Ok(ServerMessage::Frame { frame })
            }
            Some(&TAG_JSON) => Ok(serde_json::from_slice(&payload[1..])?),
            Some(&tag) => Err(BinaryError::UnknownTag(tag).into()),
            None => Err(BinaryError::Empty.into()),
        },
    }
}

/// The first bytes of a payload, printable, for log lines about malformed input.
pub fn excerpt(payload: &[u8]) -> String {
    const MAX: usize = 60;
    let text = String::from_utf8_lossy(&payload[..payload.len().min(MAX)]);
    let mut shown: String = text
        .chars()
        .map(|c| if c.is_control() { '.' } else { c })
        .collect();
    if payload.len() > MAX {
        shown.push('…');
    }
    shown
}

#[cfg(test)]
mod tests {
    use super::*;
    use sensorimotor::{Contact, ContactKind};

    fn sample_frame() -> SensorFrame {
        let mut frame = SensorFrame::empty(5);
        frame.iteration = 42;
        frame.distances[1] = 0.123456789012345;
        frame.colours[1] = 240.0 / 360.0;
        frame.contact = Some(Contact {
            kind: ContactKind::Repulsive,
            sensor: Some(1),
        });
        frame
    }

    #[test]
    fn the_documented_examples_parse() {
        let hello: ClientMessage = serde_json::from_str(
            r#"{"type":"hello","protocol":1,"client":"py","encoding":"json"}"#,
        )
        .unwrap();
        assert_eq!(
            hello,
            ClientMessage::Hello(Hello {
                protocol: 1,
                client: "py".into(),
                encoding: Encoding::Json
            })
        );
        let bare: ClientMessage = serde_json::from_str(r#"{"type":"hello","protocol":1}"#).unwrap();
        assert!(matches!(
            bare,
            ClientMessage::Hello(Hello {
                encoding: Encoding::Json,
                ..
            })
        ));
        let command = decode_client(
            br#"{"type": "command", "command": {"direction_deg": 5.0, "velocity_delta": 0}}"#,
            Encoding::Json,
        )
        .unwrap();
        assert_eq!(
            command,
            ClientMessage::Command {
                command: Command::turn(5.0),
                iteration: None
            }
        );
        let echoed = decode_client(
            br#"{"type": "command", "command": {"direction_deg": 5.0, "velocity_delta": 0}, "iteration": 9}"#,
            Encoding::Json,
        )
        .unwrap();
        assert_eq!(
            echoed,
            ClientMessage::Command {
                command: Command::turn(5.0),
                iteration: Some(9)
            }
        );
        let report: ServerMessage = serde_json::from_str(r#"{"type":"report"}"#).unwrap();
        assert_eq!(report, ServerMessage::Report);
        let phase = serde_json::to_string(&ServerMessage::Phase {
            name: "corridor".into(),
            event: PhaseEvent::Start,
        })
        .unwrap();
        assert_eq!(
            phase,
            r#"{"type":"phase","name":"corridor","event":"start"}"#
        );
    }

    #[test]
    fn fast_and_general_paths_agree() {
        for encoding in [Encoding::Json, Encoding::Binary] {
            let mut out = Vec::new();
            encode_frame(&sample_frame(), encoding, &mut out);
            let payload = if encoding == Encoding::Json {
                &out[..out.len() - 1]
            } else {
                &out[4..]
            };
            assert_eq!(
                decode_server(payload, encoding).unwrap(),
                ServerMessage::Frame {
                    frame: sample_frame()
                }
            );
            if encoding == Encoding::Json {
                // The general path reads the same bytes the same way.
                let general: ServerMessage = serde_json::from_slice(payload).unwrap();
                assert_eq!(
                    general,
                    ServerMessage::Frame {
                        frame: sample_frame()
                    }
                );
            }
            let command = Command {
                direction_deg: 1.5,
                velocity_delta: -0.25,
                monotony: true,
            };
            for iteration in [None, Some(0), Some(u64::MAX)] {
                let mut out = Vec::new();
                encode_command(&command, iteration, encoding, &mut out);
                let payload = if encoding == Encoding::Json {
                    &out[..out.len() - 1]
                } else {
                    &out[4..]
                };
                let expected = ClientMessage::Command { command, iteration };
                assert_eq!(decode_client(payload, encoding).unwrap(), expected);
                if encoding == Encoding::Json {
                    let general: ClientMessage = serde_json::from_slice(payload).unwrap();
                    assert_eq!(general, expected);
                }
            }
        }
    }

    #[test]
    fn control_messages_travel_in_both_encodings() {
        let messages = [
            ServerMessage::Save {
                path: "/tmp/x.json".into(),
            },
            ServerMessage::Report,
            ServerMessage::Shutdown {
                reason: "done".into(),
            },
        ];
        for encoding in [Encoding::Json, Encoding::Binary] {
            for message in &messages {
                let mut out = Vec::new();
                encode_server(message, encoding, &mut out);
                let payload = if encoding == Encoding::Json {
                    &out[..out.len() - 1]
                } else {
                    &out[4..]
                };
                assert_eq!(&decode_server(payload, encoding).unwrap(), message);
            }
        }
    }

    #[test]
    fn garbage_is_an_error_not_a_panic() {
        assert!(decode_client(b"not json", Encoding::Json).is_err());
        assert!(decode_client(br#"{"type":"launch"}"#, Encoding::Json).is_err());
        assert!(
            decode_client(
                br#"{"type":"command","command":{"direction_deg":"x"}}"#,
                Encoding::Json
            )
            .is_err()
        );
        assert!(decode_client(&[], Encoding::Binary).is_err());
        // The fast path declines what it does not fully understand; the general path decides.
        assert!(
            decode_client(
                br#"{"type":"command","command":{"direction_deg":1,"velocity_delta":0},"iteration":-1}"#,
                Encoding::Json
            )
            .is_err()
        );
        assert!(decode_server(&[TAG_JSON, 0xff], Encoding::Binary).is_err());
        assert_eq!(excerpt(b"a\nb"), "a.b");
    }
}
