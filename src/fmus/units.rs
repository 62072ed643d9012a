//! The units the FMUs' variables are declared in (FMI 2.0 `UnitDefinitions`): SI base-unit
//! exponents and display units. Each modelDescription lists the ones its variables use, in this
//! order.

use crate::fmi::declare::Unit;

/// 180/π: radians to degrees.
const DEG: f64 = 57.29577951308232;

pub const UNITS: &[Unit] = &[
    Unit {
        name: "V",
        base: &[("kg", 1), ("m", 2), ("s", -3), ("A", -1)],
        display: &[],
    },
    Unit {
        name: "rad",
        base: &[("rad", 1)],
        display: &[("deg", DEG)],
    },
    Unit {
        name: "rad/s",
        base: &[("rad", 1), ("s", -1)],
        display: &[("deg/s", DEG)],
    },
    Unit {
        name: "rad/s2",
        base: &[("rad", 1), ("s", -2)],
        display: &[],
    },
    Unit {
        name: "Pa",
        base: &[("kg", 1), ("m", -1), ("s", -2)],
        display: &[("bar", 1e-05)],
    },
    Unit {
        name: "Pa/s",
        base: &[("kg", 1), ("m", -1), ("s", -3)],
        display: &[("bar/s", 1e-05)],
    },
    Unit {
        name: "N.m",
        base: &[("kg", 1), ("m", 2), ("s", -2)],
        display: &[],
    },
    Unit {
        name: "N",
        base: &[("kg", 1), ("m", 1), ("s", -2)],
        display: &[],
    },
    Unit {
        name: "m/s",
        base: &[("m", 1), ("s", -1)],
        display: &[],
    },
    Unit {
        name: "kg",
        base: &[("kg", 1)],
        display: &[],
    },
    Unit {
        name: "m",
        base: &[("m", 1)],
        display: &[],
    },
    Unit {
        name: "kg.m2",
        base: &[("kg", 1), ("m", 2)],
        display: &[],
    },
    Unit {
        name: "m/s2",
        base: &[("m", 1), ("s", -2)],
        display: &[],
    },
    Unit {
        name: "m3",
        base: &[("m", 3)],
        display: &[],
    },
    Unit {
        name: "m3/(s.Pa)",
        base: &[("kg", -1), ("m", 4), ("s", 1)],
        display: &[],
    },
    Unit {
        name: "m3/rad",
        base: &[("m", 3), ("rad", -1)],
        display: &[],
    },
    Unit {
        name: "N.m.s/rad",
        base: &[("kg", 1), ("m", 2), ("s", -1), ("rad", -1)],
        display: &[],
    },
    Unit {
        name: "N.m/rad",
        base: &[("kg", 1), ("m", 2), ("s", -2), ("rad", -1)],
        display: &[],
    },
    Unit {
        name: "N.m/rad3",
        base: &[("kg", 1), ("m", 2), ("s", -2), ("rad", -3)],
        display: &[],
    },
    Unit {
        name: "1",
        base: &[],
        display: &[],
    },
    Unit {
        name: "kg/m3",
        base: &[("kg", 1), ("m", -3)],
        display: &[],
    },
    Unit {
        name: "m/V",
        base: &[("kg", -1), ("m", -1), ("s", 3), ("A", 1)],
        display: &[],
    },
    Unit {
        name: "s",
        base: &[("s", 1)],
        display: &[],
    },
    Unit {
        name: "rad/s3",
        base: &[("rad", 1), ("s", -3)],
        display: &[],
    },
    Unit {
        name: "V/rad",
        base: &[("kg", 1), ("m", 2), ("s", -3), ("A", -1), ("rad", -1)],
        display: &[],
    },
    Unit {
        name: "1/s",
        base: &[("s", -1)],
        display: &[],
    },
];
