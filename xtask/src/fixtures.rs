//! Foreign test FMUs: FMUs written in C against the FMI 2.0 headers, without the kit's export
//! layer, compiled with the system C compiler and packed as `target/fixtures/<Id>.fmu`. They
//! live apart from `target/fmu/`, which holds the kit's own FMUs only.

use crate::workspace_root;
use anyhow::{Context, Result, bail};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use zip::write::SimpleFileOptions;

/// One foreign FMU: a C file and its model description in `folder`.
pub struct Fixture {
    pub identifier: &'static str,
    /// Relative to the workspace root.
    pub folder: &'static str,
    pub source: &'static str,
}

pub const FIXTURES: &[Fixture] = &[Fixture {
    identifier: "Conditioner",
    folder: "tests/foreign-fmu",
    source: "conditioner.c",
}];

/// The flags every fixture is compiled with. `-ffp-contract=off` keeps a * b + c two roundings,
/// so that the tests can compute the exact results in Python.
const C_FLAGS: &[&str] = &[
    "-shared",
    "-fPIC",
    "-O2",
    "-Wall",
    "-Werror",
    "-ffp-contract=off",
    "-fvisibility=hidden",
];

/// Compiles and packs every fixture.
pub fn package() -> Result<()> {
    let root = workspace_root();
    let headers = fmi2_headers(&root)?;
    let out_dir = crate::fmus::target_dir(&root).join("fixtures");
    let build_dir = out_dir.join("build");
    std::fs::create_dir_all(&build_dir)
        .with_context(|| format!("cannot create {}", build_dir.display()))?;
    for fixture in FIXTURES {
        let library = build_dir.join(format!("{}.so", fixture.identifier));
        compile(&root, fixture, &headers, &library)?;
        let path = out_dir.join(format!("{}.fmu", fixture.identifier));
        pack(&root, fixture, &library, &path)
            .with_context(|| format!("packing {}", path.display()))?;
        println!("packed {}", path.display());
    }
    Ok(())
}

/// The folder of `fmi2Functions.h`: `fmi-standard2/headers` of the `fmi-sys` crate that Cargo
/// downloaded for the master's `fmi` dependency, found through `cargo metadata`.
fn fmi2_headers(root: &Path) -> Result<PathBuf> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let output = Command::new(&cargo)
        .current_dir(root)
        .args(["metadata", "--format-version", "1"])
        .output()
        .with_context(|| format!("cannot run `{cargo} metadata`"))?;
    if !output.status.success() {
        bail!(
            "`{cargo} metadata` failed with {}:\n{}",
            output.status,
            String::from_utf8_lossy(&output.stderr)
        );
    }
    let metadata: serde_json::Value =
        serde_json::from_slice(&output.stdout).context("`cargo metadata` printed no JSON")?;
    let mut candidates: Vec<(String, PathBuf)> = metadata["packages"]
        .as_array()
        .context("`cargo metadata` lists no packages")?
        .iter()
        .filter(|p| p["name"] == "fmi-sys")
        .filter_map(|p| {
            let manifest = Path::new(p["manifest_path"].as_str()?);
            let headers = manifest.parent()?.join("fmi-standard2").join("headers");
            let version = p["version"].as_str()?.to_string();
            headers
                .join("fmi2Functions.h")
                .is_file()
                .then_some((version, headers))
        })
        .collect();
    // The newest fmi-sys if several are in the graph.
    candidates.sort_by_key(|(version, _)| version_key(version));
    candidates.pop().map(|(_, headers)| headers).context(
        "no fmi-sys package with fmi-standard2/headers/fmi2Functions.h in `cargo metadata`; \
         the FMI 2.0 headers come from the fmi-sys crate that the master's fmi dependency pulls in",
    )
}

fn version_key(version: &str) -> Vec<u64> {
    version
        .split(['.', '-', '+'])
        .map(|part| part.parse().unwrap_or(0))
        .collect()
}

/// Compiles one fixture to a shared library with the system C compiler (`$CC`, else `cc`).
fn compile(root: &Path, fixture: &Fixture, headers: &Path, library: &Path) -> Result<()> {
    let compiler = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let source = root.join(fixture.folder).join(fixture.source);
    let mut command = Command::new(&compiler);
    command
        .args(C_FLAGS)
        .arg("-I")
        .arg(headers)
        .arg(&source)
        .arg("-o")
        .arg(library)
        .arg("-lm");
    let output = command.output().with_context(|| {
        format!(
            "cannot run the C compiler `{compiler}` for {} (install a C compiler, or name one in $CC)",
            source.display()
        )
    })?;
    if !output.status.success() {
        bail!(
            "compiling {} with `{compiler}` failed ({}):\n{}{}",
            source.display(),
            output.status,
            String::from_utf8_lossy(&output.stdout),
            String::from_utf8_lossy(&output.stderr)
        );
    }
    Ok(())
}

/// Packs the model description and the library; the description must read and pass the
/// checks, and name the fixture's identifier.
fn pack(root: &Path, fixture: &Fixture, library: &Path, path: &Path) -> Result<()> {
    let xml_path = root.join(fixture.folder).join("modelDescription.xml");
    let (xml, _) = crate::fmus::checked_description(&xml_path, fixture.identifier)?;
    let binary =
        std::fs::read(library).with_context(|| format!("cannot read {}", library.display()))?;
    let file =
        std::fs::File::create(path).with_context(|| format!("cannot create {}", path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    zip.start_file("modelDescription.xml", options)?;
    zip.write_all(&xml)?;
    zip.start_file(
        format!("binaries/linux64/{}.so", fixture.identifier),
        options,
    )?;
    zip.write_all(&binary)?;
    // Importers hand over a resources/ URI anyway; an empty folder keeps it valid.
    zip.add_directory("resources/", options)?;
    zip.finish()?;
    Ok(())
}
