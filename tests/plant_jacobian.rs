//! The plant's exact Jacobian (src/plant/jacobian.rs) against independent expectations: every
//! entry against Richardson-extrapolated central differences of the plant's own f64 functions at
//! random states off equilibrium; the structural sparsity against the non-zeros seen at random
//! states; the valve's clamps; and the relation to the controller's nominal model Ā, B̄ (§7.1),
//! built here from the arm functions and the third-order form, not from the Jacobian.

mod common;

use common::rng::Rng;
use hydro_pismc::control::{flow_gain_at, JerkModel};
use hydro_pismc::plant::jacobian::{KNOWNS, P_L, U};
use hydro_pismc::plant::{
    equilibrium, flow_gain, gravity_hat, gravity_jacobian, in_nominal_coordinates, mass_matrix,
    sparsity, Dynamics, ExternalLoad, PlantJacobian, PlantParams, PlantSparsity, PlantState, Reach,
};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

/// ±[0.05, 9] V: inside the valve's range, away from the xv = 0 kink.
fn command(rng: &mut Rng) -> f64 {
    let m = rng.uniform(0.05, 9.0);
    if rng.next_f64() < 0.5 {
        -m
    } else {
        m
    }
}

type Knowns = SVector<f64, KNOWNS>;
/// The 15 unknowns, stacked in the order of `PlantPartials::blocks`.
type Unknowns = SVector<f64, 15>;

/// A point: the parameters and the 18 knowns (θm, ωm, PL, u, τ_ext, f_tip).
struct Point {
    params: PlantParams,
    k: Knowns,
}

fn split(k: &Knowns) -> (PlantState, Vector3<f64>, ExternalLoad) {
    let v = |i: usize| Vector3::new(k[i], k[i + 1], k[i + 2]);
    let x = PlantState {
        theta_m: v(0),
        omega_m: v(3),
        p_l: v(6),
    };
    let load = ExternalLoad {
        tau_ext: v(12),
        f_tip: v(15),
    };
    (x, v(9), load)
}

/// A random point off equilibrium: θ over Table 1, speeds within its limits, |PL| ≤ 0.8 Ps,
/// 0.05 ≤ |u| ≤ 9 V, a load, a payload of 0–10 kg; with `springs`, G and Gn non-zero.
fn random_point(rng: &mut Rng, springs: bool) -> Point {
    let mut params = PlantParams {
        payload: rng.uniform(0.0, 10.0),
        ..PlantParams::default()
    };
    if springs {
        params.actuator.g_spring = rng.uniform(0.5, 5.0);
        params.actuator.gn = rng.uniform(1e-4, 1e-3);
    }
    let (ng, ps) = (params.actuator.ng, params.actuator.ps);
    let deg = |d: f64| d.to_radians();
    let theta = rng.vec3_in(
        [deg(-160.0), deg(-225.0), deg(-46.0)],
        [deg(160.0), deg(45.0), deg(225.0)],
    );
    let w = [deg(120.0), deg(110.0), deg(110.0)];
    let omega = rng.vec3_in([-w[0], -w[1], -w[2]], w);
    let p_l = rng.vec3_in([-0.8 * ps; 3], [0.8 * ps; 3]);
    let u = Vector3::new(command(rng), command(rng), command(rng));
    let tau = rng.vec3_in([-50.0; 3], [50.0; 3]);
    let f = rng.vec3_in([-150.0; 3], [150.0; 3]);
    let mut k = Knowns::zeros();
    for (i, v) in [theta / ng, omega / ng, p_l, u, tau, f].iter().enumerate() {
        k.fixed_rows_mut::<3>(3 * i).copy_from(v);
    }
    Point { params, k }
}

/// The unknowns from the plant's existing functions (what an FMU reports).
fn unknowns(p: &PlantParams, k: &Knowns) -> Unknowns {
    let (x, u, load) = split(k);
    let ng = p.actuator.ng;
    let d = Dynamics::new(p);
    let (alpha, tau) = d.motor_acceleration_and_link_torque_under(&x, &load);
    let reach = Reach::of(&p.arm);
    let theta = x.link_angles(ng);
    let parts = [
        alpha,
        d.pressure_rate(&x, &u),
        tau,
        reach.position(&theta),
        reach.velocity(&theta, &x.link_velocities(ng)),
    ];
    let mut out = Unknowns::zeros();
    for (i, v) in parts.iter().enumerate() {
        out.fixed_rows_mut::<3>(3 * i).copy_from(v);
    }
    out
}

/// Nominal sizes of the knowns (one link radian, one link rad/s, Ps, 1 V, 50 N m, 100 N).
fn known_scales(p: &PlantParams) -> Knowns {
    let a = &p.actuator;
    let per = [1.0 / a.ng, 1.0 / a.ng, a.ps, 1.0, 50.0, 100.0];
    Knowns::from_fn(|j, _| per[j / 3])
}

/// Nominal sizes of the unknowns: the bare motor's stall acceleration Dm Ps / Jm, the pressure
/// rate of a fully open valve into a blocked motor, the stall torque Dm Ps / ng, the reach l2 + l3
/// and the reach at 1 rad/s.
fn unknown_scales(p: &PlantParams) -> Unknowns {
    let a = &p.actuator;
    let kq = flow_gain(a, 1.0, 0.0);
    let reach = p.arm.l2 + p.arm.l3;
    let per = [
        a.dm * a.ps / a.jm,
        a.four_beta_over_vt() * kq * a.kv * a.u_max,
        a.dm * a.ps / a.ng,
        reach,
        reach,
    ];
    Unknowns::from_fn(|i, _| per[i / 3])
}

fn stacked(j: &PlantJacobian) -> SMatrix<f64, 15, KNOWNS> {
    let mut m = SMatrix::<f64, 15, KNOWNS>::zeros();
    for (b, (_, block)) in j.blocks().iter().enumerate() {
        m.fixed_rows_mut::<3>(3 * b).copy_from(*block);
    }
    m
}

/// Column j by Richardson-extrapolated central differences: (4 D(h/2) − D(h)) / 3, O(h⁴).
fn finite_difference(p: &PlantParams, k: &Knowns, j: usize, h: f64) -> Unknowns {
    let central = |h: f64| {
        let (mut up, mut down) = (*k, *k);
        up[j] += h;
        down[j] -= h;
        (unknowns(p, &up) - unknowns(p, &down)) / (2.0 * h)
    };
    (central(h / 2.0) * 4.0 - central(h)) / 3.0
}

#[test]
fn every_entry_matches_finite_differences_at_random_states() {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut worst = (0.0f64, String::new());
    for n in 0..60 {
        let pt = random_point(&mut rng, n % 2 == 1);
        let (x, u, load) = split(&pt.k);
        let jac = stacked(&PlantJacobian::at(&pt.params, &x, &u, &load));
        let (sk, su) = (known_scales(&pt.params), unknown_scales(&pt.params));
        for j in 0..KNOWNS {
            // Steps of 1e-3 of each known's nominal size: Richardson's remainder is then
            // ~(1e-3)⁴ of the unknown's size and rounding ~1e-16 / 1e-3 of it, both far below
            // the tolerance; |u| ≥ 0.05 V keeps the ±h stencil off the xv = 0 kink, |PL| ≤ 0.8 Ps
            // off the clamp, |u| ≤ 9 V off the saturation.
            let fd = finite_difference(&pt.params, &pt.k, j, 1e-3 * sk[j]);
            for i in 0..15 {
                // Relative to the entry, with a floor at the unknown's nominal size per the
                // known's: an entry that is small by cancellation is judged on the scale its
                // terms have (and the difference's own rounding is relative to that scale).
                let err = (jac[(i, j)] - fd[i]).abs() / (jac[(i, j)].abs() + su[i] / sk[j]);
                if err > worst.0 {
                    worst = (err, format!("point {n}, row {i}, column {j}"));
                }
                // 1e-9: a thousand times inside the 1e-6 asked for (the differences reach ~1e-11),
                // so a missing term of a part in 1e-9 of its scale would show.
                assert!(
                    err <= 1e-9,
                    "point {n} row {i} col {j}: exact {} vs FD {} (relative {err:.2e})",
                    jac[(i, j)],
                    fd[i]
                );
            }
        }
    }
    println!("largest relative difference {:.2e} at {}", worst.0, worst.1);
}

fn union(a: &mut PlantSparsity, b: &PlantSparsity) {
    for (x, y) in [
        (&mut a.alpha_m, &b.alpha_m),
        (&mut a.p_rate, &b.p_rate),
        (&mut a.tau, &b.tau),
        (&mut a.p_tip, &b.p_tip),
        (&mut a.v_tip, &b.v_tip),
    ] {
        x.zip_apply(y, |s, t| *s |= t);
    }
}

#[test]
fn the_non_zeros_at_random_states_are_the_structural_sparsity() {
    let mut rng = Rng(0x2545_F491_4F6C_DD1D);
    let structural = sparsity();
    let mut seen = PlantSparsity {
        alpha_m: SMatrix::repeat(false),
        p_rate: SMatrix::repeat(false),
        tau: SMatrix::repeat(false),
        p_tip: SMatrix::repeat(false),
        v_tip: SMatrix::repeat(false),
    };
    for n in 0..60 {
        // Springs on every other point (θm's own-joint entries without a tip force), tip force on
        // all but every fourth (θ1's entries).
        let mut pt = random_point(&mut rng, n % 2 == 0);
        if n % 4 == 3 {
            pt.k.fixed_rows_mut::<6>(12).fill(0.0);
        }
        let (x, u, load) = split(&pt.k);
        let here = PlantJacobian::at(&pt.params, &x, &u, &load).pattern();
        for ((name, s), (_, h)) in structural.blocks().iter().zip(here.blocks()) {
            for (idx, (&allowed, &nz)) in s.iter().zip(h.iter()).enumerate() {
                assert!(
                    allowed || !nz,
                    "{name} entry {idx} (column-major) non-zero at point {n}"
                );
            }
        }
        union(&mut seen, &here);
    }
    for ((name, s), (_, h)) in structural.blocks().iter().zip(seen.blocks()) {
        assert_eq!(*s, h, "{name}: structural vs seen");
    }
}

#[test]
fn the_valve_clamps_have_their_documented_partials() {
    let p = PlantParams::default();
    let a = p.actuator;
    let h = a.four_beta_over_vt();
    // Margins Ps − sgn(xv) PL: −0.2 Ps, exactly 0, −0.3 Ps (the negative side open).
    let x = PlantState {
        theta_m: Vector3::new(3.0, -5.0, 4.0),
        omega_m: Vector3::new(1.0, -2.0, 0.5),
        p_l: Vector3::new(1.2 * a.ps, a.ps, -1.3 * a.ps),
    };
    let u = Vector3::new(2.0, 3.0, -4.0);
    let j = PlantJacobian::at(&p, &x, &u, &ExternalLoad::NONE);
    for i in 0..3 {
        assert_eq!(j.p_rate[(i, P_L + i)], -h * a.kt, "joint {i}");
        // Kq = 0 there, so the command does nothing either.
        assert_eq!(j.p_rate[(i, U + i)], 0.0, "joint {i}");
    }

    // Beyond ±u_max the command column is 0; at u_max exactly it is the linear branch's.
    let x = PlantState {
        p_l: Vector3::new(0.3 * a.ps, -0.2 * a.ps, 0.1 * a.ps),
        ..x
    };
    let u = Vector3::new(10.5, -12.0, a.u_max);
    let j = PlantJacobian::at(&p, &x, &u, &ExternalLoad::NONE);
    assert_eq!(j.p_rate[(0, U)], 0.0);
    assert_eq!(j.p_rate[(1, U + 1)], 0.0);
    let kq = flow_gain(&a, 1.0, x.p_l[2]);
    assert_eq!(j.p_rate[(2, U + 2)], h * kq * a.kv);
    // And the plant's ṖL does not move with u in saturation.
    let d = Dynamics::new(&p);
    let nudged = u + Vector3::new(0.25, -0.25, 0.0);
    assert_eq!(
        d.pressure_rate(&x, &u).fixed_rows::<2>(0),
        d.pressure_rate(&x, &nudged).fixed_rows::<2>(0)
    );
}

#[test]
fn the_state_and_input_matrices_lay_out_f() {
    let mut rng = Rng(7);
    let pt = random_point(&mut rng, true);
    let (x, u, load) = split(&pt.k);
    let j = PlantJacobian::at(&pt.params, &x, &u, &load);
    let (a, b) = (j.state_matrix(), j.input_matrix());
    for r in 0..9 {
        for c in 0..9 {
            let chain = if r < 3 && c == r + 3 { 1.0 } else { 0.0 };
            let (ea, eb) = match r / 3 {
                0 => (chain, 0.0),
                1 => (j.alpha_m[(r - 3, c)], j.alpha_m[(r - 3, U + c)]),
                _ => (j.p_rate[(r - 6, c)], j.p_rate[(r - 6, U + c)]),
            };
            assert_eq!((a[(r, c)], b[(r, c)]), (ea, eb), "({r}, {c})");
        }
    }
}

/// §7.1's pieces for the expectation: 𝒜 = Jm I + ng² M, P = Dm 𝒜⁻¹ and the rest-point α_θ, α_ω.
struct RestPoint {
    a_inv: Matrix3<f64>,
    alpha_theta: Matrix3<f64>,
    alpha_omega: Matrix3<f64>,
    p: Matrix3<f64>,
}

fn rest_point(params: &PlantParams, theta: &Vector3<f64>) -> RestPoint {
    let a = &params.actuator;
    let ng2 = a.ng * a.ng;
    let m = mass_matrix(&params.arm, params.payload, theta);
    let a_inv = (Matrix3::identity() * a.jm + m * ng2)
        .try_inverse()
        .unwrap();
    let dg = gravity_jacobian(&params.arm, params.payload, theta);
    let springs = Matrix3::from_diagonal(&theta.map(|t| {
        let tm = t / a.ng;
        a.g_spring + 3.0 * a.gn * tm * tm
    }));
    RestPoint {
        a_inv,
        alpha_theta: -a_inv * (springs + dg * ng2),
        alpha_omega: -a_inv * a.bm,
        p: a_inv * a.dm,
    }
}

/// Compares `got` with `want` per entry, relative to the largest entry of each column of `want`
/// (the transform's rounding is relative to what it multiplies, and a column's entries share it).
fn assert_close<const R: usize>(
    got: &SMatrix<f64, R, 9>,
    want: &SMatrix<f64, R, 9>,
    tol: f64,
    what: &str,
) -> f64 {
    let mut worst = 0.0f64;
    for c in 0..9 {
        // An all-zero column (the waist's angle without springs or load) must be exactly zero.
        let scale = want
            .column(c)
            .amax()
            .max(got.column(c).amax())
            .max(f64::MIN_POSITIVE);
        for r in 0..R {
            let err = (got[(r, c)] - want[(r, c)]).abs() / scale;
            worst = worst.max(err);
            assert!(
                err <= tol,
                "{what} ({r}, {c}): {} vs {}",
                got[(r, c)],
                want[(r, c)]
            );
        }
    }
    worst
}

#[test]
fn in_the_papers_coordinates_the_plant_is_the_nominal_model_plus_named_terms() {
    let mut rng = Rng(0xD1B5_4A32_D192_ED03);
    let (mut worst_a, mut worst_b, mut smallest_named) = (0.0f64, 0.0f64, f64::INFINITY);
    for n in 0..40 {
        let mut params = PlantParams {
            payload: rng.uniform(0.0, 10.0),
            ..PlantParams::default()
        };
        if n % 2 == 1 {
            // Springs small enough for the valve to hold every pose (PL < Ps).
            params.actuator.g_spring = rng.uniform(0.0, 0.2);
            params.actuator.gn = rng.uniform(0.0, 1e-5);
        }
        let a = params.actuator;
        let (ng, h) = (a.ng, a.four_beta_over_vt());
        let deg = |d: f64| d.to_radians();
        let theta = rng.vec3_in(
            [deg(-160.0), deg(-225.0), deg(-46.0)],
            [deg(160.0), deg(45.0), deg(225.0)],
        );
        let x = equilibrium(&params, &theta);
        assert!(x.p_l.amax() < 0.9 * a.ps, "{}", x.p_l);
        // Half the points with the valve closed (the rest point proper), half open.
        let u = if n % 4 < 2 {
            Vector3::zeros()
        } else {
            Vector3::new(command(&mut rng), command(&mut rng), command(&mut rng))
        };
        let jac = PlantJacobian::at(&params, &x, &u, &ExternalLoad::NONE);
        let lin = in_nominal_coordinates(&jac).unwrap();

        let kq_bar = flow_gain_at(&params, 0.4);
        let nominal = JerkModel::at(&params, params.payload, &theta, kq_bar).unwrap();
        let (a_bar, b_bar) = nominal.full();

        // The named terms, in the grouped (pos, vel, acc) columns of the θ⃛m rows.
        let r = rest_point(&params, &theta);
        let g_hat = gravity_hat(&params.arm, params.payload, &theta);
        let dg = gravity_jacobian(&params.arm, params.payload, &theta);
        let cubic = Matrix3::from_diagonal(&x.theta_m.map(|t| 2.0 * a.gn * t * t));
        let secant = -r.a_inv * ((dg - g_hat) * (ng * ng) + cubic) * (h * a.kt);
        let orifice = a.cd * a.w / a.rho.sqrt();
        let (mut slope, mut kq) = (Vector3::zeros(), Vector3::zeros());
        for i in 0..3 {
            let xv = a.kv * u[i];
            let side = if xv >= 0.0 { 1.0 } else { -1.0 };
            let margin = a.ps - side * x.p_l[i];
            slope[i] = -xv.abs() * orifice / (2.0 * margin.sqrt());
            kq[i] = orifice * margin.sqrt();
        }
        let e = r.p * Matrix3::from_diagonal(&(slope * h)) * r.p.try_inverse().unwrap();
        let named = [secant - e * r.alpha_theta, -e * r.alpha_omega, e];

        let mut want = a_bar;
        for i in 0..3 {
            for j in 0..3 {
                for (k, term) in named.iter().enumerate() {
                    want[(3 * i + 2, 3 * j + k)] += term[(i, j)];
                }
            }
        }
        worst_a = worst_a.max(assert_close(&lin.a, &want, 1e-12, "T A T⁻¹"));
        if u == Vector3::zeros() {
            smallest_named = smallest_named.min(secant.amax() / a_bar.amax());
        }

        let b_want = b_bar * Matrix3::from_diagonal(&(kq / kq_bar));
        let scale = b_want.amax();
        let err = (lin.b - b_want).amax() / scale;
        assert!(
            err <= 1e-12,
            "T B vs B̄ diag(Kq / Kq̄) at point {n}: {err:.2e}"
        );
        worst_b = worst_b.max(err);
    }
    // The secant term is visible: not a comparison of two rounding errors.
    assert!(smallest_named > 1e-7, "{smallest_named:.2e}");
    println!(
        "T A T⁻¹: largest difference {worst_a:.2e} of a column's scale; T B: {worst_b:.2e}; \
         smallest secant term {smallest_named:.2e} of Ā's scale"
    );
}
