//! The 9 integrated states of MODEL.md §4: per joint θm, ωm = θ̇m, PL.

use nalgebra::{SVector, Vector3};
use serde::{Deserialize, Serialize};

/// Plant state, motor side. The same struct also carries its time derivative
/// (θ̇m, θ̈m, ṖL) as returned by [`super::derivatives`].
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct PlantState {
    /// θm: motor angles, rad.
    #[serde(with = "vec3")]
    pub theta_m: Vector3<f64>,
    /// ωm = θ̇m: motor speeds, rad/s.
    #[serde(with = "vec3")]
    pub omega_m: Vector3<f64>,
    /// PL: load pressures, Pa.
    #[serde(with = "vec3")]
    pub p_l: Vector3<f64>,
}

impl PlantState {
    /// Flat layout [θm1..3, ωm1..3, PL1..3] (the integrator's vector).
    pub fn to_vector(&self) -> SVector<f64, 9> {
        let mut v = SVector::<f64, 9>::zeros();
        v.fixed_rows_mut::<3>(0).copy_from(&self.theta_m);
        v.fixed_rows_mut::<3>(3).copy_from(&self.omega_m);
        v.fixed_rows_mut::<3>(6).copy_from(&self.p_l);
        v
    }

    /// Inverse of [`PlantState::to_vector`].
    pub fn from_vector(v: &SVector<f64, 9>) -> Self {
        Self {
            theta_m: v.fixed_rows::<3>(0).into_owned(),
            omega_m: v.fixed_rows::<3>(3).into_owned(),
            p_l: v.fixed_rows::<3>(6).into_owned(),
        }
    }

    /// θ = ng θm: link angles, rad.
    pub fn link_angles(&self, ng: f64) -> Vector3<f64> {
        self.theta_m * ng
    }

    /// θ̇ = ng ωm: link speeds, rad/s.
    pub fn link_velocities(&self, ng: f64) -> Vector3<f64> {
        self.omega_m * ng
    }

    /// True when every entry is finite (the plant's failure test).
    pub fn is_finite(&self) -> bool {
        self.to_vector().iter().all(|x| x.is_finite())
    }
}

/// Serde adapter: a `Vector3<f64>` as `[f64; 3]`.
///
/// The crate's nalgebra is built without its `serde-serialize` feature, so the vectors go
/// through plain arrays (which is also the most compact encoding for postcard).
pub(crate) mod vec3 {
    use nalgebra::Vector3;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(v: &Vector3<f64>, s: S) -> Result<S::Ok, S::Error> {
        let a: [f64; 3] = (*v).into();
        a.serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vector3<f64>, D::Error> {
        <[f64; 3]>::deserialize(d).map(Vector3::from)
    }
}
