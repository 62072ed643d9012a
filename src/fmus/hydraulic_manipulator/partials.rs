//! fmi2GetDirectionalDerivative of the plant: the exact Jacobian ([`PlantJacobian`]) at the
//! current state and inputs, its rows and columns named by the generated value references.

use super::vars::refs;
use super::HydraulicManipulator;
use crate::plant::jacobian::{self, PlantJacobian};
use crate::plant::Reach;
use nalgebra::{SMatrix, Vector3};

/// Where an unknown's row of the Jacobian is: a scaled unit row (the states themselves and the
/// link-side θ = ng θm, θ̇ = ng ωm), or a row of one of the computed blocks.
enum Row<'a> {
    Unit { column: usize, scale: f64 },
    Block(&'a SMatrix<f64, 3, { jacobian::KNOWNS }>, usize),
}

/// The column of a known (a continuous state or an input), `None` for anything else.
fn column(vr: u32) -> Option<usize> {
    let groups = [
        (refs::THETA_M, jacobian::THETA_M),
        (refs::OMEGA_M, jacobian::OMEGA_M),
        (refs::P_L, jacobian::P_L),
        (refs::U, jacobian::U),
        (refs::TAU_EXT, jacobian::TAU_EXT),
        (refs::F_TIP, jacobian::F_TIP),
    ];
    groups
        .iter()
        .find_map(|(vrs, first)| vrs.iter().position(|&r| r == vr).map(|i| first + i))
}

/// The last Jacobian with the point it is of (state, u, τ_ext, f_tip, by bits): a host asks one
/// seed direction per call, often all at one point, and the Jacobian costs several right-hand
/// sides. Emptied when a parameter changes ([`HydraulicManipulator::parameters_changed`]).
#[derive(Clone, Debug, Default)]
pub(super) struct JacobianCache(std::cell::RefCell<Option<([u64; 18], PlantJacobian)>>);

impl JacobianCache {
    pub(super) fn clear(&self) {
        self.0.replace(None);
    }
}

impl HydraulicManipulator {
    /// The point the Jacobian is of, by bits.
    fn jacobian_point(&self) -> [u64; 18] {
        let x = self.plant.state.to_vector();
        let inputs = [self.io.u(), self.io.tau_ext(), self.io.f_tip()];
        core::array::from_fn(|i| {
            if i < 9 {
                x[i].to_bits()
            } else {
                inputs[(i - 9) / 3][(i - 9) % 3].to_bits()
            }
        })
    }

    /// `f` of the Jacobian at the current state under the held inputs (cached per point).
    fn with_jacobian<R>(&self, f: impl FnOnce(&PlantJacobian) -> R) -> R {
        let point = self.jacobian_point();
        let mut cache = self.jacobian_cache.0.borrow_mut();
        if !matches!(cache.as_ref(), Some((at, _)) if *at == point) {
            let u = Vector3::from(self.io.u());
            let load = self.load();
            let x = &self.plant.state;
            let reach = Reach::of(&self.plant.params.arm);
            let j = match &self.prepared {
                Some(p) => PlantJacobian::of(p.dynamics(), &reach, x, &u, &load),
                None => PlantJacobian::at(&self.plant.params, x, &u, &load),
            };
            *cache = Some((point, j));
        }
        let (_, j) = cache.as_ref().expect("filled above");
        f(j)
    }

    /// `out[k] = Σ_j ∂unknowns[k]/∂knowns[j] · seed[j]` (the layer checked every reference is a
    /// Real output or state derivative, resp. an input or state, and the seeds finite).
    pub(super) fn directional(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), String> {
        self.with_jacobian(|j| -> Result<(), String> {
            let ng = self.plant.params.actuator.ng;
            let columns = knowns
                .iter()
                .map(|&vr| {
                    column(vr).ok_or_else(|| format!("no Jacobian column for vKnown_ref {vr}"))
                })
                .collect::<Result<Vec<_>, _>>()?;
            let in_group = |group: &[u32; 3], vr: u32| group.iter().position(|&r| r == vr);
            for (o, &vr) in out.iter_mut().zip(unknowns) {
                let row = if let Some(i) = in_group(&refs::THETA_M, vr) {
                    Row::Unit {
                        column: jacobian::THETA_M + i,
                        scale: 1.0,
                    }
                } else if let Some(i) = in_group(&refs::OMEGA_M, vr) {
                    Row::Unit {
                        column: jacobian::OMEGA_M + i,
                        scale: 1.0,
                    }
                } else if let Some(i) = in_group(&refs::P_L, vr) {
                    Row::Unit {
                        column: jacobian::P_L + i,
                        scale: 1.0,
                    }
                } else if let Some(i) = in_group(&refs::THETA, vr) {
                    Row::Unit {
                        column: jacobian::THETA_M + i,
                        scale: ng,
                    }
                } else if let Some(i) = in_group(&refs::OMEGA, vr) {
                    Row::Unit {
                        column: jacobian::OMEGA_M + i,
                        scale: ng,
                    }
                } else if let Some(i) = in_group(&refs::ALPHA_M, vr) {
                    Row::Block(&j.alpha_m, i)
                } else if let Some(i) = in_group(&refs::DER_P_L, vr) {
                    Row::Block(&j.p_rate, i)
                } else if let Some(i) = in_group(&refs::TAU, vr) {
                    Row::Block(&j.tau, i)
                } else if let Some(i) = in_group(&refs::P_TIP, vr) {
                    Row::Block(&j.p_tip, i)
                } else if let Some(i) = in_group(&refs::V_TIP, vr) {
                    Row::Block(&j.v_tip, i)
                } else {
                    return Err(format!("no Jacobian row for vUnknown_ref {vr}"));
                };
                *o = columns
                    .iter()
                    .zip(seed)
                    .map(|(&c, &s)| {
                        s * match row {
                            Row::Unit { column, scale } => {
                                if column == c {
                                    scale
                                } else {
                                    0.0
                                }
                            }
                            Row::Block(m, r) => m[(r, c)],
                        }
                    })
                    .sum();
            }
            Ok(())
        })
    }
}
