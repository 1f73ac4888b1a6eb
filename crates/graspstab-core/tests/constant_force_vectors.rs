//! Every case of `shared/vectors/svinin/` against the constant-force analysis, within the
//! vectors' tolerance (1e-9 of the largest entry of the same matrix or vector; eigenvalues
//! 1e-9 of the largest |λ|).

use std::path::PathBuf;

use graspstab_core::constant_force::{analyse_rows, ConstantForceAnalysis};
use graspstab_core::verify::{max_abs, nan_max};
use nalgebra::{DMatrix, DVector};
use serde_json::Value;

const TOLERANCE: f64 = 1e-9;

#[path = "support/locate.rs"]
mod locate;

/// The `svinin/` reference vectors (see `support/locate.rs`).
fn svinin_dir() -> PathBuf {
    locate::vectors_root().join("svinin")
}

fn cases() -> Vec<(String, Value)> {
    let mut out: Vec<(String, Value)> = std::fs::read_dir(svinin_dir())
        .expect("read svinin dir")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .map(|p| {
            let text = std::fs::read_to_string(&p).expect("read case");
            let name = p.file_stem().unwrap().to_string_lossy().into_owned();
            (name, serde_json::from_str(&text).expect("parse case"))
        })
        .collect();
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out
}

fn rows(v: &Value) -> DMatrix<f64> {
    let r: Vec<Vec<f64>> = v
        .as_array()
        .expect("rows")
        .iter()
        .map(|row| {
            row.as_array()
                .expect("row")
                .iter()
                .map(|x| x.as_f64().expect("number"))
                .collect()
        })
        .collect();
    DMatrix::from_fn(r.len(), r[0].len(), |i, j| r[i][j])
}

fn vector(v: &Value) -> DVector<f64> {
    DVector::from_iterator(
        v.as_array().expect("array").len(),
        v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()),
    )
}

/// max |got − want| / max |want| (absolute when want is all zero).
fn relative(got: &DMatrix<f64>, want: &DMatrix<f64>) -> f64 {
    assert_eq!(got.shape(), want.shape());
    max_abs(&(got - want)) / nan_max(max_abs(want), f64::MIN_POSITIVE)
}

fn analyse(case: &Value) -> ConstantForceAnalysis {
    let input = &case["input"];
    let rho = rows(&input["rho"]);
    let forces = rows(&input["forces"]);
    let mass = input["mass"].as_f64().unwrap();
    let gravity = vector(&input["gravity"]);
    analyse_rows(&rho, &forces, mass, &gravity, None).expect("analysis")
}

fn check(name: &str, what: &str, got: &DMatrix<f64>, want: &DMatrix<f64>, worst: &mut f64) {
    let e = relative(got, want);
    assert!(
        e <= TOLERANCE,
        "{name}: {what} off by {e:.3e} (relative)\n got {got}\n want {want}"
    );
    *worst = nan_max(*worst, e);
}

fn col(v: &DVector<f64>) -> DMatrix<f64> {
    DMatrix::from_column_slice(v.len(), 1, v.as_slice())
}

#[test]
fn every_svinin_vector_agrees() {
    let cases = cases();
    assert!(
        cases.len() >= 6,
        "expected the svinin vectors, found {}",
        cases.len()
    );
    let mut worst = 0.0_f64;
    for (name, case) in &cases {
        let out = &case["output"];
        let a = analyse(case);
        check(name, "K", &a.stiffness, &rows(&out["K"]), &mut worst);
        check(
            name,
            "K eigenvalues",
            &col(&a.eigenvalues),
            &col(&vector(&out["K_eigenvalues"])),
            &mut worst,
        );
        check(name, "f_G", &a.f_gravity, &rows(&out["f_G"]), &mut worst);
        check(name, "f_I", &a.f_internal, &rows(&out["f_I"]), &mut worst);
        check(name, "K_G", &a.k_gravity, &rows(&out["K_G"]), &mut worst);
        check(name, "K_I", &a.k_internal, &rows(&out["K_I"]), &mut worst);
        check(
            name,
            "rho_c",
            &col(&a.rho_c),
            &col(&vector(&out["rho_c"])),
            &mut worst,
        );
        check(
            name,
            "alpha",
            &col(&a.alpha),
            &col(&vector(&out["alpha"])),
            &mut worst,
        );
        let want_lambda = out["alpha_sum_over_n"].as_f64().unwrap();
        assert!(
            (a.lambda1 - want_lambda).abs() <= TOLERANCE * want_lambda.abs(),
            "{name}: λ₁"
        );

        let pairs: Vec<(usize, usize)> = out["pairs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| {
                (
                    p[0].as_u64().unwrap() as usize,
                    p[1].as_u64().unwrap() as usize,
                )
            })
            .collect();
        assert_eq!(a.pairs, pairs, "{name}: pair order");
        assert_eq!(
            a.a_o_rank as u64,
            out["A_o_rank"].as_u64().unwrap(),
            "{name}: rank A_o"
        );
        assert_eq!(
            a.a_o_gram_invertible,
            out["A_o_AoT_invertible"].as_bool().unwrap(),
            "{name}: A_o A_oᵀ invertible"
        );
        assert!(
            a.verdict.equilibrium,
            "{name}: the vectors are equilibrium sets"
        );

        if a.dim == 3 {
            let checks = &out["paper_checks"];
            check(
                name,
                "K_I eigenvalues",
                &col(&a.k_internal_eigenvalues),
                &col(&vector(&checks["K_I_eigenvalues"])),
                &mut worst,
            );
            let gamma = checks["eq31_gamma_detKI_over_lambda1"].as_f64().unwrap();
            let form = checks["eq31_beta_Gamma_beta"].as_f64().unwrap();
            let got_gamma = a.gamma.expect("γ in space");
            let got_form = a.gamma_form.expect("βᵀΓβ in space");
            assert!(
                (got_gamma - gamma).abs() <= TOLERANCE * gamma.abs(),
                "{name}: γ {got_gamma} vs {gamma}"
            );
            assert!(
                (got_form - form).abs() <= TOLERANCE * form.abs(),
                "{name}: βᵀΓβ {got_form} vs {form}"
            );
            // The vectors' own ratio: ½ for the coplanar n = 3 set, not ½ for n = 4.
            let ratio = checks["eq31_ratio"].as_f64().unwrap();
            assert_eq!(
                a.coplanar,
                (ratio - 0.5).abs() < 1e-9,
                "{name}: coplanarity"
            );
        }
    }
    eprintln!(
        "svinin vectors: worst relative error {worst:.3e} over {} cases",
        cases.len()
    );
}

#[test]
fn yamada_example_1_points_give_a_squeeze_with_no_gravity_part() {
    let (_, case) = cases()
        .into_iter()
        .find(|(n, _)| n == "svinin_planar_yamada_ex1_points")
        .expect("the Yamada Example 1 case");
    let a = analyse(&case);
    assert!((a.stiffness[(0, 0)] + 0.4).abs() < 1e-15);
    assert!(
        a.k_gravity[(0, 0)].abs() < 1e-15,
        "ρ_c = 0: no gravity part (eq 22)"
    );
    assert!(!a.verdict.stable && !a.verdict.internal_linear.satisfied);
    assert!(a.verdict.gravity.satisfied);
}
