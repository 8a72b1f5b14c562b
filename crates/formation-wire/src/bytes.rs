//! Little-endian fields in and out of a byte buffer, every access bounds-checked.

use formation_core::Vec3;

/// Writes little-endian fields into a buffer; a field that does not fit marks it full.
pub struct Writer<'a> {
    buf: &'a mut [u8],
    len: usize,
    overflow: bool,
}

impl<'a> Writer<'a> {
    /// A writer at the start of `buf`.
    pub fn new(buf: &'a mut [u8]) -> Self {
        Self { buf, len: 0, overflow: false }
    }

    /// Appends raw bytes.
    pub fn bytes(&mut self, data: &[u8]) {
        match self.buf.get_mut(self.len..self.len + data.len()) {
            Some(dst) => {
                dst.copy_from_slice(data);
                self.len += data.len();
            }
            None => self.overflow = true,
        }
    }

    /// Appends one byte.
    pub fn u8(&mut self, v: u8) {
        self.bytes(&[v]);
    }

    /// Appends a `u16`.
    pub fn u16(&mut self, v: u16) {
        self.bytes(&v.to_le_bytes());
    }

    /// Appends a `u32`.
    pub fn u32(&mut self, v: u32) {
        self.bytes(&v.to_le_bytes());
    }

    /// Appends an `f32` (its IEEE 754 bits).
    pub fn f32(&mut self, v: f32) {
        self.bytes(&v.to_bits().to_le_bytes());
    }

    /// Appends `x, y, z`.
    pub fn vec3(&mut self, v: &Vec3<f32>) {
        self.f32(v.x);
        self.f32(v.y);
        self.f32(v.z);
    }

    /// The bytes written, or `None` if one did not fit.
    pub fn finish(self) -> Option<usize> {
        if self.overflow { None } else { Some(self.len) }
    }
}

/// Reads little-endian fields from a buffer; `None` past its end.
pub struct Reader<'a> {
    buf: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    /// A reader at the start of `buf`.
    pub fn new(buf: &'a [u8]) -> Self {
        Self { buf, pos: 0 }
    }

    fn take<const N: usize>(&mut self) -> Option<[u8; N]> {
        let s = self.buf.get(self.pos..self.pos + N)?;
        self.pos += N;
        s.try_into().ok()
    }

    /// One byte.
    pub fn u8(&mut self) -> Option<u8> {
        self.take::<1>().map(|b| b[0])
    }

    /// A `u16`.
    pub fn u16(&mut self) -> Option<u16> {
        self.take().map(u16::from_le_bytes)
    }

    /// A `u32`.
    pub fn u32(&mut self) -> Option<u32> {
        self.take().map(u32::from_le_bytes)
    }

    /// An `f32`.
    pub fn f32(&mut self) -> Option<f32> {
        self.take().map(|b| f32::from_bits(u32::from_le_bytes(b)))
    }

    /// `x, y, z`.
    pub fn vec3(&mut self) -> Option<Vec3<f32>> {
        Some(Vec3::new(self.f32()?, self.f32()?, self.f32()?))
    }

    /// Whether every byte was read (a payload of the wrong length is refused).
    pub fn at_end(&self) -> bool {
        self.pos == self.buf.len()
    }
}
