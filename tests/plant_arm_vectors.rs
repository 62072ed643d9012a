//! MODEL.md §2 test-vector table: M11, M22, M33, M23 and g at four poses.
//!
//! The table prints 4 decimals for M and 3 for g, so M is checked to 5e-4 relative (and 1e-4
//! absolute, the last printed digit) and g to 1e-3 absolute.

use hydro_pismc::plant::{gravity, mass_matrix, ArmParams};
use nalgebra::Vector3;

struct Row {
    theta_deg: [f64; 3],
    mp: f64,
    m_diag: [f64; 3],
    m23: f64,
    g: [f64; 3],
}

const ROWS: [Row; 4] = [
    Row {
        theta_deg: [0.0, 0.0, 0.0],
        mp: 0.0,
        m_diag: [0.4925, 1.8941, 0.0895],
        m23: 0.2346,
        g: [0.0, 0.0, 0.0],
    },
    Row {
        theta_deg: [0.0, -90.0, 0.0],
        mp: 10.0,
        m_diag: [9.7096, 9.3746, 1.9653],
        m23: 3.9805,
        g: [0.0, 120.083, 45.783],
    },
    Row {
        theta_deg: [0.0, -90.0, 45.0],
        mp: 10.0,
        m_diag: [7.5528, 8.1942, 1.9653],
        m23: 3.3902,
        g: [0.0, 106.673, 32.374],
    },
    Row {
        theta_deg: [0.0, -90.0, 45.0],
        mp: 0.0,
        m_diag: [2.1056, 1.8091, 0.0895],
        m23: 0.1921,
        g: [0.0, 34.271, 2.331],
    },
];

fn close_m(got: f64, want: f64) -> bool {
    (got - want).abs() <= (5e-4 * want.abs()).max(1e-4)
}

#[test]
fn model_md_section2_table() {
    let p = ArmParams::default();
    for row in &ROWS {
        let th = Vector3::from(row.theta_deg.map(f64::to_radians));
        let m = mass_matrix(&p, row.mp, &th);
        let g = gravity(&p, row.mp, &th);
        for i in 0..3 {
            assert!(
                close_m(m[(i, i)], row.m_diag[i]),
                "θ = {:?}, mp = {}: M{}{} = {} vs table {}",
                row.theta_deg,
                row.mp,
                i + 1,
                i + 1,
                m[(i, i)],
                row.m_diag[i]
            );
            assert!(
                (g[i] - row.g[i]).abs() <= 1e-3,
                "θ = {:?}, mp = {}: g{} = {} vs table {}",
                row.theta_deg,
                row.mp,
                i + 1,
                g[i],
                row.g[i]
            );
        }
        assert!(
            close_m(m[(1, 2)], row.m23),
            "M23 = {} vs {}",
            m[(1, 2)],
            row.m23
        );
        assert!(
            close_m(m[(2, 1)], row.m23),
            "M32 = {} vs {}",
            m[(2, 1)],
            row.m23
        );
        // §2: M12 = M21 = M13 = M31 = 0.
        for (r, c) in [(0, 1), (1, 0), (0, 2), (2, 0)] {
            assert_eq!(m[(r, c)], 0.0);
        }
    }
}
