//! Rotations about z and y: the links' frames of the independent arm models in
//! tests/plant_lagrangian.rs and tests/plant_load.rs (z up, joint 1 about z, the arm plane
//! Rz(θ1)'s x–z plane).

use nalgebra::Matrix3;

pub fn rz(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

pub fn ry(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}
