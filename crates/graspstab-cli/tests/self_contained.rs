//! The build needs only the Rust toolchain (issue "Builds and runs on a bare machine"):
//! no system BLAS/LAPACK (the optimiser's routines come from graspstab-lapack) and no
//! build dependency that downloads or speaks HTTP/TLS. Fails when one comes back, through
//! the dependency tree (`cargo tree`) or the libraries the built binary links (`ldd`);
//! skips, saying so, only where the tool is absent.

use std::process::Command;

/// Crates that fetch things over the network or link a system BLAS/LAPACK, and the
/// HTTP/TLS stacks they bring.
const FORBIDDEN: &[&str] = &[
    "openblas-src",
    "openblas-build",
    "netlib-src",
    "intel-mkl-src",
    "intel-mkl-tool",
    "accelerate-src",
    "blis-src",
    "r-src",
    "ureq",
    "reqwest",
    "hyper",
    "curl",
    "curl-sys",
    "rustls",
    "aws-lc-sys",
    "aws-lc-rs",
    "ring",
    "native-tls",
    "openssl",
    "openssl-sys",
    "pkg-config",
    "vcpkg",
];

/// The workspace root (this crate is crates/graspstab-cli).
fn workspace() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The crate names in `cargo tree -p PACKAGE -e normal,build` (the host's).
fn dependency_names(package: &str) -> Option<Vec<String>> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = match Command::new(&cargo)
        .current_dir(workspace())
        .args([
            "tree",
            "-p",
            package,
            "-e",
            "normal,build",
            "--prefix",
            "none",
        ])
        .output()
    {
        Ok(out) => out,
        Err(e) => {
            eprintln!("skipped: cannot run {cargo} tree ({e})");
            return None;
        }
    };
    assert!(
        out.status.success(),
        "cargo tree -p {package} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let names: Vec<String> = text
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .map(str::to_owned)
        .collect();
    assert!(
        names.iter().any(|n| n == "clarabel"),
        "the tree of {package} has no clarabel (the optimiser left the default build?):\n{text}"
    );
    Some(names)
}

#[test]
fn no_system_blas_or_network_crate_in_the_cli_or_python_trees() {
    for package in ["graspstab-cli", "graspstab-py"] {
        let Some(names) = dependency_names(package) else {
            return;
        };
        let bad: Vec<&String> = names
            .iter()
            .filter(|n| FORBIDDEN.contains(&n.as_str()))
            .collect();
        assert!(
            bad.is_empty(),
            "{package} depends again on {bad:?}: the default build must need only the Rust \
             toolchain (no system BLAS/LAPACK, no download at build time)"
        );
        assert!(
            names.iter().any(|n| n == "graspstab-lapack"),
            "{package}: the LAPACK routines no longer come from graspstab-lapack"
        );
    }
}

/// The shared libraries `ldd` lists for `path`, by file name (None: no ldd here).
#[cfg(target_os = "linux")]
fn linked_libraries(path: &str) -> Option<Vec<String>> {
    let out = match Command::new("ldd").arg(path).output() {
        Ok(out) => out,
        Err(e) => {
            eprintln!("skipped: ldd is not available ({e})");
            return None;
        }
    };
    assert!(out.status.success(), "ldd {path} failed: {out:?}");
    Some(
        String::from_utf8_lossy(&out.stdout)
            .lines()
            .filter_map(|l| l.split_whitespace().next())
            .map(|name| name.rsplit('/').next().unwrap_or(name).to_owned())
            .collect(),
    )
}

/// Only the C runtime: libc, libm, libgcc_s, the loader (and the pieces older glibc
/// versions split off: libpthread, libdl, librt).
#[cfg(target_os = "linux")]
fn c_runtime(name: &str) -> bool {
    [
        "linux-vdso",
        "linux-gate",
        "ld-linux",
        "libc.so",
        "libm.so",
        "libgcc_s.so",
        "libpthread.so",
        "libdl.so",
        "librt.so",
    ]
    .iter()
    .any(|p| name.starts_with(p))
}

#[test]
#[cfg(target_os = "linux")]
fn the_cli_links_only_the_c_runtime() {
    let Some(libs) = linked_libraries(env!("CARGO_BIN_EXE_graspstab")) else {
        return;
    };
    assert!(
        libs.iter().any(|l| l.starts_with("libc.so")),
        "ldd output without libc: {libs:?}"
    );
    let other: Vec<&String> = libs.iter().filter(|l| !c_runtime(l)).collect();
    assert!(
        other.is_empty(),
        "the CLI links {other:?} besides the C runtime (a system BLAS/LAPACK or Fortran \
         runtime came back?)"
    );
}

#[test]
fn the_optimiser_is_in_the_default_build_and_solves() {
    // The PSD cone of the three-finger grasp is larger than 3×3: clarabel calls dsyevr,
    // dpotrf and dgesdd on it (blocks up to 3×3 it solves in closed form).
    let out = Command::new(env!("CARGO_BIN_EXE_graspstab"))
        .current_dir(workspace())
        .args(["optimize", "examples/three-finger-prismatic.toml"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report["solver"]["status"], "solved");
    let margin = report["margin"].as_f64().unwrap();
    assert!((margin - 851.6417).abs() < 1e-3, "margin {margin}");
}
