//! The constant-force theory on seeded random force sets, checked against computations
//! that do not use the paper's closed forms: the finite-difference Hessian of
//! Π(θ) = −Σ f_iᵀ ρ_i(θ) with the finite rotation of eq (3), and the explicit grasp matrix
//! B_o with its SVD pseudo-inverse. Also the identities that hold (and the paper's claims
//! that hold only under a precondition), and bad input.

use graspstab_core::constant_force::{
    analyse_planar, analyse_rows, analyse_spatial, block_vector, centred_grasp_matrices,
    centred_pseudo_inverse, eq25_eigenvalues, forces_from_alpha, grasp_matrix,
    gravity_stiffness_eq20, gravity_stiffness_eq21, gravity_stiffness_parts, internal_projector,
    potential, Role, VirtualSprings,
};
use graspstab_core::GraspError;
use nalgebra::{DMatrix, DVector, Matrix3, SymmetricEigen, Vector2, Vector3};

/// A small deterministic generator (xorshift64*), so failures reproduce.
struct Rng(u64);

impl Rng {
    fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (x >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }
    fn vector3(&mut self, scale: f64) -> Vector3<f64> {
        Vector3::new(
            self.range(-scale, scale),
            self.range(-scale, scale),
            self.range(-scale, scale),
        )
    }
}

/// A random body: points within 5 cm (z = 0 when planar), mass, gravity of 9.81 m/s² in a
/// random direction, and forces in equilibrium made *without* the paper's formulas:
/// random φ corrected by the SVD pseudo-inverse of the explicit grasp matrix B_o (eq 9).
struct Body {
    dim: usize,
    points: Vec<Vector3<f64>>,
    forces: Vec<Vector3<f64>>,
    mass: f64,
    gravity: Vector3<f64>,
}

impl Body {
    fn random(rng: &mut Rng, dim: usize, n: usize) -> Body {
        let flat = |mut v: Vector3<f64>| {
            if dim == 2 {
                v.z = 0.0;
            }
            v
        };
        let points: Vec<_> = (0..n).map(|_| flat(rng.vector3(0.05))).collect();
        let mass = rng.range(0.05, 1.0);
        let gravity = flat(rng.vector3(1.0)).normalize() * 9.81;
        let phi: Vec<_> = (0..n).map(|_| flat(rng.vector3(10.0))).collect();
        let b = explicit_grasp_matrix(dim, &points);
        let pinv = right_inverse(&b);
        let phi_v = stacked(dim, &phi);
        let corrected = &phi_v + &pinv * (wrench(dim, mass, gravity) - &b * &phi_v);
        let forces = unstacked(dim, &corrected);
        Body {
            dim,
            points,
            forces,
            mass,
            gravity,
        }
    }

    fn rows(&self, v: &[Vector3<f64>]) -> DMatrix<f64> {
        DMatrix::from_fn(v.len(), self.dim, |i, c| v[i][c])
    }

    fn analyse(&self) -> graspstab_core::constant_force::ConstantForceAnalysis {
        let g = DVector::from_iterator(self.dim, self.gravity.iter().take(self.dim).copied());
        analyse_rows(
            &self.rows(&self.points),
            &self.rows(&self.forces),
            self.mass,
            &g,
            None,
        )
        .expect("analysis of a random equilibrium set")
    }
}

/// B_o (eq 9): forces stacked per contact → [Σ f; Σ ρ × f] (planar: 3 rows, spatial: 6).
fn explicit_grasp_matrix(dim: usize, points: &[Vector3<f64>]) -> DMatrix<f64> {
    let n = points.len();
    if dim == 2 {
        DMatrix::from_fn(3, 2 * n, |r, c| {
            let p = points[c / 2];
            match (r, c % 2) {
                (0, 0) | (1, 1) => 1.0,
                (2, 0) => -p.y,
                (2, 1) => p.x,
                _ => 0.0,
            }
        })
    } else {
        let mut b = DMatrix::zeros(6, 3 * n);
        for (i, p) in points.iter().enumerate() {
            b.view_mut((0, 3 * i), (3, 3))
                .copy_from(&Matrix3::identity());
            b.view_mut((3, 3 * i), (3, 3)).copy_from(&p.cross_matrix());
        }
        b
    }
}

/// B⁺ = Bᵀ (B Bᵀ)⁻¹ of a full-row-rank B (the grasp matrix of ≥ 2 planar or ≥ 3
/// non-collinear spatial contacts), by LU.
fn right_inverse(b: &DMatrix<f64>) -> DMatrix<f64> {
    b.transpose() * (b * b.transpose()).try_inverse().expect("full row rank")
}

/// Φ_o = {−m g, 0}.
fn wrench(dim: usize, mass: f64, gravity: Vector3<f64>) -> DVector<f64> {
    let f = -mass * gravity;
    if dim == 2 {
        DVector::from_vec(vec![f.x, f.y, 0.0])
    } else {
        DVector::from_vec(vec![f.x, f.y, f.z, 0.0, 0.0, 0.0])
    }
}

fn stacked(dim: usize, v: &[Vector3<f64>]) -> DVector<f64> {
    DVector::from_iterator(
        v.len() * dim,
        v.iter()
            .flat_map(|x| x.iter().take(dim).copied().collect::<Vec<_>>()),
    )
}

fn unstacked(dim: usize, v: &DVector<f64>) -> Vec<Vector3<f64>> {
    (0..v.len() / dim)
        .map(|i| {
            let mut x = Vector3::zeros();
            for c in 0..dim {
                x[c] = v[dim * i + c];
            }
            x
        })
        .collect()
}

/// The Hessian of Π(θ) (eq 4 with the finite rotation of eq 3) at θ = 0 by central
/// differences with one Richardson step; the θ components are x, y, z (planar: z only).
fn fd_hessian(points: &[Vector3<f64>], forces: &[Vector3<f64>], dim: usize) -> DMatrix<f64> {
    let axes: Vec<usize> = if dim == 2 { vec![2] } else { vec![0, 1, 2] };
    let pi = |t: &Vector3<f64>| potential(points, forces, t);
    let second = |i: usize, j: usize, h: f64| {
        let e = |k: usize| {
            let mut v = Vector3::zeros();
            v[k] = h;
            v
        };
        let (a, b) = (e(i), e(j));
        (pi(&(a + b)) - pi(&(a - b)) - pi(&(b - a)) + pi(&(-a - b))) / (4.0 * h * h)
    };
    let m = axes.len();
    DMatrix::from_fn(m, m, |r, c| {
        let (i, j) = (axes[r], axes[c]);
        let h = 1e-3;
        (4.0 * second(i, j, h / 2.0) - second(i, j, h)) / 3.0
    })
}

fn planar_and_spatial_sets() -> Vec<Body> {
    let mut rng = Rng::new(20240611);
    let mut out = Vec::new();
    for n in 2..=6 {
        for _ in 0..8 {
            out.push(Body::random(&mut rng, 2, n));
        }
    }
    for n in 3..=6 {
        for _ in 0..8 {
            out.push(Body::random(&mut rng, 3, n));
        }
    }
    out
}

#[test]
fn k_is_the_finite_difference_hessian_of_the_potential() {
    let mut worst = 0.0_f64;
    for body in planar_and_spatial_sets() {
        let a = body.analyse();
        assert!(a.verdict.equilibrium);
        let fd = fd_hessian(&body.points, &body.forces, body.dim);
        let e = (&fd - &a.stiffness).amax() / a.stiffness.amax();
        assert!(
            e < 1e-8,
            "dim {} n {}: K off the FD Hessian by {e:.3e}",
            body.dim,
            a.n
        );
        worst = worst.max(e);
        // In equilibrium Π(θ) = ½ θᵀKθ / (1 + ¼ θᵀθ) exactly (eq 4).
        let theta = Vector3::new(0.3, -0.7, 1.1).map(|x| if body.dim == 2 { 0.0 } else { x })
            + Vector3::new(0.0, 0.0, 0.9);
        let k3 = if body.dim == 2 {
            Matrix3::from_diagonal(&Vector3::new(0.0, 0.0, a.stiffness[(0, 0)]))
        } else {
            Matrix3::from_iterator(a.stiffness.iter().copied())
        };
        let closed = 0.5 * theta.dot(&(k3 * theta)) / (1.0 + 0.25 * theta.norm_squared());
        let exact = potential(&body.points, &body.forces, &theta);
        assert!(
            (closed - exact).abs() < 1e-10 * a.stiffness.amax(),
            "eq (4): {closed} vs {exact}"
        );
    }
    eprintln!("K vs finite-difference Hessian: worst relative error {worst:.3e}");
}

#[test]
fn decomposition_matches_the_explicit_grasp_matrix() {
    for body in planar_and_spatial_sets() {
        let (dim, n) = (body.dim, body.points.len());
        let a = body.analyse();
        let b = explicit_grasp_matrix(dim, &body.points);
        let b_pinv = right_inverse(&b);
        let f_g = block_vector(&a.f_gravity);
        let f_i = block_vector(&a.f_internal);
        let phi = wrench(dim, body.mass, body.gravity);
        let scale = block_vector(&body.rows(&body.forces)).amax();
        // B f_G = Φ_o and f_G = B_o⁺ Φ_o (eq 12), B f_I = 0 (eq 13), f_G ⟂ f_I.
        assert!((&b * &f_g - &phi).amax() < 1e-12 * scale, "B f_G = Φ_o");
        assert!(
            (&f_g - &b_pinv * &phi).amax() < 1e-12 * scale,
            "f_G is minimum-norm"
        );
        assert!((&b * &f_i).amax() < 1e-12 * scale, "B f_I = 0");
        assert!(f_g.dot(&f_i).abs() < 1e-12 * scale * scale, "f_G ⟂ f_I");
        assert!((&f_g + &f_i - block_vector(&body.rows(&body.forces))).amax() < 1e-12 * scale);
        // P_I = I − B_o⁺ B_o (eq 11), independent of the reference point.
        let p_i = internal_projector(&a.rho).unwrap();
        let want = DMatrix::identity(dim * n, dim * n) - &b_pinv * &b;
        assert!((&p_i - &want).amax() < 1e-12, "P_I");
        // The library's B_o and its factorisation (eqs 9-11): B_o = B_oc B_c,
        // B_o⁺ = B_c⁺ B_oc⁻¹, P_I = I − B_c⁺ B_c.
        assert!((grasp_matrix(&a.rho).unwrap() - &b).amax() < 1e-15);
        let (b_oc, b_c) = centred_grasp_matrices(&a.rho).unwrap();
        assert!((&b_oc * &b_c - &b).amax() < 1e-15);
        let b_c_pinv = centred_pseudo_inverse(&a.rho).unwrap();
        let factored = &b_c_pinv * b_oc.try_inverse().unwrap();
        assert!(
            (&factored - &b_pinv).amax() < 1e-10 * b_pinv.amax(),
            "B_o⁺ = B_c⁺ B_oc⁻¹"
        );
        let p_from_b_c = DMatrix::identity(dim * n, dim * n) - &b_c_pinv * &b_c;
        assert!((&p_i - &p_from_b_c).amax() < 1e-12, "P_I = I − B_c⁺ B_c");
        // α(f_G) = 0: the gravity part stretches no virtual spring.
        let springs = VirtualSprings::new(&a.rho).unwrap();
        assert!(springs.alpha(&a.f_gravity).unwrap().amax() < 1e-12 * scale * 0.1);
    }
}

#[test]
fn stiffness_splits_into_gravity_and_internal_parts() {
    for body in planar_and_spatial_sets() {
        let a = body.analyse();
        let size = a.stiffness.amax().max(a.k_internal.amax());
        assert!(
            (&a.stiffness - &a.k_gravity - &a.k_internal).amax() < 1e-12 * size,
            "eq (19)"
        );
        let rho_c = Vector3::new(
            a.rho_c[0],
            a.rho_c[1],
            a.rho_c.get(2).copied().unwrap_or(0.0),
        );
        let f_c = -body.mass * body.gravity;
        if body.dim == 2 {
            // (22) and (27) are the parts themselves.
            assert!((a.k_gravity[(0, 0)] - rho_c.dot(&f_c)).abs() < 1e-13);
            assert!((a.k_internal[(0, 0)] - a.lambda1).abs() < 1e-12 * size);
            assert_eq!(a.verdict.gravity.role, Role::NecessaryAndSufficient);
        } else {
            // tr K_G = 2 ρ_cᵀ f_c, tr K_I = 2 λ₁: (22), (27) necessary in space.
            assert!((a.k_gravity.trace() - 2.0 * rho_c.dot(&f_c)).abs() < 1e-13);
            assert!((a.k_internal.trace() - 2.0 * a.lambda1).abs() < 1e-12 * size);
            let eq20 = gravity_stiffness_eq20(&body.points, body.mass, body.gravity).unwrap();
            let eq21 = gravity_stiffness_eq21(&body.points, body.mass, body.gravity).unwrap();
            let k_g = Matrix3::from_iterator(a.k_gravity.iter().copied());
            assert!(
                (eq20 - k_g).amax() < 1e-13 && (eq21 - k_g).amax() < 1e-13,
                "eqs (20), (21)"
            );
        }
        // Eq (28): K_I = Σ β_p {(r_pᵀ r_p) I − r_p r_pᵀ}.
        assert!(
            (a.springs.stiffness(&a.beta) - &a.k_internal).amax() < 1e-10 * size,
            "eq (28)"
        );
    }
}

#[test]
fn virtual_springs_reproduce_the_internal_forces() {
    for body in planar_and_spatial_sets() {
        let (dim, n) = (body.dim, body.points.len());
        let a = body.analyse();
        let s = &a.springs;
        let scale = a.f_internal.amax();
        // Eq (15): f_I = P_Iα α with P_Iα = A_o⁺.
        assert!(
            (s.forces(&a.alpha) - &a.f_internal).amax() < 1e-10 * scale,
            "eq (15)"
        );
        // Rank of A_o: 2n − 3 planar, 3n − 6 spatial; (A_o A_oᵀ)⁻¹ exists only while the
        // pairs do not outnumber that (planar n ≤ 3, spatial n ≤ 4), not "n ≤ 7".
        let internal = if dim == 2 { 2 * n - 3 } else { 3 * n - 6 };
        assert_eq!(s.rank, internal);
        assert_eq!(s.gram_invertible, n * (n - 1) / 2 == internal);
        if s.gram_invertible {
            let gram = &s.a_o * s.a_o.transpose();
            let explicit = s.a_o.transpose() * gram.try_inverse().unwrap();
            assert!(
                (explicit - &s.a_o_pinv).amax() < 1e-8 * s.a_o_pinv.amax(),
                "eq (18)"
            );
        }
        // Eq (33) = (31)-(32): f_Iᵀ A_o⁺ Γ_β A_o⁺ᵀ f_I = βᵀ Γ_β β = αᵀ Γ_α α.
        let f_i = block_vector(&a.f_internal);
        let by_forces = f_i.dot(&(s.gamma_forces() * &f_i));
        let by_beta = a.beta.dot(&(s.gamma_beta() * &a.beta));
        let by_alpha = a.alpha.dot(&(s.gamma_alpha() * &a.alpha));
        let size = by_beta.abs().max(1e-30);
        assert!(
            (by_forces - by_beta).abs() < 1e-9 * size && (by_alpha - by_beta).abs() < 1e-9 * size
        );
        // Round trip: the forces of these α have these α.
        let g = DVector::from_iterator(dim, body.gravity.iter().take(dim).copied());
        let f = forces_from_alpha(&a.rho, &a.alpha, body.mass, &g).unwrap();
        assert!((f - body.rows(&body.forces)).amax() < 1e-9 * scale);
    }
}

#[test]
fn unrealisable_alpha_is_an_error_where_pairs_outnumber_internal_forces() {
    let rho = DMatrix::from_row_slice(4, 2, &[0.02, 0.0, 0.0, 0.03, -0.02, 0.0, 0.01, -0.02]);
    let g = DVector::from_vec(vec![0.0, -9.8]);
    // Six α for five internal forces: α_12 alone is not realisable.
    let e = forces_from_alpha(
        &rho,
        &DVector::from_vec(vec![1.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
        0.1,
        &g,
    )
    .unwrap_err();
    assert!(
        matches!(e, GraspError::OutOfRange { ref key, .. } if key == "internal.alpha"),
        "{e}"
    );
    let e = forces_from_alpha(&rho, &DVector::from_vec(vec![1.0, 2.0]), 0.1, &g).unwrap_err();
    assert!(e.to_string().contains("2 values for 6 pairs"), "{e}");
}

#[test]
fn lambda1_is_an_eigenvalue_of_k_i_only_for_coplanar_contacts() {
    let mut rng = Rng::new(7);
    // Coplanar: n = 3 always, and n = 4..6 points in a tilted plane.
    let normal = Vector3::new(0.3, -0.5, 0.8).normalize();
    for n in 3..=6 {
        for _ in 0..5 {
            let mut body = Body::random(&mut rng, 3, n);
            if n > 3 {
                body.points = body
                    .points
                    .iter()
                    .map(|p| p - normal * normal.dot(p) + normal * 0.01)
                    .collect();
                body = rebalance(body, &mut rng);
            }
            let a = body.analyse();
            assert!(a.coplanar);
            let eig = &a.k_internal_eigenvalues;
            let size = eig.amax();
            let nearest = eig
                .iter()
                .map(|l| (l - a.lambda1).abs())
                .fold(f64::INFINITY, f64::min);
            assert!(
                nearest < 1e-10 * size,
                "λ₁ is an eigenvalue of K_I (coplanar)"
            );
            // γ = det K_I / λ₁ = ½ βᵀ Γ_β β (the paper's (31) drops the ½), and eq (30).
            let gamma = a.gamma.unwrap();
            assert!((gamma - 0.5 * a.gamma_form.unwrap()).abs() < 1e-9 * size * size);
            let eq30 = a.eq30_eigenvalues.as_ref().unwrap();
            assert!(
                (eq30 - eig).amax() < 1e-8 * size,
                "eq (30): {eq30} vs {eig}"
            );
            assert_eq!(
                a.verdict.internal_quadric.as_ref().unwrap().role,
                Role::NecessaryAndSufficient
            );
            // With (27), (33) decides K_I ⪰ 0.
            let decided = a.verdict.internal_linear.satisfied
                && a.verdict.internal_quadric.as_ref().unwrap().satisfied;
            assert_eq!(
                decided,
                a.verdict.internal_part_semidefinite && a.lambda1 > 0.0
            );
        }
    }
    // Not coplanar: tr K_I = 2 λ₁ still, λ₁ is in general no eigenvalue, and the general
    // identity det K_I = λ₁ · ½ βᵀ Γ_β β − det M holds.
    let mut off = 0;
    for n in 4..=6 {
        for _ in 0..10 {
            let a = Body::random(&mut rng, 3, n).analyse();
            assert!(!a.coplanar);
            let size = a.k_internal_eigenvalues.amax();
            let nearest = a
                .k_internal_eigenvalues
                .iter()
                .map(|l| (l - a.lambda1).abs())
                .fold(f64::INFINITY, f64::min);
            if nearest > 1e-3 * size {
                off += 1;
            }
            let det = a.k_internal.determinant();
            let general =
                a.lambda1 * 0.5 * a.gamma_form.unwrap() - a.spring_moment_determinant.unwrap();
            assert!(
                (det - general).abs() < 1e-9 * size.powi(3),
                "det K_I: {det} vs {general}"
            );
            assert_eq!(
                a.verdict.internal_quadric.as_ref().unwrap().role,
                Role::NotApplicable
            );
            let c = a.verdict.internal_general.as_ref().unwrap();
            assert_eq!(
                c.satisfied && a.verdict.internal_linear.satisfied,
                a.verdict.internal_part_semidefinite && a.lambda1 > 0.0,
                "the general condition decides K_I ⪰ 0"
            );
        }
    }
    assert!(
        off >= 25,
        "λ₁ should miss K_I's eigenvalues for non-coplanar contacts ({off}/30)"
    );
}

/// New equilibrium forces for changed points.
fn rebalance(body: Body, rng: &mut Rng) -> Body {
    let n = body.points.len();
    let b = explicit_grasp_matrix(3, &body.points);
    let pinv = right_inverse(&b);
    let phi: Vec<_> = (0..n).map(|_| rng.vector3(10.0)).collect();
    let phi_v = stacked(3, &phi);
    let corrected = &phi_v + &pinv * (wrench(3, body.mass, body.gravity) - &b * &phi_v);
    Body {
        forces: unstacked(3, &corrected),
        ..body
    }
}

#[test]
fn regular_polyhedra_have_the_gravity_eigenvalues_of_eq_25() {
    let s = 0.03;
    let octahedron: Vec<Vector3<f64>> = [1.0, -1.0]
        .iter()
        .flat_map(|&sgn| (0..3).map(move |k| Vector3::ith(k, sgn * s)))
        .collect();
    let tetrahedron: Vec<Vector3<f64>> = [
        (1.0, 1.0, 1.0),
        (1.0, -1.0, -1.0),
        (-1.0, 1.0, -1.0),
        (-1.0, -1.0, 1.0),
    ]
    .iter()
    .map(|&(x, y, z)| Vector3::new(x, y, z) * s)
    .collect();
    let offset = Vector3::new(0.004, -0.002, 0.007); // geometric centre seen from the centre of mass
    let gravity = Vector3::new(0.0, -3.0, -9.0);
    for shape in [octahedron, tetrahedron] {
        let pts: Vec<_> = shape.iter().map(|p| p + offset).collect();
        let (k1, k2) = gravity_stiffness_parts(&pts, 0.3, gravity).unwrap();
        assert!(k2.amax() < 1e-15, "J_c ∝ I removes K''_G");
        let k_g = gravity_stiffness_eq21(&pts, 0.3, gravity).unwrap();
        assert!((k1 + k2 - k_g).amax() < 1e-15);
        let mut eig: Vec<f64> = SymmetricEigen::new(k_g)
            .eigenvalues
            .iter()
            .copied()
            .collect();
        eig.sort_by(f64::total_cmp);
        let want = eq25_eigenvalues(&offset, &(-0.3 * gravity));
        for (got, want) in eig.iter().zip(want) {
            assert!((got - want).abs() < 1e-12, "eq (25): {got} vs {want}");
        }
        assert!(
            want[0] < 0.0,
            "(26): one eigenvalue is negative unless ρ_c ∥ f_c"
        );
    }
}

#[test]
fn rotating_the_whole_set_rotates_k_and_keeps_alpha_and_the_verdict() {
    let mut rng = Rng::new(31);
    let rotation = nalgebra::Rotation3::from_euler_angles(0.3, -1.1, 2.0);
    for n in 3..=6 {
        let body = Body::random(&mut rng, 3, n);
        let a = body.analyse();
        let turned = Body {
            points: body.points.iter().map(|p| rotation * p).collect(),
            forces: body.forces.iter().map(|f| rotation * f).collect(),
            gravity: rotation * body.gravity,
            ..body
        };
        let b = turned.analyse();
        let r = DMatrix::from_iterator(3, 3, rotation.matrix().iter().copied());
        let size = a.stiffness.amax();
        assert!((&r * &a.stiffness * r.transpose() - &b.stiffness).amax() < 1e-12 * size);
        assert!((&r * &a.k_internal * r.transpose() - &b.k_internal).amax() < 1e-12 * size);
        assert!((&a.alpha - &b.alpha).amax() < 1e-12 * a.alpha.amax());
        assert!((&a.eigenvalues - &b.eigenvalues).amax() < 1e-12 * size);
        assert_eq!(a.verdict.stable, b.verdict.stable);
        assert_eq!(
            a.verdict.internal_part_semidefinite,
            b.verdict.internal_part_semidefinite
        );
    }
}

#[test]
fn stretching_forces_stabilise_and_compressive_forces_destabilise() {
    // Eq (7): f_i = k_i ρ_i with all k_i of one sign (no gravity, balanced by symmetry).
    let pts = [
        Vector3::new(0.03, 0.01, 0.0),
        Vector3::new(-0.03, -0.01, 0.0),
        Vector3::new(0.0, 0.02, 0.025),
        Vector3::new(0.0, -0.02, -0.025),
    ];
    for (k, stable) in [(50.0, true), (-50.0, false)] {
        let f: Vec<_> = pts.iter().map(|p| p * k).collect();
        let a = analyse_spatial(&pts, &f, 0.0, Vector3::zeros()).unwrap();
        assert_eq!(a.verdict.stable, stable);
        let eig =
            SymmetricEigen::new(Matrix3::from_iterator(a.stiffness.iter().copied())).eigenvalues;
        assert!(eig.iter().all(|l| (*l > 0.0) == stable), "{eig}");
    }
}

#[test]
fn out_of_equilibrium_the_asymmetry_is_the_net_moment() {
    let mut rng = Rng::new(99);
    let mut body = Body::random(&mut rng, 3, 4);
    body.forces[0] += Vector3::new(0.5, -0.2, 0.3);
    let a = body.analyse();
    assert!(!a.verdict.equilibrium && !a.verdict.stable);
    assert!(a.verdict.reasons[0].contains("not in equilibrium"));
    let moment: Vector3<f64> = body
        .points
        .iter()
        .zip(&body.forces)
        .map(|(p, f)| p.cross(f))
        .sum();
    let asym = a.residuals.asymmetry.as_ref().expect("asymmetry reported");
    let want = moment.cross_matrix();
    assert!((asym - DMatrix::from_iterator(3, 3, want.iter().copied())).amax() < 1e-14);
    // The symmetric part is still the Hessian of Π; its gradient is −Σ ρ × f.
    let fd = fd_hessian(&body.points, &body.forces, 3);
    assert!((&fd - &a.stiffness_symmetric).amax() < 1e-8 * a.stiffness.amax());
    let h = 1e-6;
    let grad_z = (potential(&body.points, &body.forces, &Vector3::new(0.0, 0.0, h))
        - potential(&body.points, &body.forces, &Vector3::new(0.0, 0.0, -h)))
        / (2.0 * h);
    assert!((grad_z + a.residuals.moment[2]).abs() < 1e-9);
    // f = f_G + f_I + f_unbalanced, and f_I is still internal.
    let rest = a.f_unbalanced.as_ref().expect("unbalanced part reported");
    assert!((&a.f_gravity + &a.f_internal + rest - body.rows(&body.forces)).amax() < 1e-12);
    let b = explicit_grasp_matrix(3, &body.points);
    assert!((&b * block_vector(&a.f_internal)).amax() < 1e-12);
}

#[test]
fn bad_contact_sets_are_errors_that_say_why() {
    let g2 = Vector2::new(0.0, -9.8);
    let p = Vector2::new(0.02, 0.0);
    // Coincident contact points.
    let e = analyse_planar(
        &[p, Vector2::new(-0.02, 0.0), p],
        &[Vector2::zeros(); 3],
        0.1,
        g2,
    )
    .unwrap_err();
    assert!(
        matches!(e, GraspError::OutOfRange { ref key, ref reason } if key == "contact[3].point" && reason.contains("contact[1]")),
        "{e}"
    );
    // Too few contacts: planar 1, spatial 0 (two spatial contacts balanced about their
    // line are analysed: two_spatial_contacts_balanced_about_their_line_are_analysed).
    let e = analyse_planar(&[p], &[Vector2::new(0.0, 0.98)], 0.1, g2).unwrap_err();
    assert!(
        matches!(e, GraspError::OutOfRange { ref key, .. } if key == "contacts"),
        "{e}"
    );
    assert!(e.to_string().contains("at least 2"), "{e}");
    let e = analyse_spatial(&[], &[], 0.0, Vector3::zeros()).unwrap_err();
    assert!(e.to_string().contains("at least 2"), "{e}");
    // Gravity that two contacts cannot balance: its moment about their line is not zero.
    let off = [
        Vector3::new(0.02, 0.01, 0.0),
        Vector3::new(-0.02, 0.01, 0.0),
    ];
    let e = analyse_spatial(
        &off,
        &[Vector3::new(0.0, 0.0, 0.49); 2],
        0.1,
        Vector3::new(0.0, 0.0, -9.8),
    )
    .unwrap_err();
    assert!(matches!(e, GraspError::InfeasibleBalance { .. }), "{e}");
    assert!(e.to_string().contains("moment"), "{e}");
    // Three collinear contacts with gravity through their line: J_c singular.
    let line = [
        Vector3::new(0.02, 0.0, 0.0),
        Vector3::new(0.005, 0.0, 0.0),
        Vector3::new(-0.02, 0.0, 0.0),
    ];
    let e = analyse_spatial(
        &line,
        &[Vector3::new(0.0, 0.0, 0.3); 3],
        0.1,
        Vector3::new(0.0, 0.0, -9.0),
    )
    .unwrap_err();
    assert!(e.to_string().contains("collinear"), "{e}");
    // Non-finite, negative mass, mismatched lengths.
    let e = analyse_planar(
        &[p, -p],
        &[Vector2::new(f64::NAN, 0.0), Vector2::zeros()],
        0.0,
        g2,
    )
    .unwrap_err();
    assert!(
        matches!(e, GraspError::NonFinite { ref key, .. } if key == "contact[1].force"),
        "{e}"
    );
    let e = analyse_planar(&[p, -p], &[Vector2::zeros(); 2], -1.0, g2).unwrap_err();
    assert!(
        matches!(e, GraspError::OutOfRange { ref key, .. } if key == "mass"),
        "{e}"
    );
    let e = analyse_planar(&[p, -p], &[Vector2::zeros(); 3], 0.0, g2).unwrap_err();
    assert!(
        e.to_string().contains("3 forces for 2 contact points"),
        "{e}"
    );
}

#[test]
fn the_paper_ordering_of_eq_17_is_a_permutation_of_the_default() {
    let rho = DMatrix::from_row_slice(
        3,
        3,
        &[0.02, 0.0, 0.01, -0.01, 0.02, 0.0, -0.01, -0.02, -0.01],
    );
    let paper = VirtualSprings::with_pairs(&rho, &[(2, 3), (3, 1), (1, 2)]).unwrap();
    let r = |i: usize, j: usize| (rho.row(i - 1) - rho.row(j - 1)).transpose();
    // Eq (17) row by row: [0, r_23ᵀ, −r_23ᵀ], [−r_31ᵀ, 0, r_31ᵀ], [r_12ᵀ, −r_12ᵀ, 0].
    let mut want = DMatrix::zeros(3, 9);
    want.view_mut((0, 3), (1, 3))
        .copy_from(&r(2, 3).transpose());
    want.view_mut((0, 6), (1, 3))
        .copy_from(&(-r(2, 3)).transpose());
    want.view_mut((1, 0), (1, 3))
        .copy_from(&(-r(3, 1)).transpose());
    want.view_mut((1, 6), (1, 3))
        .copy_from(&r(3, 1).transpose());
    want.view_mut((2, 0), (1, 3))
        .copy_from(&r(1, 2).transpose());
    want.view_mut((2, 3), (1, 3))
        .copy_from(&(-r(1, 2)).transpose());
    assert_eq!(paper.a_o, want);
    assert!(VirtualSprings::with_pairs(&rho, &[(1, 2), (2, 1)]).is_err());
    assert!(VirtualSprings::with_pairs(&rho, &[(1, 4)]).is_err());
}

#[test]
fn a_yamada_grasp_as_constant_forces() {
    use graspstab_core::constant_force::analyse_grasp_forces;
    use graspstab_core::examples::yamada_example;
    for example in 1..=5 {
        for mass in [0.0, 0.25, 1.0] {
            let g = yamada_example(example, mass).unwrap();
            let a = analyse_grasp_forces(&g).unwrap();
            assert!(a.verdict.equilibrium, "example {example} m_o {mass}");
            // The squeeze is compressive: α_12 < 0, so (27) fails and K_I < 0.
            assert!(a.alpha[0] < 0.0 && !a.verdict.internal_linear.satisfied);
            let k: f64 = graspstab_core::constant_force::grasp_contact_forces(&g)
                .0
                .iter()
                .zip(
                    graspstab_core::constant_force::grasp_contact_forces(&g)
                        .1
                        .iter(),
                )
                .map(|(r, f)| r.dot(f))
                .sum();
            assert!((a.stiffness[(0, 0)] - k).abs() < 1e-14, "eq (6)");
        }
    }
}

#[cfg(feature = "serde")]
#[test]
fn the_grasp_report_carries_the_constant_force_summary() {
    use graspstab_core::{analyse, examples::yamada_example, report::GraspReport, Options};
    let g = yamada_example(1, 0.1).unwrap();
    let h = analyse(&g, &Options::default()).unwrap();
    let json = serde_json::to_value(GraspReport::new(&g, &h, None)).unwrap();
    let cf = &json["constant_force"];
    assert!((cf["stiffness"].as_f64().unwrap() + 0.4).abs() < 1e-12);
    assert!((cf["internal_part"].as_f64().unwrap() + 0.4).abs() < 1e-12);
    assert!(cf["gravity_part"].as_f64().unwrap().abs() < 1e-15);
    let h_zz = h.stiffness[(2, 2)];
    assert!((cf["added_by_finger_model"].as_f64().unwrap() - (h_zz + 0.4)).abs() < 1e-12);
    assert_eq!(cf["stable"], false);
}

/// Two spatial contacts: the body can turn freely about their line unless gravity has a
/// moment about it, so the set is analysed exactly when that moment is zero (gravity in
/// the plane of the centre of mass and the two contacts). K is then eq (5) as for any n
/// (Π(θ) of eq 4 needs no more contacts), J_c = s (I − u uᵀ) is singular and f_G is the
/// minimum-norm balance B_o⁺ Φ_o.
#[test]
fn two_spatial_contacts_balanced_about_their_line_are_analysed() {
    let mut rng = Rng::new(20261218);
    let mut worst = 0.0_f64;
    for case in 0..24 {
        let p1 = rng.vector3(0.05);
        let p2 = rng.vector3(0.05);
        let u = (p1 - p2).normalize();
        // Gravity in the plane of the centre of mass (the origin) and the contact line.
        let g = (rng.range(-1.0, 1.0) * p1 + rng.range(-1.0, 1.0) * p2).normalize() * 9.8;
        let mass = rng.range(0.05, 1.0);
        // Forces along the rays from the centre of mass carry the weight with no moment,
        // λ1 p1 + λ2 p2 = −m g; a squeeze s along the line adds no force and no moment.
        let a = DMatrix::from_columns(&[
            DVector::from_column_slice(p1.as_slice()),
            DVector::from_column_slice(p2.as_slice()),
        ]);
        let rhs = DVector::from_column_slice((-mass * g).as_slice());
        let lambda = a.clone().svd(true, true).solve(&rhs, 1e-14).unwrap();
        assert!((&a * &lambda - &rhs).amax() < 1e-9 * rhs.amax());
        let s = rng.range(-20.0, 20.0);
        let forces = [lambda[0] * p1 + s * u, lambda[1] * p2 - s * u];
        let points = [p1, p2];
        let an = analyse_spatial(&points, &forces, mass, g)
            .unwrap_or_else(|e| panic!("case {case}: {e}"));
        assert!(an.verdict.equilibrium, "case {case}");
        assert_eq!((an.dim, an.n), (3, 2));
        // K against the finite-difference Hessian of the potential.
        let fd = fd_hessian(&points, &forces, 3);
        let e = (&fd - &an.stiffness).amax() / an.stiffness.amax();
        assert!(e < 1e-8, "case {case}: K off the FD Hessian by {e:.3e}");
        worst = worst.max(e);
        // f_G is the minimum-norm balance: it solves B f = Φ_o (the test's own grasp
        // matrix) and is orthogonal to B's null space, which for two contacts is the
        // squeeze (u, −u) alone (rank B = 5). (nalgebra's SVD pseudo-inverse of this
        // rank-deficient B is off by up to 1e-6 here, so it is no reference.)
        let b = explicit_grasp_matrix(3, &points);
        let phi = wrench(3, mass, g);
        let f_g = DVector::from_iterator(6, (0..6).map(|k| an.f_gravity[(k / 3, k % 3)]));
        assert!(
            (&b * &f_g - &phi).amax() < 1e-12 * phi.amax(),
            "case {case}"
        );
        let squeeze = DVector::from_iterator(6, u.iter().copied().chain(u.iter().map(|x| -x)));
        assert!(f_g.dot(&squeeze).abs() < 1e-12 * f_g.norm(), "case {case}");
        let fi1 = Vector3::new(
            an.f_internal[(0, 0)],
            an.f_internal[(0, 1)],
            an.f_internal[(0, 2)],
        );
        let fi2 = Vector3::new(
            an.f_internal[(1, 0)],
            an.f_internal[(1, 1)],
            an.f_internal[(1, 2)],
        );
        let size = forces[0].norm() + forces[1].norm();
        assert!((fi1 + fi2).norm() < 1e-10 * size && fi1.cross(&u).norm() < 1e-10 * size);
        assert!(an.f_unbalanced.is_none());
    }
    eprintln!("two spatial contacts: K vs FD Hessian, worst relative error {worst:.3e}");

    // Gravity with a moment about the line: not analysed, and the error says why.
    let points = [
        Vector3::new(0.02, 0.0, 0.01),
        Vector3::new(-0.02, 0.0, 0.01),
    ];
    let forces = [
        Vector3::new(-10.0, 0.0, 0.49),
        Vector3::new(10.0, 0.0, 0.49),
    ];
    let e = analyse_spatial(&points, &forces, 0.1, Vector3::new(0.0, 3.0, -9.8)).unwrap_err();
    assert!(matches!(e, GraspError::InfeasibleBalance { .. }), "{e}");
    assert!(
        e.to_string()
            .contains("moment of -3.000000e-3 N·m about that line"),
        "{e}"
    );
    // Hanging 1 cm below the line: K_xx = m g d = 0.1 · 9.8 · 0.01 about the line.
    let a = analyse_spatial(&points, &forces, 0.1, Vector3::new(0.0, 0.0, -9.8)).unwrap();
    assert!(
        (a.stiffness[(0, 0)] - 0.0098).abs() < 1e-15,
        "{}",
        a.stiffness
    );
}
