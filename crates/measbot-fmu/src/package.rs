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
