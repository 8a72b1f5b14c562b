//! A minimal protobuf wire-format writer and reader: varints, `fixed64` doubles,
//! length-delimited strings, packed arrays and nested messages — what the recorder's
//! messages use, and nothing more (see the `.proto` files in `proto/`).
//!
//! As proto3 encoders do, the writer leaves out a scalar field at its default (a `double`
//! whose bits are all zero, `0`, `false`, `""`) and an empty repeated field; every reader
//! takes the default back. NaN and `-0.0` are written.

/// Wire type of varints (`uint64`, `int64`, `int32`, `bool`, enums).
const VARINT: u8 = 0;
/// Wire type of `fixed64` and `double`.
const FIXED64: u8 = 1;
/// Wire type of strings, bytes, nested messages and packed arrays.
const LENGTH_DELIMITED: u8 = 2;
/// Wire type of `fixed32` and `float`.
const FIXED32: u8 = 5;

/// Bits of payload in one varint byte; the high bit says "more bytes follow".
const VARINT_BITS: u32 = 7;
/// The continuation bit of a varint byte.
const MORE: u8 = 0x80;

/// Appends protobuf fields to a buffer.
pub(crate) struct ProtoWriter<'a> {
    out: &'a mut Vec<u8>,
}

/// A message that writes itself as protobuf fields.
pub(crate) trait ProtoMessage {
    /// Appends the message's fields (without a length prefix).
    fn write_fields(&self, w: &mut ProtoWriter<'_>);
}

impl<'a> ProtoWriter<'a> {
    /// A writer appending to `out`.
    pub(crate) fn new(out: &'a mut Vec<u8>) -> Self {
        Self { out }
    }

    fn varint(&mut self, v: u64) {
        let (bytes, width) = varint_bytes(v);
        self.out.extend_from_slice(&bytes[..width]);
    }

    fn tag(&mut self, field: u32, wire_type: u8) {
        self.varint(u64::from(field << 3 | u32::from(wire_type)));
    }

    /// A `double` field (left out at `0.0`).
    pub(crate) fn double(&mut self, field: u32, v: f64) {
        if v.to_bits() == 0 {
            return;
        }
        self.tag(field, FIXED64);
        self.out.extend_from_slice(&v.to_le_bytes());
    }

    /// A `uint64` (or `uint32`) field (left out at 0).
    pub(crate) fn uint(&mut self, field: u32, v: u64) {
        if v == 0 {
            return;
        }
        self.tag(field, VARINT);
        self.varint(v);
    }

    /// A `bool` field (left out at `false`).
    pub(crate) fn boolean(&mut self, field: u32, v: bool) {
        self.uint(field, u64::from(v));
    }

    /// A `string` field (left out when empty).
    pub(crate) fn string(&mut self, field: u32, s: &str) {
        if s.is_empty() {
            return;
        }
        self.tag(field, LENGTH_DELIMITED);
        self.varint(s.len() as u64);
        self.out.extend_from_slice(s.as_bytes());
    }

    /// A packed `repeated double` field (left out when empty).
    pub(crate) fn doubles(&mut self, field: u32, values: impl ExactSizeIterator<Item = f64>) {
        if values.len() == 0 {
            return;
        }
        self.tag(field, LENGTH_DELIMITED);
        self.varint(8 * values.len() as u64);
        for v in values {
            self.out.extend_from_slice(&v.to_le_bytes());
        }
    }

    /// A packed `repeated bool` field (one byte each; left out when empty).
    pub(crate) fn booleans(&mut self, field: u32, values: impl ExactSizeIterator<Item = bool>) {
        if values.len() == 0 {
            return;
        }
        self.tag(field, LENGTH_DELIMITED);
        self.varint(values.len() as u64);
        self.out.extend(values.map(u8::from));
    }

    /// A packed `repeated uint64` field (left out when empty).
    pub(crate) fn uints(&mut self, field: u32, values: &[u64]) {
        if values.is_empty() {
            return;
        }
        // packed: the varints as one length-delimited field
        self.nested(field, |w| {
            for &v in values {
                w.varint(v);
            }
        });
    }

    /// A nested message field, written by `fields`.
    pub(crate) fn nested(&mut self, field: u32, fields: impl FnOnce(&mut ProtoWriter<'_>)) {
        self.tag(field, LENGTH_DELIMITED);
        // one byte reserved for the length, widened below if the message needs more
        let start = self.out.len();
        self.out.push(0);
        fields(&mut ProtoWriter::new(self.out));
        let len = self.out.len() - start - 1;
        if len < usize::from(MORE) {
            // the common case: the reserved byte is the whole length
            self.out[start] = len as u8;
            return;
        }
        let (prefix, width) = varint_bytes(len as u64);
        let extra = width - 1;
        self.out.resize(self.out.len() + extra, 0);
        self.out.copy_within(start + 1..start + 1 + len, start + 1 + extra);
        self.out[start..start + width].copy_from_slice(&prefix[..width]);
    }

    /// A nested message field holding `message`.
    pub(crate) fn message(&mut self, field: u32, message: &impl ProtoMessage) {
        self.nested(field, |w| message.write_fields(w));
    }

    /// An `[x, y, z]` as a nested `Vec3`/`Vector3` message (fields 1, 2, 3).
    pub(crate) fn vec3(&mut self, field: u32, v: &[f64; 3]) {
        self.nested(field, |w| {
            w.double(1, v[0]);
            w.double(2, v[1]);
            w.double(3, v[2]);
        });
    }
}

/// Longest varint of a `u64` [bytes].
const MAX_VARINT: usize = 10;

/// `v` as a varint: its bytes and how many of them are used.
fn varint_bytes(mut v: u64) -> ([u8; MAX_VARINT], usize) {
    let (mut bytes, mut width) = ([0; MAX_VARINT], 0);
    while v >= u64::from(MORE) {
        bytes[width] = (v as u8) | MORE;
        v >>= VARINT_BITS;
        width += 1;
    }
    bytes[width] = v as u8;
    (bytes, width + 1)
}

/// The value of one field as the wire carries it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Wire<'a> {
    /// a varint
    Varint(u64),
    /// eight bytes (a `double` or `fixed64`)
    Fixed64(u64),
    /// a string, bytes, nested message or packed array
    Bytes(&'a [u8]),
    /// four bytes (a `float` or `fixed32`)
    Fixed32(u32),
}

impl<'a> Wire<'a> {
    /// The field as a `double` (NaN when it is not one).
    pub(crate) fn double(self) -> f64 {
        match self {
            Wire::Fixed64(bits) => f64::from_bits(bits),
            _ => f64::NAN,
        }
    }

    /// The field as an unsigned integer (0 when it is not one).
    pub(crate) fn uint(self) -> u64 {
        match self {
            Wire::Varint(v) => v,
            _ => 0,
        }
    }

    /// The field's bytes (empty when it has none).
    pub(crate) fn bytes(self) -> &'a [u8] {
        match self {
            Wire::Bytes(b) => b,
            _ => &[],
        }
    }

    /// Appends the values of a `repeated double`, packed or not.
    pub(crate) fn push_doubles(self, out: &mut Vec<f64>) -> Result<(), String> {
        match self {
            Wire::Fixed64(bits) => out.push(f64::from_bits(bits)),
            Wire::Bytes(b) if b.len() % 8 == 0 => {
                out.extend(b.chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().unwrap_or_default())));
            }
            _ => return Err("a repeated double of the wrong wire type or length".into()),
        }
        Ok(())
    }

    /// Appends the values of a `repeated uint64` or `repeated bool`, packed or not.
    pub(crate) fn push_uints(self, out: &mut Vec<u64>) -> Result<(), String> {
        match self {
            Wire::Varint(v) => out.push(v),
            Wire::Bytes(mut b) => {
                while !b.is_empty() {
                    out.push(read_varint(&mut b)?);
                }
            }
            _ => return Err("a repeated integer of the wrong wire type".into()),
        }
        Ok(())
    }
}

fn read_varint(data: &mut &[u8]) -> Result<u64, String> {
    let mut value = 0u64;
    for shift in (0..u64::BITS).step_by(VARINT_BITS as usize) {
        let (&byte, rest) = data.split_first().ok_or("a varint runs past the end")?;
        *data = rest;
        value |= u64::from(byte & !MORE) << shift;
        if byte & MORE == 0 {
            return Ok(value);
        }
    }
    Err("a varint longer than ten bytes".into())
}

fn take<'a>(data: &mut &'a [u8], n: usize) -> Result<&'a [u8], String> {
    if data.len() < n {
        return Err(format!("a field of {n} bytes runs past the end"));
    }
    let (head, rest) = data.split_at(n);
    *data = rest;
    Ok(head)
}

/// The fields of a message, in wire order: `(field number, value)`.
pub(crate) fn fields(mut data: &[u8]) -> impl Iterator<Item = Result<(u32, Wire<'_>), String>> {
    core::iter::from_fn(move || {
        if data.is_empty() {
            return None;
        }
        Some(next_field(&mut data))
    })
}

fn next_field<'a>(data: &mut &'a [u8]) -> Result<(u32, Wire<'a>), String> {
    let key = read_varint(data)?;
    let field = u32::try_from(key >> 3).map_err(|_| "a field number beyond 32 bits")?;
    let value = match (key & 0x7) as u8 {
        VARINT => Wire::Varint(read_varint(data)?),
        FIXED64 => Wire::Fixed64(u64::from_le_bytes(take(data, 8)?.try_into().unwrap_or_default())),
        LENGTH_DELIMITED => {
            let len = usize::try_from(read_varint(data)?).map_err(|_| "a length beyond the address space")?;
            Wire::Bytes(take(data, len)?)
        }
        FIXED32 => Wire::Fixed32(u32::from_le_bytes(take(data, 4)?.try_into().unwrap_or_default())),
        other => return Err(format!("wire type {other} (groups) is not supported")),
    };
    Ok((field, value))
}

/// A nested `Vec3` message as `[x, y, z]` (absent fields are 0, as protobuf defines).
pub(crate) fn read_vec3(data: &[u8]) -> Result<[f64; 3], String> {
    let mut v = [0.0; 3];
    for field in fields(data) {
        let (number, value) = field?;
        if let Some(slot) = (number as usize).checked_sub(1).and_then(|k| v.get_mut(k)) {
            *slot = value.double();
        }
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn varints_and_doubles_round_trip() {
        let mut out = Vec::new();
        let mut w = ProtoWriter::new(&mut out);
        w.uint(1, 300);
        w.double(2, -1.5);
        w.string(3, "agent/7");
        w.uint(4, u64::MAX);
        // defaults are left out
        w.double(5, 0.0);
        w.uint(6, 0);
        w.boolean(7, false);
        w.string(8, "");
        w.doubles(9, [].into_iter());
        // the protobuf spec's example: field 1 = 150 is 08 96 01
        let mut spec = Vec::new();
        ProtoWriter::new(&mut spec).uint(1, 150);
        assert_eq!(spec, [0x08, 0x96, 0x01]);
        let read: Vec<_> = fields(&out).collect::<Result<_, _>>().expect("valid");
        assert_eq!(
            read,
            [
                (1, Wire::Varint(300)),
                (2, Wire::Fixed64((-1.5f64).to_bits())),
                (3, Wire::Bytes(b"agent/7")),
                (4, Wire::Varint(u64::MAX))
            ]
        );
    }

    #[test]
    fn nested_messages_longer_than_127_bytes_get_a_wider_length() {
        for rows in [1, 5, 20, 2000] {
            let mut out = Vec::new();
            let mut w = ProtoWriter::new(&mut out);
            w.nested(7, |w| {
                for k in 0..rows {
                    w.vec3(2, &[k as f64, 0.5, f64::NAN]);
                }
            });
            w.uint(8, 1);
            let read: Vec<_> = fields(&out).collect::<Result<_, _>>().expect("valid");
            assert_eq!(read.len(), 2);
            assert_eq!(read[1], (8, Wire::Varint(1)));
            let inner: Vec<_> = fields(read[0].1.bytes()).collect::<Result<_, _>>().expect("valid");
            assert_eq!(inner.len(), rows);
            let last = read_vec3(inner[rows - 1].1.bytes()).expect("a Vec3");
            assert_eq!(last[..2], [(rows - 1) as f64, 0.5]);
            assert!(last[2].is_nan());
        }
    }

    #[test]
    fn packed_arrays_read_back_and_truncated_input_is_an_error() {
        let mut out = Vec::new();
        let mut w = ProtoWriter::new(&mut out);
        w.doubles(1, [1.0, f64::INFINITY].into_iter());
        w.booleans(2, [true, false, true].into_iter());
        w.uints(3, &[0, 1, 1 << 40]);
        let read: Vec<_> = fields(&out).collect::<Result<_, _>>().expect("valid");
        let mut doubles = Vec::new();
        read[0].1.push_doubles(&mut doubles).expect("doubles");
        assert_eq!(doubles, [1.0, f64::INFINITY]);
        let (mut flags, mut ints) = (Vec::new(), Vec::new());
        read[1].1.push_uints(&mut flags).expect("bools");
        read[2].1.push_uints(&mut ints).expect("uints");
        assert_eq!((flags, ints), (vec![1, 0, 1], vec![0, 1, 1 << 40]));
        assert!(fields(&out[..out.len() - 1]).any(|f| f.is_err()));
    }
}
