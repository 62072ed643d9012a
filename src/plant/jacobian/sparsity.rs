//! The structural sparsity of [`super::PlantJacobian`]: which partials can be non-zero for some
//! state, command, load and parameter set (an FMU's ModelStructure dependencies, and which
//! directional derivatives an importer need not ask for).
//!
//! Why each zero is a zero:
//! - M12 = M13 = 0 (the waist decouples, MODEL.md §2): α1 and T1 see PL1 and τ_ext1 only, α2, α3
//!   and T2, T3 see PL2, PL3 and τ_ext2, τ_ext3 only.
//! - The waist's torque from a tip force is rp (−s1 f1 + c1 f2): no f3 (a vertical force has no
//!   moment about the vertical axis).
//! - ṖL_i depends on joint i's own ωm, PL and u only; nothing else has u (θ̈m has no feedthrough
//!   from the valve, §4).
//! - The tip's height does not turn with the waist: ∂p_z/∂θ1 = ∂v_z/∂θ1 = ∂v_z/∂θ̇1 = 0.
//!
//! Everything else is non-zero somewhere: θ1 reaches the joint torques through Jᵀ f_tip, each θm_i
//! its own joint through G + 3 Gn θm_i², the speeds all of α through c.

use nalgebra::SMatrix;

use super::{PlantSparsity, KNOWNS};

const FULL: [[bool; 3]; 3] = [[true; 3]; 3];
const NONE: [[bool; 3]; 3] = [[false; 3]; 3];
const DIAGONAL: [[bool; 3]; 3] = [
    [true, false, false],
    [false, true, false],
    [false, false, true],
];
/// The waist apart from the shoulder–elbow pair.
const WAIST_BLOCKS: [[bool; 3]; 3] = [
    [true, false, false],
    [false, true, true],
    [false, true, true],
];
/// α or T from f_tip: no waist torque from a vertical force.
const TIP_FORCE: [[bool; 3]; 3] = [[true, true, false], [true, true, true], [true, true, true]];
/// J's pattern (p_tip, v_tip): the height does not depend on θ1.
const TIP: [[bool; 3]; 3] = [[true, true, true], [true, true, true], [false, true, true]];

/// Which (unknown, known) partials can be non-zero: `true` where some point makes them so.
pub fn sparsity() -> PlantSparsity {
    // α and T share their pattern: ng T = Dm PL − Bm ωm − G θm − Gn θm³ − Jm α adds only diagonals.
    let joint = block([FULL, FULL, WAIST_BLOCKS, NONE, WAIST_BLOCKS, TIP_FORCE]);
    PlantSparsity {
        alpha_m: joint,
        p_rate: block([NONE, DIAGONAL, DIAGONAL, DIAGONAL, NONE, NONE]),
        tau: joint,
        p_tip: block([TIP, NONE, NONE, NONE, NONE, NONE]),
        v_tip: block([TIP, TIP, NONE, NONE, NONE, NONE]),
    }
}

/// A 3×18 pattern from its six 3×3 column groups (rows as written).
fn block(groups: [[[bool; 3]; 3]; 6]) -> SMatrix<bool, 3, KNOWNS> {
    SMatrix::from_fn(|r, c| groups[c / 3][r][c % 3])
}
