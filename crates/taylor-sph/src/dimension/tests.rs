//! The tensor algebra against the J2 formula on full tensors, and the
//! stiffness against the moduli it must give.

use super::*;

/// The J2 formula on the full 3 x 3 tensor, sqrt(3/2 s:s).
fn j2(s: [[f64; 3]; 3]) -> f64 {
    let mean = (s[0][0] + s[1][1] + s[2][2]) / 3.0;
    let mut ss = 0.0;
    for (a, row) in s.iter().enumerate() {
        for (b, &v) in row.iter().enumerate() {
            let d = if a == b { v - mean } else { v };
            ss += d * d;
        }
    }
    (1.5 * ss).sqrt()
}

#[test]
fn the_von_mises_stress_of_uniaxial_stress_is_its_magnitude() {
    for sigma in [-3.7e7, -1.0, 0.0, 2.5e-3, 1.9e8] {
        let q = j2([[sigma, 0.0, 0.0], [0.0; 3], [0.0; 3]]);
        // The J2 formula rounds; |sigma| is its exact value.
        assert!((q - sigma.abs()).abs() <= 4.0 * f64::EPSILON * sigma.abs());
        assert_eq!(Dim::<1>::von_mises(&[sigma]), sigma.abs());
        assert!((Dim::<2>::von_mises(&[sigma, 0.0, 0.0, 0.0]) - q).abs() <= 1e-15 * q.abs());
    }
}

proptest::proptest! {
    /// The test without the root is never wrong, and gives up only within
    /// a few roundings of the yield surface: at f0 = q and at its
    /// neighbouring doubles it says "within" only where q <= f0, and at
    /// f0 = q (1 + 1e-14) always. In 1D it is the exact test.
    #[test]
    fn within_von_mises_is_never_wrong_and_rarely_gives_up(
        s in proptest::array::uniform4(-1.0e9f64..1.0e9),
        scale in -30i32..30,
    ) {
        let s = s.map(|c| c * 2f64.powi(scale));
        let q = Dim::<2>::von_mises(&s);
        proptest::prop_assume!(q > 1e-140);
        for f0 in [q.next_down(), q, q.next_up(), q.next_up().next_up()] {
            proptest::prop_assert!(!Dim::<2>::within_von_mises(&s, f0) || q <= f0);
        }
        proptest::prop_assert!(Dim::<2>::within_von_mises(&s, q * (1.0 + 1e-14)));
        let sigma = [s[0]];
        for f0 in [s[0].abs().next_down(), s[0].abs(), s[0].abs().next_up()] {
            proptest::prop_assert_eq!(
                Dim::<1>::within_von_mises(&sigma, f0),
                f0 > 0.0 && Dim::<1>::von_mises(&sigma) <= f0
            );
        }
    }
}

/// No yield stress, no point within it: f0 = 0 (softening consumed) or
/// below, even at zero stress.
#[test]
fn nothing_is_within_a_yield_stress_that_is_not_positive() {
    for f0 in [0.0, -0.0, -1.0e6, f64::NAN] {
        assert!(!Dim::<1>::within_von_mises(&[0.0], f0));
        assert!(!Dim::<2>::within_von_mises(&[0.0; 4], f0));
    }
}

#[test]
fn the_plane_strain_von_mises_stress_is_the_j2_formula() {
    let s = [1.3e7, -4.0e6, 2.2e6, 3.1e6];
    let full = [[s[0], s[2], 0.0], [s[2], s[1], 0.0], [0.0, 0.0, s[3]]];
    let q = Dim::<2>::von_mises(&s);
    assert!((q - j2(full)).abs() < 1e-15 * q);
    // Pure shear: q = sqrt(3) |sxy|.
    let q = Dim::<2>::von_mises(&[0.0, 0.0, 5.0, 0.0]);
    assert!((q - 3f64.sqrt() * 5.0).abs() < 1e-14);
}

#[test]
fn the_flow_direction_is_the_gradient_of_the_von_mises_stress() {
    let s = [1.3e7, -4.0e6, 2.2e6, 3.1e6];
    let q = Dim::<2>::von_mises(&s);
    let n = Dim::<2>::flow_direction(&s, q);
    for c in 0..4 {
        let h = 1.0;
        let mut up = s;
        up[c] += h;
        let mut down = s;
        down[c] -= h;
        // dq/dsigma_c; the shear component appears twice in s:s.
        let slope = (Dim::<2>::von_mises(&up) - Dim::<2>::von_mises(&down)) / (2.0 * h);
        let want = if c == 2 { 2.0 * n[c] } else { n[c] };
        assert!((slope - want).abs() < 1e-7, "{c}: {slope} against {want}");
    }
    // Deviatoric, and sqrt(2/3 n:n) = 1, so that kappa_dot = gamma <phi>.
    assert!((n[0] + n[1] + n[3]).abs() < 1e-15);
    assert!(((2.0 / 3.0 * Dim::<2>::contract(&n, &n)).sqrt() - 1.0).abs() < 1e-15);
    assert_eq!(Dim::<1>::flow_direction(&[-2.0], 2.0), [-1.0]);
}

#[test]
fn a_radial_return_lowers_the_von_mises_stress_by_the_flow_modulus() {
    // sigma - l C : n has von Mises stress q - l n : C : n, for l up to q / (n:C:n).
    let (e, nu) = (8.0e7, 0.3);
    let s = [1.3e7, -4.0e6, 2.2e6, 3.1e6];
    let k = Dim::<2>::stiffness(e, nu);
    let (q, g) = (Dim::<2>::von_mises(&s), Dim::<2>::flow_modulus(&k));
    let n = Dim::<2>::flow_direction(&s, q);
    let cn = Dim::<2>::apply(&k, &n);
    assert!((Dim::<2>::contract(&cn, &n) - g).abs() < 1e-12 * g);
    let l = 0.4 * q / g;
    let returned: [f64; 4] = std::array::from_fn(|c| s[c] - l * cn[c]);
    assert!((Dim::<2>::von_mises(&returned) - (q - l * g)).abs() < 1e-12 * q);
    assert!((Dim::<2>::pressure(&returned) - Dim::<2>::pressure(&s)).abs() < 1e-9);
    assert_eq!(Dim::<1>::flow_modulus(&e), e);
}

#[test]
fn plane_strain_stiffness_gives_the_p_and_s_moduli() {
    let (e, nu) = (8.0e7, 0.3);
    let k = Dim::<2>::stiffness(e, nu);
    let m = e * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu));
    assert!((Dim::<2>::p_wave_modulus(&k) - m).abs() < 1e-8 * m);
    // Uniaxial strain: sxx = M exx, syy = szz = lambda exx.
    let s = Dim::<2>::stress_rate(&k, &[[1.0, 0.0], [0.0, 0.0]]);
    assert!((s[0] - m).abs() < 1e-8 * m);
    assert_eq!((s[1], s[2]), (k.lambda, 0.0));
    assert_eq!(s[3], k.lambda);
    // Simple shear: sxy = mu (dvx/dy + dvy/dx).
    let s = Dim::<2>::stress_rate(&k, &[[0.0, 2.0], [0.0, 0.0]]);
    assert_eq!(s, [0.0, 0.0, 2.0 * k.mu, 0.0]);
    // The complementary energy inverts the stiffness: E s : C^-1 : s = E e : C : e.
    let strain = [1e-3, -2e-4, 3e-4, 0.0];
    let stress = Dim::<2>::apply(&k, &strain);
    let energy = e * Dim::<2>::contract(&stress, &strain);
    let c = Dim::<2>::complementary(&stress, nu);
    assert!((c - energy).abs() < 1e-12 * energy, "{c} against {energy}");
}

#[test]
fn the_divergence_reads_the_stress_components_of_each_row() {
    // sigma = (x, 2y, 3x + 5y, 0): div = (1 + 5, 3 + 2).
    let grad = [[1.0, 0.0], [0.0, 2.0], [3.0, 5.0], [0.0, 0.0]];
    assert_eq!(Dim::<2>::divergence(&grad), [6.0, 5.0]);
    assert_eq!(Dim::<2>::component(1, 0), Dim::<2>::component(0, 1));
}

#[test]
fn the_traction_gradient_gives_the_prescribed_stress_rates() {
    let k = Dim::<2>::stiffness(2.0e6, 0.3975);
    let g0 = [[1.5, -0.7], [0.4, -2.0]];
    let rate = |g: &[[f64; 2]; 2]| Dim::<2>::stress_rate(&k, g);
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * (1.0 + b.abs());
    // A bottom edge (normal y) prescribes syy and sxy; the tangential
    // derivatives stay as the stencil gave them.
    let mut g = g0;
    Dim::<2>::traction_gradient(
        &k,
        &mut g,
        &[(0, 0.0), (0b10, 3.0e5), (0b10, -1.0e5), (0, 0.0)],
    );
    let s = rate(&g);
    assert!(close(s[1], 3.0e5) && close(s[2], -1.0e5), "{s:?}");
    assert_eq!((g[0][0], g[1][0]), (g0[0][0], g0[1][0]));
    // A free left edge (normal x): sxx = sxy = 0 rates, dvy/dy kept.
    let mut g = g0;
    Dim::<2>::traction_gradient(&k, &mut g, &[(0b01, 0.0), (0, 0.0), (0b01, 0.0), (0, 0.0)]);
    let s = rate(&g);
    assert!(close(s[0], 0.0) && close(s[2], 0.0), "{s:?}");
    assert_eq!((g[1][1], g[0][1]), (g0[1][1], g0[0][1]));
    // A corner of two traction edges: sxx, syy and sxy all as prescribed.
    let mut g = g0;
    let corner = [(0b01, 2.0e5), (0b10, -4.0e5), (0b11, 7.0e4), (0, 0.0)];
    Dim::<2>::traction_gradient(&k, &mut g, &corner);
    let s = rate(&g);
    assert!(
        close(s[0], 2.0e5) && close(s[1], -4.0e5) && close(s[2], 7.0e4),
        "{s:?}"
    );
    // Nothing prescribed: nothing changes.
    let mut g = g0;
    Dim::<2>::traction_gradient(&k, &mut g, &[(0, 1.0); 4]);
    assert_eq!(g, g0);
    let mut g = [[0.3]];
    Dim::<1>::traction_gradient(&5.0, &mut g, &[(1, 2.0)]);
    assert_eq!(g, [[0.4]]);
}

/// The full 3 x 3 tensor of a stress of a solid.
fn full(s: &[f64; 6]) -> [[f64; 3]; 3] {
    [[s[0], s[3], s[4]], [s[3], s[1], s[5]], [s[4], s[5], s[2]]]
}

proptest::proptest! {
    /// In 3D the von Mises stress is the J2 formula on the full tensor, its
    /// test without the root is never wrong, and a stress of plane strain
    /// (no xz, yz shear) has the same q in both layouts.
    #[test]
    fn the_solid_von_mises_stress_is_the_j2_formula(
        s in proptest::array::uniform6(-1.0e8f64..1.0e8),
    ) {
        let q = Dim::<3>::von_mises(&s);
        proptest::prop_assert!((q - j2(full(&s))).abs() <= 1e-14 * (1.0 + q));
        for f0 in [q.next_down(), q, q.next_up()] {
            proptest::prop_assert!(!Dim::<3>::within_von_mises(&s, f0) || q <= f0);
        }
        let plane = [s[0], s[1], s[3], s[2]];
        let flat = [s[0], s[1], s[2], s[3], 0.0, 0.0];
        proptest::prop_assert_eq!(Dim::<3>::von_mises(&flat), Dim::<2>::von_mises(&plane));
    }
}

#[test]
fn the_solid_flow_direction_is_the_gradient_of_the_von_mises_stress() {
    let s = [1.3e7, -4.0e6, 3.1e6, 2.2e6, -1.7e6, 0.9e6];
    let q = Dim::<3>::von_mises(&s);
    let n = Dim::<3>::flow_direction(&s, q);
    for c in 0..6 {
        let (mut up, mut down) = (s, s);
        up[c] += 1.0;
        down[c] -= 1.0;
        let slope = (Dim::<3>::von_mises(&up) - Dim::<3>::von_mises(&down)) / 2.0;
        // A shear component appears twice in s:s.
        let want = if c >= 3 { 2.0 * n[c] } else { n[c] };
        assert!((slope - want).abs() < 1e-7, "{c}: {slope} against {want}");
    }
    assert!((n[0] + n[1] + n[2]).abs() < 1e-15);
    assert!(((2.0 / 3.0 * Dim::<3>::contract(&n, &n)).sqrt() - 1.0).abs() < 1e-15);
    // A radial return lowers q by the flow modulus 3 mu per unit of flow.
    let k = Dim::<3>::stiffness(8.0e7, 0.3);
    let g = Dim::<3>::flow_modulus(&k);
    let cn = Dim::<3>::apply(&k, &n);
    assert!((Dim::<3>::contract(&cn, &n) - g).abs() < 1e-12 * g);
    let l = 0.4 * q / g;
    let returned: [f64; 6] = std::array::from_fn(|c| s[c] - l * cn[c]);
    assert!((Dim::<3>::von_mises(&returned) - (q - l * g)).abs() < 1e-12 * q);
}

#[test]
fn the_solid_stiffness_gives_the_moduli_and_inverts_the_elastic_strain() {
    let (e, nu) = (8.0e7, 0.3);
    let k = Dim::<3>::stiffness(e, nu);
    assert_eq!(k, Dim::<2>::stiffness(e, nu));
    let m = e * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu));
    assert!((Dim::<3>::p_wave_modulus(&k) - m).abs() < 1e-8 * m);
    // Uniaxial strain along z: szz = M ezz, sxx = syy = lambda ezz.
    let mut g = [[0.0; 3]; 3];
    g[2][2] = 1.0;
    let s = Dim::<3>::stress_rate(&k, &g);
    assert!((s[2] - m).abs() < 1e-8 * m);
    assert_eq!(
        (s[0], s[1], s[3], s[4], s[5]),
        (k.lambda, k.lambda, 0.0, 0.0, 0.0)
    );
    // Simple shear in the yz plane: syz = mu (dvy/dz + dvz/dy).
    let mut g = [[0.0; 3]; 3];
    g[1][2] = 2.0;
    assert_eq!(
        Dim::<3>::stress_rate(&k, &g),
        [0.0, 0.0, 0.0, 0.0, 0.0, 2.0 * k.mu]
    );
    let strain = [1e-3, -2e-4, 5e-4, 3e-4, -1e-4, 2e-4];
    let stress = Dim::<3>::apply(&k, &strain);
    let back = Dim::<3>::elastic_strain(e, nu, &stress);
    for c in 0..6 {
        assert!((back[c] - strain[c]).abs() < 1e-15, "{c}: {back:?}");
    }
    let energy = e * Dim::<3>::contract(&stress, &strain);
    let c = Dim::<3>::complementary(&stress, nu);
    assert!((c - energy).abs() < 1e-12 * energy, "{c} against {energy}");
    // The divergence reads each row of the tensor.
    let mut grad = [[0.0; 3]; 6];
    grad[0][0] = 1.0; // dsxx/dx
    grad[3][1] = 2.0; // dsxy/dy
    grad[4][2] = 3.0; // dsxz/dz
    grad[5][1] = 5.0; // dsyz/dy
    grad[2][2] = 7.0; // dszz/dz
    assert_eq!(Dim::<3>::divergence(&grad), [6.0, 0.0, 12.0]);
    for (a, b) in [(0, 1), (0, 2), (1, 2)] {
        assert_eq!(Dim::<3>::component(a, b), Dim::<3>::component(b, a));
    }
}

#[test]
fn the_solid_traction_gradient_gives_the_prescribed_stress_rates() {
    let k = Dim::<3>::stiffness(2.0e6, 0.3975);
    let g0 = [[1.5, -0.7, 0.2], [0.4, -2.0, 0.9], [-0.3, 0.6, 1.1]];
    let rate = |g: &[[f64; 3]; 3]| Dim::<3>::stress_rate(&k, g);
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * (1.0 + b.abs());
    let none = (0u8, 0.0);
    // A front face (normal z) prescribes szz, sxz and syz; the derivatives
    // along the face stay as the stencil gave them.
    let mut g = g0;
    let front = [
        none,
        none,
        (0b100, 3.0e5),
        none,
        (0b100, -1.0e5),
        (0b100, 2.0e4),
    ];
    Dim::<3>::traction_gradient(&k, &mut g, &front);
    let s = rate(&g);
    assert!(
        close(s[2], 3.0e5) && close(s[4], -1.0e5) && close(s[5], 2.0e4),
        "{s:?}"
    );
    for (a, b) in [(0, 0), (0, 1), (1, 0), (1, 1), (2, 0), (2, 1)] {
        assert_eq!(g[a][b], g0[a][b], "d v{a} / d x{b} is along the face");
    }
    // A free corner of three faces: every component is prescribed.
    let mut g = g0;
    let corner = [
        (0b001, 1.0e5),
        (0b010, -2.0e5),
        (0b100, 3.0e5),
        (0b011, 4.0e4),
        (0b101, -5.0e4),
        (0b110, 6.0e4),
    ];
    Dim::<3>::traction_gradient(&k, &mut g, &corner);
    let s = rate(&g);
    for (c, &(_, want)) in corner.iter().enumerate() {
        assert!(close(s[c], want), "{c}: {s:?}");
    }
    // Nothing prescribed: nothing changes.
    let mut g = g0;
    Dim::<3>::traction_gradient(&k, &mut g, &[none; 6]);
    assert_eq!(g, g0);
}
