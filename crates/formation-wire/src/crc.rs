//! CRC-16/CCITT-FALSE (polynomial 0x1021, initial value 0xFFFF, no reflection): the check
//! value of every frame.

/// The generator polynomial `x^16 + x^12 + x^5 + 1`.
const POLY: u16 = 0x1021;
/// The register's initial value.
const INIT: u16 = 0xFFFF;

/// CRC-16/CCITT-FALSE of `data` (`crc16(b"123456789") == 0x29B1`).
pub fn crc16(data: &[u8]) -> u16 {
    let mut crc = INIT;
    for &b in data {
        crc ^= u16::from(b) << 8;
        for _ in 0..8 {
            crc = if crc & 0x8000 != 0 { (crc << 1) ^ POLY } else { crc << 1 };
        }
    }
    crc
}

#[cfg(test)]
mod tests {
    use super::crc16;

    #[test]
    fn check_value() {
        assert_eq!(crc16(b"123456789"), 0x29B1);
    }
}
