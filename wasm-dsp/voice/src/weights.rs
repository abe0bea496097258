//! Versioned binary weights format (`.vxw`), documented in `docs/weights-format.md`.
//!
//! Little-endian throughout:
//! ```text
//! 0   4  magic "VOXW"
//! 4   2  u16 version (1)
//! 6   2  u16 set count N (1..=255)
//! 8   2  u16 inputs (20)      10  2  u16 hidden (20)     12  2  u16 outputs (13)
//! 14  2  u16 key shapes (6)   16  2  u16 LPC order (16)  18  2  u16 frame length (512)
//! 20  f32[6*13] key shapes a, i, u, e, o, closed (mm) the sets were trained on
//! then N sets, each: u8[16] label, f32 in_mean[20], in_scale[20], w1[20*20], b1[20],
//!                    w2[13*20], b2[13], out_scale[13], out_offset[13]
//! end u32 CRC-32 (IEEE) of every byte before it
//! ```

use crate::consts::{
    CEPSTRUM_LEN as NI, FRAME_LEN, HIDDEN_LEN as NH, KEY_COUNT, LPC_ORDER, MOUTH_LEN as NO,
};
use crate::error::VoiceError;
use crate::mlp::Net;
use alloc::vec;
use alloc::vec::Vec;

/// Magic bytes at offset 0.
pub const MAGIC: [u8; 4] = *b"VOXW";
/// The only version this build reads and writes.
pub const VERSION: u16 = 1;
/// Header bytes before the key shapes.
pub const HEADER_LEN: usize = 20;
/// Bytes of the key-shape table.
pub const KEYS_LEN: usize = KEY_COUNT * NO * 4;
/// Bytes of one weight set.
pub const SET_LEN: usize = 16 + 4 * (NI + NI + NH * NI + NH + NO * NH + NO + NO + NO);

/// A loaded weights file: the key shapes and one or more weight sets.
#[derive(Debug, Clone, PartialEq)]
pub struct Bank {
    /// Key shapes a, i, u, e, o, closed in mm.
    pub keys: [[f32; NO]; KEY_COUNT],
    /// Weight sets; index 0 is the default (the generic set in the shipped bank).
    pub sets: Vec<Net>,
}

/// CRC-32 (IEEE 802.3, reflected, as zlib's `crc32`).
pub fn crc32(data: &[u8]) -> u32 {
    let mut table = [0u32; 256];
    for (i, t) in table.iter_mut().enumerate() {
        let mut c = i as u32;
        for _ in 0..8 {
            c = if c & 1 != 0 {
                0xEDB8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
        }
        *t = c;
    }
    let mut crc = 0xFFFF_FFFFu32;
    for &b in data {
        crc = table[((crc ^ b as u32) & 0xff) as usize] ^ (crc >> 8);
    }
    crc ^ 0xFFFF_FFFF
}

/// Reads little-endian f32s at a cursor (shared with the speaker model's format).
pub(crate) struct Reader<'a> {
    pub(crate) d: &'a [u8],
    pub(crate) p: usize,
}

/// The checks every VOXW version starts with: header length, magic, then `version`.
pub(crate) fn check_header(d: &[u8], version: u16) -> Result<(), VoiceError> {
    if d.len() < HEADER_LEN {
        return Err(VoiceError::WeightsTooShort.with_detail(HEADER_LEN as u32, d.len() as u32));
    }
    if d[0..4] != MAGIC {
        return Err(VoiceError::WeightsMagic);
    }
    let got = u16_at(d, 4);
    if got != version {
        return Err(VoiceError::WeightsVersion.with_detail(version as u32, got as u32));
    }
    Ok(())
}

/// The checks every VOXW version ends with: exact length `len` and the CRC-32 trailer.
pub(crate) fn check_length_and_crc(d: &[u8], len: usize) -> Result<(), VoiceError> {
    if d.len() != len {
        return Err(VoiceError::WeightsLength.with_detail(len as u32, d.len() as u32));
    }
    let stored = u32::from_le_bytes([d[len - 4], d[len - 3], d[len - 2], d[len - 1]]);
    if crc32(&d[..len - 4]) != stored {
        return Err(VoiceError::WeightsChecksum);
    }
    Ok(())
}

impl Reader<'_> {
    /// Fills `out` with little-endian f32s; the caller has checked the total length.
    #[inline(never)]
    pub(crate) fn read_into(&mut self, out: &mut [f32]) -> Result<(), VoiceError> {
        for o in out.iter_mut() {
            let b = [
                self.d[self.p],
                self.d[self.p + 1],
                self.d[self.p + 2],
                self.d[self.p + 3],
            ];
            self.p += 4;
            let v = f32::from_le_bytes(b);
            if !v.is_finite() {
                return Err(VoiceError::WeightsNonFinite);
            }
            *o = v;
        }
        Ok(())
    }
}

/// Writes bytes at a cursor into a buffer sized in advance (no growth code: smaller wasm).
struct Writer {
    d: Vec<u8>,
    p: usize,
}

impl Writer {
    #[inline(never)]
    fn bytes(&mut self, b: &[u8]) {
        self.d[self.p..self.p + b.len()].copy_from_slice(b);
        self.p += b.len();
    }

    #[inline(never)]
    fn f32s(&mut self, xs: &[f32]) {
        for x in xs {
            self.bytes(&x.to_le_bytes());
        }
    }
}

impl Net {
    /// Every float field in file order, mutable.
    fn fields_mut(&mut self) -> [&mut [f32]; 8] {
        [
            &mut self.in_mean,
            &mut self.in_scale,
            self.w1.as_flattened_mut(),
            &mut self.b1,
            self.w2.as_flattened_mut(),
            &mut self.b2,
            &mut self.out_scale,
            &mut self.out_offset,
        ]
    }

    /// Every float field in file order.
    fn fields(&self) -> [&[f32]; 8] {
        [
            &self.in_mean,
            &self.in_scale,
            self.w1.as_flattened(),
            &self.b1,
            self.w2.as_flattened(),
            &self.b2,
            &self.out_scale,
            &self.out_offset,
        ]
    }
}

fn u16_at(d: &[u8], p: usize) -> u16 {
    u16::from_le_bytes([d[p], d[p + 1]])
}

/// Byte length of a file holding `count` sets.
pub fn file_len(count: usize) -> usize {
    HEADER_LEN + KEYS_LEN + count * SET_LEN + 4
}

impl Bank {
    /// Parses and validates a weights file. Checks, in order: length of the header, magic,
    /// version, shapes, count, total length, CRC-32, finiteness of every float.
    pub fn parse(d: &[u8]) -> Result<Bank, VoiceError> {
        check_header(d, VERSION)?;
        let count = u16_at(d, 6) as usize;
        let shape = [
            u16_at(d, 8),
            u16_at(d, 10),
            u16_at(d, 12),
            u16_at(d, 14),
            u16_at(d, 16),
            u16_at(d, 18),
        ];
        let want = [
            NI as u16,
            NH as u16,
            NO as u16,
            KEY_COUNT as u16,
            LPC_ORDER as u16,
            FRAME_LEN as u16,
        ];
        if let Some(i) = (0..6).find(|&i| shape[i] != want[i]) {
            return Err(VoiceError::WeightsShape.with_detail(want[i] as u32, shape[i] as u32));
        }
        if count == 0 || count > 255 {
            return Err(VoiceError::WeightsCount.with_detail(255, count as u32));
        }
        check_length_and_crc(d, file_len(count))?;
        let mut r = Reader { d, p: HEADER_LEN };
        let mut keys = [[0.0f32; NO]; KEY_COUNT];
        r.read_into(keys.as_flattened_mut())?;
        let mut sets = Vec::with_capacity(count);
        for _ in 0..count {
            let mut n = Net::zeroed("");
            n.label.copy_from_slice(&d[r.p..r.p + 16]);
            r.p += 16;
            for f in n.fields_mut() {
                r.read_into(f)?;
            }
            sets.push(n);
        }
        Ok(Bank { keys, sets })
    }

    /// Serialises the bank (inverse of [`Bank::parse`]).
    pub fn to_bytes(&self) -> Vec<u8> {
        let len = file_len(self.sets.len());
        let mut w = Writer {
            d: vec![0u8; len],
            p: 0,
        };
        w.bytes(&MAGIC);
        for v in [
            VERSION,
            self.sets.len() as u16,
            NI as u16,
            NH as u16,
            NO as u16,
            KEY_COUNT as u16,
            LPC_ORDER as u16,
            FRAME_LEN as u16,
        ] {
            w.bytes(&v.to_le_bytes());
        }
        w.f32s(self.keys.as_flattened());
        for n in &self.sets {
            w.bytes(&n.label);
            for f in n.fields() {
                w.f32s(f);
            }
        }
        let c = crc32(&w.d[..len - 4]);
        w.bytes(&c.to_le_bytes());
        w.d
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Bank {
        let mut a = Net::zeroed("generic");
        a.w1[3][4] = 0.5;
        a.out_offset[2] = -7.25;
        let mut b = Net::zeroed("pols-m01");
        b.b2[12] = 1.5;
        let mut keys = [[0.0; NO]; KEY_COUNT];
        keys[0][0] = 3.0;
        Bank {
            keys,
            sets: vec![a, b],
        }
    }

    fn reseal(d: &mut [u8]) {
        let n = d.len();
        let c = crc32(&d[..n - 4]);
        d[n - 4..].copy_from_slice(&c.to_le_bytes());
    }

    #[test]
    fn crc32_known_value() {
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
    }

    #[test]
    fn round_trip() {
        let b = sample();
        let d = b.to_bytes();
        assert_eq!(d.len(), file_len(2));
        assert_eq!(Bank::parse(&d).unwrap(), b);
    }

    #[test]
    fn malformed_files_give_typed_errors() {
        let good = sample().to_bytes();
        assert_eq!(Bank::parse(&good[..10]), Err(VoiceError::WeightsTooShort));
        assert_eq!(Bank::parse(&[]), Err(VoiceError::WeightsTooShort));
        let mut d = good.clone();
        d[0] = b'X';
        assert_eq!(Bank::parse(&d), Err(VoiceError::WeightsMagic));
        let mut d = good.clone();
        d[4] = 2;
        assert_eq!(Bank::parse(&d), Err(VoiceError::WeightsVersion));
        assert_eq!(crate::error::last_detail(), (1, 2));
        for off in [8usize, 10, 12, 14, 16, 18] {
            let mut d = good.clone();
            d[off] ^= 1;
            assert_eq!(
                Bank::parse(&d),
                Err(VoiceError::WeightsShape),
                "offset {off}"
            );
        }
        let mut d = good.clone();
        d[6] = 0;
        assert_eq!(Bank::parse(&d), Err(VoiceError::WeightsCount));
        let mut d = good.clone();
        d[6] = 3;
        assert_eq!(Bank::parse(&d), Err(VoiceError::WeightsLength));
        assert_eq!(
            Bank::parse(&good[..good.len() - 1]),
            Err(VoiceError::WeightsLength)
        );
        let mut d = good.clone();
        d[HEADER_LEN + 5] ^= 0x40;
        assert_eq!(Bank::parse(&d), Err(VoiceError::WeightsChecksum));
        let mut d = good.clone();
        let p = HEADER_LEN + KEYS_LEN + 16 + 4 * 7;
        d[p..p + 4].copy_from_slice(&f32::NAN.to_le_bytes());
        reseal(&mut d);
        assert_eq!(Bank::parse(&d), Err(VoiceError::WeightsNonFinite));
        let mut d = good.clone();
        d[p..p + 4].copy_from_slice(&f32::INFINITY.to_le_bytes());
        reseal(&mut d);
        assert_eq!(Bank::parse(&d), Err(VoiceError::WeightsNonFinite));
    }

    #[test]
    fn every_truncation_is_rejected_without_panic() {
        let good = sample().to_bytes();
        for n in 0..good.len() {
            assert!(Bank::parse(&good[..n]).is_err(), "length {n}");
        }
    }
}
