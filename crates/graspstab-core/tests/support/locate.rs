//! Where the reference vectors are: `$GRASPSTAB_VECTORS` when set, else the read-only
//! `shared/vectors` next to the checkout (or one of its parents) when present, else the
//! repository's copy `tests/vectors/` (identical; checked by `vendored_vectors_match_shared`
//! when both exist), so a fresh clone tests on its own.

use std::path::PathBuf;

/// The vectors folder holding `yamada/` and `svinin/`.
pub fn vectors_root() -> PathBuf {
    if let Some(dir) = std::env::var_os("GRASPSTAB_VECTORS").filter(|d| !d.is_empty()) {
        return PathBuf::from(dir);
    }
    shared_vectors().unwrap_or_else(vendored_vectors)
}

/// `shared/vectors` above the crate, if there is one.
pub fn shared_vectors() -> Option<PathBuf> {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .map(|a| a.join("shared/vectors"))
        .find(|p| p.join("yamada").is_dir())
}

/// The nearest `shared/` folder above the crate (beside the checkout, e.g. CI's
/// `<clone>/../shared`), whatever it holds.
#[allow(dead_code)] // used by file_vectors only
pub fn shared_folder() -> Option<PathBuf> {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .map(|a| a.join("shared"))
        .find(|p| p.is_dir())
}

/// The repository's copy of the vectors.
pub fn vendored_vectors() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/vectors")
}
