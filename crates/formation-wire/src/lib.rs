//! The serial wire format between the simulator and the firmware image (docs/embedded.md,
//! "Wire format"): fixed little-endian frames with a CRC-16, for P0's
//! `CollisionFreeFormation<f32>`. `no_std`, no allocation, no panic path: every read and
//! write is bounds-checked by `get`, and a short buffer gives `None`.
//!
//! A frame is `SYNC (2 B) | kind (1 B) | length (u16) | payload | CRC-16 (u16)`, the CRC
//! (CCITT-FALSE) over kind, length and payload.
#![no_std]

mod bytes;
mod crc;
mod frame;
mod messages;
mod server;

pub use bytes::{Reader, Writer};
pub use crc::crc16;
pub use frame::{Deframer, FRAME_OVERHEAD, MAX_PAYLOAD, SYNC, encode_frame};

/// The largest frame [bytes].
pub const MAX_FRAME: usize = MAX_PAYLOAD + FRAME_OVERHEAD;
pub use messages::{
    Boot, Configure, Fault, Kind, MAX_DRONES, MAX_NEIGHBOURS, TickRequest, decode_command, decode_configure,
    decode_tick, encode_command, encode_configure, encode_tick,
};
pub use server::Server;
