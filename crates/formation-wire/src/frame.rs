//! Framing: `SYNC | kind | length (u16) | payload | CRC-16 (u16)`, and a byte-at-a-time
//! receiver that finds frames in a stream and drops the ones whose CRC fails.

use crate::crc::crc16;

/// The two bytes every frame starts with.
pub const SYNC: [u8; 2] = [0xA5, 0x5A];
/// The largest payload a frame carries [bytes] (a tick with `MAX_NEIGHBOURS` of each kind fits).
pub const MAX_PAYLOAD: usize = 2048;
/// Sync, kind, length and CRC [bytes].
pub const FRAME_OVERHEAD: usize = 7;
/// Kind and length [bytes].
const HEADER: usize = 3;
/// The CRC [bytes].
const CRC_LEN: usize = 2;
/// Where the payload starts in an encoded frame.
pub(crate) const PAYLOAD_AT: usize = SYNC.len() + HEADER;

/// Seals a frame whose payload of `payload_len` bytes is already at `out[PAYLOAD_AT..]`:
/// writes sync, kind, length and CRC; the frame's length, or `None` if it does not fit.
pub(crate) fn seal(kind: u8, out: &mut [u8], payload_len: usize) -> Option<usize> {
    let len = u16::try_from(payload_len).ok().filter(|&n| usize::from(n) <= MAX_PAYLOAD)?;
    let end = PAYLOAD_AT + payload_len;
    out.get_mut(..PAYLOAD_AT)?.copy_from_slice(&[SYNC[0], SYNC[1], kind, len.to_le_bytes()[0], len.to_le_bytes()[1]]);
    let crc = crc16(out.get(SYNC.len()..end)?);
    out.get_mut(end..end + CRC_LEN)?.copy_from_slice(&crc.to_le_bytes());
    Some(end + CRC_LEN)
}

/// A whole frame of `kind` carrying `payload` into `out`; its length, or `None` if it does not fit.
pub fn encode_frame(kind: u8, payload: &[u8], out: &mut [u8]) -> Option<usize> {
    out.get_mut(PAYLOAD_AT..PAYLOAD_AT + payload.len())?.copy_from_slice(payload);
    seal(kind, out, payload.len())
}

/// Finds frames in a byte stream, one byte at a time.
pub struct Deframer {
    buf: [u8; HEADER + MAX_PAYLOAD + CRC_LEN],
    fill: usize,
    synced: usize,
    ready: usize,
}

impl Default for Deframer {
    fn default() -> Self {
        Self::new()
    }
}

impl Deframer {
    /// A receiver waiting for the first sync byte.
    pub const fn new() -> Self {
        Self { buf: [0; HEADER + MAX_PAYLOAD + CRC_LEN], fill: 0, synced: 0, ready: 0 }
    }

    /// Takes one byte; true when it completed a frame whose CRC holds ([`Self::frame`] has it).
    /// A frame whose length is too large or whose CRC fails is dropped and the search restarts.
    pub fn push(&mut self, byte: u8) -> bool {
        if self.synced < SYNC.len() {
            self.synced = match SYNC.get(self.synced) {
                Some(&s) if s == byte => self.synced + 1,
                _ => usize::from(byte == SYNC[0]),
            };
            return false;
        }
        let Some(slot) = self.buf.get_mut(self.fill) else {
            self.restart();
            return false;
        };
        *slot = byte;
        self.fill += 1;
        if self.fill < HEADER {
            return false;
        }
        let len = usize::from(u16::from_le_bytes([self.buf[1], self.buf[2]]));
        if len > MAX_PAYLOAD {
            self.restart();
            return false;
        }
        if self.fill < HEADER + len + CRC_LEN {
            return false;
        }
        self.restart();
        let (Some(body), Some(crc)) =
            (self.buf.get(..HEADER + len), self.buf.get(HEADER + len..HEADER + len + CRC_LEN))
        else {
            return false;
        };
        if crc16(body).to_le_bytes() == crc {
            self.ready = len;
            true
        } else {
            false
        }
    }

    fn restart(&mut self) {
        self.fill = 0;
        self.synced = 0;
    }

    /// The kind and payload of the frame [`Self::push`] last completed.
    pub fn frame(&self) -> (u8, &[u8]) {
        (self.buf[0], self.buf.get(HEADER..HEADER + self.ready).unwrap_or(&[]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_frame_survives_noise_before_it_and_a_corrupted_one_is_dropped() {
        let mut out = [0u8; 64];
        let n = encode_frame(7, &[1, 2, 3], &mut out).expect("fits");
        let mut d = Deframer::new();
        let noise = [0xA5u8, 0x00, 0x5A, 0xA5];
        let complete: usize = noise.iter().chain(&out[..n]).map(|&b| usize::from(d.push(b))).sum();
        assert_eq!(complete, 1);
        assert_eq!(d.frame(), (7, &[1u8, 2, 3][..]));
        let mut bad = out;
        bad[6] ^= 1;
        assert!(!bad[..n].iter().any(|&b| d.push(b)));
    }
}
