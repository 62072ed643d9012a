//! xorshift64*: a deterministic, dependency-free source of the tests' random states.

use nalgebra::Vector3;

pub struct Rng(pub u64);

impl Rng {
    pub fn next_f64(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (x >> 11) as f64 / (1u64 << 53) as f64
    }

    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }

    /// Each component uniform in [lo, hi], drawn in index order.
    pub fn vec3(&mut self, lo: f64, hi: f64) -> Vector3<f64> {
        self.vec3_in([lo; 3], [hi; 3])
    }

    /// Component i uniform in [lo[i], hi[i]], drawn in index order.
    pub fn vec3_in(&mut self, lo: [f64; 3], hi: [f64; 3]) -> Vector3<f64> {
        Vector3::from_fn(|i, _| self.uniform(lo[i], hi[i]))
    }
}
