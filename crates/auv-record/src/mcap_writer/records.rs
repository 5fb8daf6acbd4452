//! The record encoding of the MCAP specification: opcodes, little-endian fields, and records
//! framed by their opcode and length.

/// Record opcodes of the MCAP specification.
pub(super) mod op {
    pub const HEADER: u8 = 0x01;
    pub const FOOTER: u8 = 0x02;
    pub const SCHEMA: u8 = 0x03;
    pub const CHANNEL: u8 = 0x04;
    pub const MESSAGE: u8 = 0x05;
    pub const CHUNK: u8 = 0x06;
    pub const MESSAGE_INDEX: u8 = 0x07;
    pub const CHUNK_INDEX: u8 = 0x08;
    pub const ATTACHMENT: u8 = 0x09;
    pub const ATTACHMENT_INDEX: u8 = 0x0A;
    pub const STATISTICS: u8 = 0x0B;
    pub const METADATA: u8 = 0x0C;
    pub const METADATA_INDEX: u8 = 0x0D;
    pub const SUMMARY_OFFSET: u8 = 0x0E;
    pub const DATA_END: u8 = 0x0F;
}

/// Little-endian encoding of the specification's field types into a byte buffer.
pub(super) trait Put {
    fn u8(&mut self, v: u8);
    fn u16(&mut self, v: u16);
    fn u32(&mut self, v: u32);
    fn u64(&mut self, v: u64);
    /// A `u32` length, then the bytes.
    fn bytes32(&mut self, v: &[u8]);
    fn string(&mut self, v: &str) {
        self.bytes32(v.as_bytes());
    }
}

impl Put for Vec<u8> {
    fn u8(&mut self, v: u8) {
        self.push(v);
    }
    fn u16(&mut self, v: u16) {
        self.extend_from_slice(&v.to_le_bytes());
    }
    fn u32(&mut self, v: u32) {
        self.extend_from_slice(&v.to_le_bytes());
    }
    fn u64(&mut self, v: u64) {
        self.extend_from_slice(&v.to_le_bytes());
    }
    fn bytes32(&mut self, v: &[u8]) {
        self.u32(len32(v.len()));
        self.extend_from_slice(v);
    }
}

/// A length as the specification's `u32` (saturating: no recorded string comes near 4 GiB).
pub(super) fn len32(n: usize) -> u32 {
    u32::try_from(n).unwrap_or(u32::MAX)
}

/// Appends a map, prefixed by its byte length: `entry` writes one entry.
pub(super) fn put_map<T>(
    buf: &mut Vec<u8>,
    items: impl IntoIterator<Item = T>,
    entry: impl Fn(&mut Vec<u8>, T),
) {
    let at = buf.len();
    buf.u32(0);
    for item in items {
        entry(buf, item);
    }
    let len = len32(buf.len() - at - 4);
    buf[at..at + 4].copy_from_slice(&len.to_le_bytes());
}

/// Builds a record in `buf` (cleared): opcode, a length patched after `body` wrote the rest.
pub(super) fn record(buf: &mut Vec<u8>, opcode: u8, body: impl FnOnce(&mut Vec<u8>)) {
    buf.clear();
    buf.u8(opcode);
    buf.u64(0);
    body(buf);
    let len = (buf.len() - 9) as u64;
    buf[1..9].copy_from_slice(&len.to_le_bytes());
}
