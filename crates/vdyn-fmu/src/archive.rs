//! A ZIP archive (PKWARE APPNOTE 6.3: local file headers, deflated data, the central directory
//! and its end record), the container of an FMU (FMI 2.0 §2.3).

use std::io::Write;

/// One file of the archive: its path inside it (`/`-separated) and its bytes.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// The path inside the archive (`binaries/linux64/vdyn_fmu.so`).
    pub path: String,
    /// The contents.
    pub data: Vec<u8>,
}

fn u16le(out: &mut Vec<u8>, v: u16) {
    out.extend_from_slice(&v.to_le_bytes());
}

fn u32le(out: &mut Vec<u8>, v: u32) {
    out.extend_from_slice(&v.to_le_bytes());
}

/// The archive of `entries`, each deflated; sizes beyond 4 GiB (ZIP64) are an error.
///
/// # Errors
///
/// A file or archive too large for a plain ZIP, or a compression error.
pub fn zip(entries: &[Entry]) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    let mut central = Vec::new();
    // 1980-01-01 00:00 in DOS time: a fixed date, so that the same FMU is the same bytes.
    let (time, date) = (0u16, (1 << 5) | 1);
    for e in entries {
        let mut enc = flate2::write::DeflateEncoder::new(Vec::new(), flate2::Compression::default());
        enc.write_all(&e.data).map_err(|err| format!("deflating `{}`: {err}", e.path))?;
        let packed = enc.finish().map_err(|err| format!("deflating `{}`: {err}", e.path))?;
        let crc = crc32fast::hash(&e.data);
        let too_big = || format!("`{}` is too large for an FMU archive (4 GiB)", e.path);
        let (size, csize) = (
            u32::try_from(e.data.len()).map_err(|_| too_big())?,
            u32::try_from(packed.len()).map_err(|_| too_big())?,
        );
        let offset = u32::try_from(out.len()).map_err(|_| too_big())?;
        let name = e.path.as_bytes();
        let name_len = u16::try_from(name.len()).map_err(|_| format!("path `{}` is too long", e.path))?;
        // Local file header.
        u32le(&mut out, 0x0403_4b50);
        u16le(&mut out, 20); // version needed: 2.0 (deflate)
        u16le(&mut out, 0x0800); // flags: UTF-8 names
        u16le(&mut out, 8); // deflate
        u16le(&mut out, time);
        u16le(&mut out, date);
        u32le(&mut out, crc);
        u32le(&mut out, csize);
        u32le(&mut out, size);
        u16le(&mut out, name_len);
        u16le(&mut out, 0);
        out.extend_from_slice(name);
        out.extend_from_slice(&packed);
        // Its central directory record.
        u32le(&mut central, 0x0201_4b50);
        u16le(&mut central, (3 << 8) | 20); // made by: Unix, 2.0
        u16le(&mut central, 20);
        u16le(&mut central, 0x0800);
        u16le(&mut central, 8);
        u16le(&mut central, time);
        u16le(&mut central, date);
        u32le(&mut central, crc);
        u32le(&mut central, csize);
        u32le(&mut central, size);
        u16le(&mut central, name_len);
        u16le(&mut central, 0); // extra
        u16le(&mut central, 0); // comment
        u16le(&mut central, 0); // disk
        u16le(&mut central, 0); // internal attributes
        u32le(&mut central, 0o100644 << 16); // external: a regular file, rw-r--r--
        u32le(&mut central, offset);
        central.extend_from_slice(name);
    }
    let count = u16::try_from(entries.len()).map_err(|_| "too many files for an FMU archive".to_string())?;
    let cd_offset =
        u32::try_from(out.len()).map_err(|_| "the FMU archive is too large (4 GiB)".to_string())?;
    let cd_size =
        u32::try_from(central.len()).map_err(|_| "the FMU archive is too large (4 GiB)".to_string())?;
    out.extend_from_slice(&central);
    u32le(&mut out, 0x0605_4b50);
    u16le(&mut out, 0);
    u16le(&mut out, 0);
    u16le(&mut out, count);
    u16le(&mut out, count);
    u32le(&mut out, cd_size);
    u32le(&mut out, cd_offset);
    u16le(&mut out, 0);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_archive_inflates_back_and_carries_the_standard_crc() {
        let data: Vec<u8> = (0..5000u32).map(|i| (i * 7 % 251) as u8).collect();
        let z = zip(&[
            Entry { path: "a/b.txt".into(), data: data.clone() },
            Entry { path: "c".into(), data: vec![] },
        ])
        .unwrap();
        // The check value of CRC-32 (ISO-HDLC) for "123456789" is 0xCBF43926.
        assert_eq!(crc32fast::hash(b"123456789"), 0xCBF4_3926);
        assert_eq!(&z[..4], b"PK\x03\x04");
        let csize = u32::from_le_bytes(z[18..22].try_into().unwrap()) as usize;
        let name_len = u16::from_le_bytes(z[26..28].try_into().unwrap()) as usize;
        assert_eq!(&z[30..30 + name_len], b"a/b.txt");
        let packed = &z[30 + name_len..30 + name_len + csize];
        let mut back = Vec::new();
        std::io::Read::read_to_end(&mut flate2::read::DeflateDecoder::new(packed), &mut back).unwrap();
        assert_eq!(back, data);
        // The end record counts two files.
        let end = &z[z.len() - 22..];
        assert_eq!((&end[..4], u16::from_le_bytes([end[10], end[11]])), (&b"PK\x05\x06"[..], 2));
    }
}
