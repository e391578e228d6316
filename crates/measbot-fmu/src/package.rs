//! The FMU archive: a zip of `modelDescription.xml`, `binaries/linux64/<modelIdentifier>.so`
//! and `resources/` (the configuration), written with deflate (flate2) and CRC-32 (crc32fast).

use crate::config::{Source, CONFIG_FILE, MODEL_FILE};
use crate::description::model_description;
use crate::model::Model;
use std::io::Write;

/// Where the binary goes inside the FMU (FMI 2.0: `binaries/linux64/`).
pub const PLATFORM_DIR: &str = "binaries/linux64";

/// The FMU of `source` with `binary` (the built `libmeasbot_fmu.so`) as its Linux binary:
/// the zip's bytes. The model is built first, so a configuration that does not build (an
/// unknown scenario, an out-of-range `--set`, a Modelica error) is refused here with its message.
pub fn fmu_archive(source: &Source, binary: &[u8]) -> Result<Vec<u8>, String> {
    let model = Model::build(source)?;
    let id = source.model_identifier(&model.name);
    let mut files: Vec<(String, Vec<u8>, bool)> = vec![
        ("modelDescription.xml".into(), model_description(source, &model).into_bytes(), false),
        (format!("{PLATFORM_DIR}/{id}.so"), binary.to_vec(), true),
        (format!("resources/{CONFIG_FILE}"), source.config_json().into_bytes(), false),
    ];
    if let Some(text) = &source.modelica {
        files.push((format!("resources/{MODEL_FILE}"), text.clone().into_bytes(), false));
    }
    zip(&files)
}

/// A zip archive of (path, contents, executable) entries, deflated, with a fixed time stamp
/// (1980-01-01 00:00, so the same input gives the same bytes).
pub fn zip(files: &[(String, Vec<u8>, bool)]) -> Result<Vec<u8>, String> {
    const DOS_DATE: u16 = (1 << 5) | 1; // 1980-01-01
    let mut out: Vec<u8> = Vec::new();
    let mut central: Vec<u8> = Vec::new();
    for (name, data, executable) in files {
        let mut enc = flate2::write::DeflateEncoder::new(Vec::new(), flate2::Compression::best());
        enc.write_all(data).map_err(|e| format!("{name}: cannot compress: {e}"))?;
        let packed = enc.finish().map_err(|e| format!("{name}: cannot compress: {e}"))?;
        let crc = crc32fast::hash(data);
        let size32 = |n: usize| u32::try_from(n).map_err(|_| format!("{name}: larger than a zip without zip64 can hold"));
        let (csize, usize_) = (size32(packed.len())?, size32(data.len())?);
        let offset = size32(out.len())?;
        let name_len = u16::try_from(name.len()).map_err(|_| format!("{name}: name too long"))?;
        // local file header
        out.extend(0x0403_4b50u32.to_le_bytes());
        out.extend(20u16.to_le_bytes()); // version needed: 2.0 (deflate)
        out.extend(0x0800u16.to_le_bytes()); // flags: UTF-8 names
        out.extend(8u16.to_le_bytes()); // deflate
        out.extend(0u16.to_le_bytes()); // time
        out.extend(DOS_DATE.to_le_bytes());
        out.extend(crc.to_le_bytes());
        out.extend(csize.to_le_bytes());
        out.extend(usize_.to_le_bytes());
        out.extend(name_len.to_le_bytes());
        out.extend(0u16.to_le_bytes()); // extra
        out.extend(name.as_bytes());
        out.extend(&packed);
        // central directory entry
        let mode: u32 = if *executable { 0o100755 } else { 0o100644 };
        central.extend(0x0201_4b50u32.to_le_bytes());
        central.extend((3u16 << 8 | 20).to_le_bytes()); // made by: Unix, 2.0
        central.extend(20u16.to_le_bytes());
        central.extend(0x0800u16.to_le_bytes());
        central.extend(8u16.to_le_bytes());
        central.extend(0u16.to_le_bytes());
        central.extend(DOS_DATE.to_le_bytes());
        central.extend(crc.to_le_bytes());
        central.extend(csize.to_le_bytes());
        central.extend(usize_.to_le_bytes());
        central.extend(name_len.to_le_bytes());
        central.extend([0u8; 8]); // extra, comment, disk, internal attributes
        central.extend((mode << 16).to_le_bytes());
        central.extend(offset.to_le_bytes());
        central.extend(name.as_bytes());
    }
    let cd_offset = u32::try_from(out.len()).map_err(|_| "the FMU is larger than a zip without zip64 can hold".to_string())?;
    let cd_size = central.len() as u32;
    let count = u16::try_from(files.len()).map_err(|_| "too many files".to_string())?;
    out.extend(central);
    out.extend(0x0605_4b50u32.to_le_bytes());
    out.extend([0u8; 4]); // disk numbers
    out.extend(count.to_le_bytes());
    out.extend(count.to_le_bytes());
    out.extend(cd_size.to_le_bytes());
    out.extend(cd_offset.to_le_bytes());
    out.extend(0u16.to_le_bytes());
    Ok(out)
}

/// The entries (path, contents) of a zip archive as [`zip`] writes it (stored or deflated,
/// no zip64): for the tests and the desktop app's check of what it wrote.
pub fn unzip(bytes: &[u8]) -> Result<Vec<(String, Vec<u8>)>, String> {
    use std::io::Read;
    let u16_at = |k: usize| -> Result<u16, String> {
        bytes
            .get(k..k + 2)
            .map(|b| u16::from_le_bytes([b[0], b[1]]))
            .ok_or("truncated zip".to_string())
    };
    let u32_at = |k: usize| -> Result<u32, String> {
        bytes
            .get(k..k + 4)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .ok_or("truncated zip".to_string())
    };
    let end = (0..bytes.len().saturating_sub(21))
        .rev()
        .find(|&k| u32_at(k) == Ok(0x0605_4b50))
        .ok_or("no end of central directory: not a zip")?;
    let count = u16_at(end + 10)? as usize;
    let mut at = u32_at(end + 16)? as usize;
    let mut out = Vec::with_capacity(count);
    for _ in 0..count {
        if u32_at(at)? != 0x0201_4b50 {
            return Err("bad central directory entry".into());
        }
        let method = u16_at(at + 10)?;
        let crc = u32_at(at + 16)?;
        let csize = u32_at(at + 20)? as usize;
        let (name_len, extra_len, comment_len) = (u16_at(at + 28)? as usize, u16_at(at + 30)? as usize, u16_at(at + 32)? as usize);
        let local = u32_at(at + 42)? as usize;
        let name = String::from_utf8(bytes.get(at + 46..at + 46 + name_len).ok_or("truncated zip")?.to_vec())
            .map_err(|_| "a file name is not UTF-8".to_string())?;
        at += 46 + name_len + extra_len + comment_len;
        let data_at = local + 30 + u16_at(local + 26)? as usize + u16_at(local + 28)? as usize;
        let packed = bytes.get(data_at..data_at + csize).ok_or("truncated zip")?;
        let data = match method {
            0 => packed.to_vec(),
            8 => {
                let mut d = Vec::new();
                flate2::read::DeflateDecoder::new(packed)
                    .read_to_end(&mut d)
                    .map_err(|e| format!("{name}: {e}"))?;
                d
            }
            m => return Err(format!("{name}: compression method {m} is not read")),
        };
        if crc32fast::hash(&data) != crc {
            return Err(format!("{name}: CRC-32 mismatch"));
        }
        out.push((name, data));
    }
    Ok(out)
}

/// The environment variable naming the built binary.
pub const BINARY_ENV: &str = "MEASBOT_FMU_BINARY";

/// The FMU binary to pack: `explicit` (`--fmu-binary PATH`), else `$MEASBOT_FMU_BINARY`, else
/// `libmeasbot_fmu.so` next to the running executable (where cargo puts both). The error says
/// where it looked and how to build it.
pub fn find_binary(explicit: Option<&std::path::Path>) -> Result<std::path::PathBuf, String> {
    let check = |p: std::path::PathBuf, how: &str| -> Result<std::path::PathBuf, String> {
        let bytes = std::fs::read(&p).map_err(|e| format!("{how} {}: cannot read: {e}", p.display()))?;
        if bytes.starts_with(b"\x7fELF") {
            Ok(p)
        } else {
            Err(format!("{how} {}: not a Linux shared library (ELF)", p.display()))
        }
    };
    if let Some(p) = explicit {
        return check(p.to_path_buf(), "--fmu-binary");
    }
    if let Some(p) = std::env::var_os(BINARY_ENV).filter(|v| !v.is_empty()) {
        return check(p.into(), BINARY_ENV);
    }
    let exe = std::env::current_exe().map_err(|e| format!("cannot find the running executable: {e}"))?;
    let dir = exe.parent().unwrap_or(std::path::Path::new("."));
    // tests and examples run from target/<profile>/deps or /examples
    let candidates = [dir.join(crate::BINARY_FILE), dir.join("..").join(crate::BINARY_FILE)];
    for c in &candidates {
        if c.is_file() {
            return check(c.clone(), "the FMU binary");
        }
    }
    Err(format!(
        "the FMU binary {} is not built: run `cargo build --release -p measbot-fmu` (it lands next to measbot-cli), or give --fmu-binary PATH or ${BINARY_ENV} (looked in {})",
        crate::BINARY_FILE,
        dir.display()
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_archive_holds_the_description_binary_and_configuration() {
        let text = include_str!("../../measbot-sim/src/modelica/testdata/omedit_motor_step.mo");
        let source = Source::model("omedit_motor_step.mo", text, None, &[("resistor.R".into(), 2.0)]);
        let binary = b"\x7fELF not really".to_vec();
        let bytes = fmu_archive(&source, &binary).unwrap();
        assert_eq!(bytes, fmu_archive(&source, &binary).unwrap(), "deterministic");
        let entries = unzip(&bytes).unwrap();
        let names: Vec<&str> = entries.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(
            names,
            [
                "modelDescription.xml",
                "binaries/linux64/measbot_MotorStep.so",
                "resources/measbot-fmu.json",
                "resources/model.mo"
            ]
        );
        assert_eq!(entries[1].1, binary);
        assert_eq!(entries[3].1, text.as_bytes());
        let back = Source::from_config_json(std::str::from_utf8(&entries[2].1).unwrap(), Some(text.into())).unwrap();
        assert_eq!(back, source);
        let xml = String::from_utf8(entries[0].1.clone()).unwrap();
        assert!(xml.contains(&format!("guid=\"{}\"", source.guid())));
        // the override is the parameter's start value
        assert!(xml.contains(r#"name="resistor.R" valueReference="0""#), "{xml}");
        assert!(xml.contains(r#"<Real start="2.0" unit="Ohm"/>"#), "{xml}");
        // a corrupted byte is caught by the CRC
        let mut bad = bytes.clone();
        let k = bad.len() / 3;
        bad[k] ^= 0xff;
        assert!(unzip(&bad).is_err());
    }

    #[test]
    fn a_configuration_that_does_not_build_is_refused_by_name() {
        let e = fmu_archive(&Source::scenario("robot-current-step", &[("arm.mass".into(), "-1".into())]), b"").unwrap_err();
        assert!(e.contains("arm.mass") && e.contains("out of range"), "{e}");
        let e = fmu_archive(&Source::scenario("no-such", &[]), b"").unwrap_err();
        assert!(e.contains("no-such"), "{e}");
    }

    #[test]
    fn a_missing_binary_says_how_to_build_it() {
        std::env::remove_var(BINARY_ENV);
        let e = find_binary(Some(std::path::Path::new("/nonexistent/libmeasbot_fmu.so"))).unwrap_err();
        assert!(e.contains("--fmu-binary /nonexistent/libmeasbot_fmu.so: cannot read"), "{e}");
        let not_elf = std::env::temp_dir().join(format!("measbot-not-elf-{}", std::process::id()));
        std::fs::write(&not_elf, "text").unwrap();
        let e = find_binary(Some(&not_elf)).unwrap_err();
        assert!(e.contains("not a Linux shared library"), "{e}");
        std::fs::remove_file(&not_elf).ok();
    }
}
