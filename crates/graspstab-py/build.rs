//! Keeps the BLAS/LAPACK routines graspstab-lapack defines (`dgemm_`, `dsyevr_`, ...)
//! private to the extension module. rustc exports every `#[no_mangle]` function of a
//! cdylib's dependencies; numpy loads its own BLAS into the same Python process, and a
//! second set of those global symbols could interpose on it (or it on ours). ELF linkers
//! hide the symbols of static archives (the dependencies' rlibs) with `--exclude-libs`;
//! the module's own `PyInit__graspstab` is not in an archive and stays exported.
//! tests/test_symbols.py checks the built module's dynamic symbol table.

fn main() {
    let os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    if matches!(
        os.as_str(),
        "linux" | "android" | "freebsd" | "netbsd" | "openbsd"
    ) {
        println!("cargo:rustc-cdylib-link-arg=-Wl,--exclude-libs,ALL");
    }
}
