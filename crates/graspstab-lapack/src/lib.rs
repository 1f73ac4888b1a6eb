//! The BLAS and LAPACK routines the conic solver clarabel calls for its PSD cones, in
//! Rust, exported under their Fortran names and ABI (`dgemm_`, `dsyevr_`, ...).
//!
//! Why this crate exists: clarabel reaches BLAS/LAPACK through the `blas`/`lapack`
//! crates, which only declare the Fortran symbols; some library must define them at the
//! final link. The crates.io providers all link or build a native library: `openblas-src`
//! needs the system's OpenBLAS and libgfortran, or downloads and compiles OpenBLAS at build
//! time (a C TLS stack included); `netlib-src` needs cmake and a Fortran compiler;
//! `intel-mkl-src` downloads MKL. No crate provides these routines in Rust under the
//! Fortran ABI. graspstab's default build must need only the Rust toolchain, so this
//! crate defines the few routines that are called — and the others clarabel's code
//! references (`dgesvd_`, `dgesv_`, `dgemv_`, `dsymv_`) so that it links:
//!
//! | routine | what clarabel asks for | here |
//! |---|---|---|
//! | `dgemm_` | all four N/T combinations | reference loops |
//! | `dsyrk_`, `dsyr2k_` | `uplo = 'U'`, `trans = 'N'` | any `uplo`, `trans` |
//! | `dgemv_`, `dsymv_` | (linked) | any options, strides |
//! | `dpotrf_`, `dpotrs_` | `uplo = 'L'` | either `uplo` (unblocked Cholesky) |
//! | `dgesv_` | (linked) | LU with partial pivoting |
//! | `dsyevr_` | `jobz` N and V, `range = 'A'` | cyclic Jacobi; `range` V/I refused |
//! | `dgesdd_` | `jobz = 'S'` | one-sided Jacobi; `jobz` N, S, A (O refused) |
//! | `dgesvd_` | (linked) | as `dgesdd_`; `'O'` refused |
//!
//! Every routine checks its arguments as the reference one does (illegal ones are
//! reported and, for LAPACK, returned as `info < 0`) and answers workspace queries
//! (`lwork = −1`). The matrices are small (clarabel solves PSD blocks up to 3×3 with its
//! own closed forms, graspstab's are at most 12×12): the code is plain loops without
//! blocking, where a BLAS call's overhead would dominate anyway. The Jacobi methods are
//! accurate to a few ulps, relatively (Demmel & Veselić 1992), and robust to repeated and
//! clustered eigenvalues. The `s…` (f32) twins are not provided: they are only needed with
//! clarabel's `DefaultSolver<f32>`.
//!
//! With feature `system-blas` the crate defines none of them and links the system's
//! OpenBLAS (which provides them all) instead; its tests then check that library.
//!
//! A program (or library) that uses clarabel through this crate calls [`link`] once, so
//! that the linker keeps the routines (a Rust library's exported symbols are linked only
//! when something in it is referenced):
//!
//! ```
//! graspstab_lapack::link();
//! assert!(graspstab_lapack::ROUTINES.contains(&"dsyevr_"));
//! ```

#![warn(missing_docs)]

#[cfg(not(feature = "system-blas"))]
mod blas;
#[cfg(not(feature = "system-blas"))]
mod factor;
#[cfg(not(feature = "system-blas"))]
pub mod ffi;
#[cfg(not(feature = "system-blas"))]
mod jacobi;

/// Applies `$m!` to the list of the routines' names.
macro_rules! with_routines {
    ($m:ident) => {
        $m! { dgemm_, dsyrk_, dsyr2k_, dgemv_, dsymv_, dpotrf_, dpotrs_, dgesv_, dsyevr_, dgesdd_, dgesvd_ }
    };
}

/// The routines' symbol names (Fortran convention: lower case, trailing underscore).
pub const ROUTINES: &[&str] = {
    macro_rules! names {
        ($($f:ident),*) => { &[$(stringify!($f)),*] };
    }
    with_routines!(names)
};

#[cfg(feature = "system-blas")]
mod system {
    macro_rules! declare {
        ($($f:ident),*) => {
            // Declared without their signatures: only their addresses are taken, so
            // that the linker resolves them from the system library.
            #[link(name = "openblas")]
            extern "C" {
                $(pub(crate) fn $f();)*
            }
        };
    }
    with_routines!(declare);
}

#[cfg(feature = "system-blas")]
use system as provider;

#[cfg(not(feature = "system-blas"))]
use ffi as provider;

/// Makes the linker keep the routines (their addresses are taken here): call it once
/// from the code that uses clarabel. It does nothing else; with `system-blas` it
/// references the system library's routines instead.
#[inline(never)]
pub fn link() {
    macro_rules! addresses {
        ($($f:ident),*) => { [$(provider::$f as *const ()),*] };
    }
    std::hint::black_box(with_routines!(addresses));
}
