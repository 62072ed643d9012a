//! An FMU's declaration flattened into its scalar variables, in the XML's order: arrays split
//! into elements, shared parts placed at the FMU's value references and field, `{i}` filled in,
//! dependency names checked. Everything generated (XML and Rust) is written from this list.

use crate::fmi::declare::{
    Access, Causality, Dependencies, Fmu, Initial, Part, Start, Type, Var, Variability,
};

/// One `ScalarVariable`.
pub struct Scalar {
    pub name: String,
    pub value_reference: u32,
    pub ty: Type,
    pub causality: Causality,
    pub variability: Variability,
    /// As declared (`None`: the standard's default, not written to the XML).
    pub initial: Option<Initial>,
    pub start: Option<f64>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub positive: bool,
    pub unit: Option<&'static str>,
    pub display_unit: Option<&'static str>,
    pub description: String,
    /// The description of the whole array (`{i}` read as `i`): the FMI 3.0 twin's.
    pub array_description: String,
    /// The array's name and this element's 0-based index (`None` for a scalar).
    pub base: &'static str,
    pub index: Option<usize>,
    /// Where the value lives, the field path completed with the shared part's prefix.
    pub access: Access,
    pub path: String,
    pub then: Option<&'static str>,
    /// For an initial unknown: the names it depends on (the direct ones included).
    pub dependencies: Option<Vec<String>>,
    /// For an output or a state derivative: the inputs it depends on directly (empty: none).
    pub direct: Vec<String>,
    /// For an output or a state derivative: the continuous states it depends on.
    pub states: Vec<String>,
    /// For a state derivative: the name of the state it is the derivative of.
    pub derivative_of: Option<String>,
}

impl Scalar {
    /// The Rust place or expression of this element, relative to `self`.
    pub fn place(&self) -> String {
        match self.index {
            Some(i) => format!("self.{}[{i}]", self.path),
            None => format!("self.{}", self.path),
        }
    }

    /// `initial` as the standard defaults it (FMI 2.0 §2.2.7, table of causality × initial).
    pub fn effective_initial(&self) -> Initial {
        self.initial.unwrap_or(match self.causality {
            Causality::Parameter => Initial::Exact,
            Causality::CalculatedParameter | Causality::Output | Causality::Local => {
                Initial::Calculated
            }
            Causality::Input | Causality::Independent => Initial::None,
        })
    }

    /// The range the layer enforces: declared, or the type's.
    pub fn range(&self) -> (f64, f64) {
        let (lo, hi) = match self.ty {
            Type::Real => (f64::NEG_INFINITY, f64::INFINITY),
            Type::Boolean => (0.0, 1.0),
            Type::Integer => (f64::from(i32::MIN), f64::from(i32::MAX)),
            Type::Enumeration(e) => {
                let values = e.items.iter().map(|item| f64::from(item.1));
                (
                    values.clone().fold(f64::INFINITY, f64::min),
                    values.fold(f64::NEG_INFINITY, f64::max),
                )
            }
        };
        (self.min.unwrap_or(lo), self.max.unwrap_or(hi))
    }
}

/// Every scalar of `fmu`, in order. Panics (failing the build) with the variable's name on a
/// declaration that cannot be right: a start of the wrong length, an unknown dependency, a
/// value reference used twice, a Real input or output that is not in the `Io` block.
pub fn flatten(fmu: &Fmu) -> Vec<Scalar> {
    let mut out = Vec::new();
    for part in fmu.variables {
        match part {
            Part::Vars(vars) => {
                for v in *vars {
                    push(&mut out, v, v.vr, "", "", v.then, true);
                }
            }
            Part::Independent(vars) => {
                for v in *vars {
                    push(&mut out, v, v.vr, "", "", v.then, false);
                }
            }
            Part::Shared(shared) => {
                for v in shared.vars {
                    let then = v.then.or(shared.then);
                    let vr = shared.first_vr + v.vr;
                    push(
                        &mut out,
                        v,
                        vr,
                        shared.path,
                        shared.description_prefix,
                        then,
                        true,
                    );
                }
            }
        }
    }
    check(fmu, &out);
    out
}

fn push(
    out: &mut Vec<Scalar>,
    v: &Var,
    first_vr: u32,
    prefix: &str,
    description_prefix: &str,
    then: Option<&'static str>,
    keep_dependencies: bool,
) {
    let elements = if v.len == 0 { 1 } else { v.len };
    for k in 0..elements {
        let index = (v.len > 0).then_some(k);
        let fill = |s: &str| s.replace("{i}", &(k + 1).to_string());
        let start = match v.start {
            Start::None => None,
            Start::All(x) => Some(x),
            Start::PerElement(xs) => {
                assert_eq!(xs.len(), elements, "{}: one start per element", v.name);
                Some(xs[k])
            }
        };
        let names = |d: &Dependencies| -> Vec<String> {
            let each: &[&str] = match d.each {
                [] => &[],
                lists => {
                    assert_eq!(lists.len(), elements, "{}: one list per element", v.name);
                    lists[k]
                }
            };
            let mut names: Vec<String> = d.all.iter().map(|n| fill(n)).collect();
            names.extend(each.iter().map(|n| n.to_string()));
            names.sort();
            names.dedup();
            names
        };
        let (direct, states) = if keep_dependencies {
            (names(&v.direct), names(&v.states))
        } else {
            (Vec::new(), Vec::new())
        };
        let derivative_of = v
            .derivative_of
            .filter(|_| keep_dependencies)
            .map(|state| element_name(state, index));
        let dependencies = match (v.dependencies.unknown, keep_dependencies) {
            (false, _) => None,
            (true, false) => Some(Vec::new()),
            (true, true) => {
                let mut all = names(&v.dependencies);
                all.extend(direct.iter().cloned());
                all.sort();
                all.dedup();
                Some(all)
            }
        };
        let path = match v.access {
            Access::Io => String::new(),
            Access::Field(p) | Access::Get(p) if prefix.is_empty() => p.to_string(),
            Access::Field(p) | Access::Get(p) => format!("{prefix}.{p}"),
        };
        out.push(Scalar {
            name: element_name(v.name, index),
            value_reference: first_vr + k as u32,
            ty: v.ty,
            causality: v.causality,
            variability: v.variability,
            initial: v.initial,
            start,
            min: v.min,
            max: v.max,
            positive: v.positive,
            unit: v.unit,
            display_unit: v.display_unit,
            description: describe(v, description_prefix, &fill(v.description)),
            array_description: describe(v, description_prefix, &v.description.replace("{i}", "i")),
            base: v.name,
            index,
            access: v.access,
            path,
            then,
            dependencies,
            direct,
            states,
            derivative_of,
        });
    }
}

/// The structured name of element `index` (0-based) of `name`: `x[2]`, and `der(x[2])` for a
/// derivative declared as `der(x)` (FMI 2.0 §2.2.9).
fn element_name(name: &str, index: Option<usize>) -> String {
    let Some(i) = index else {
        return name.to_string();
    };
    match name.strip_prefix("der(").and_then(|n| n.strip_suffix(')')) {
        Some(inner) => format!("der({inner}[{}])", i + 1),
        None => format!("{name}[{}]", i + 1),
    }
}

/// The continuous states in the order of `ModelStructure/Derivatives` (the derivatives' order in
/// ModelVariables), each with its derivative: (state, derivative) positions in `scalars`.
pub fn states(scalars: &[Scalar]) -> Vec<(usize, usize)> {
    scalars
        .iter()
        .enumerate()
        .filter_map(|(d, s)| {
            let state = s.derivative_of.as_ref()?;
            let x = scalars
                .iter()
                .position(|t| &t.name == state)
                .expect("derivatives were checked");
            Some((x, d))
        })
        .collect()
}

/// The declared description, after the shared part's prefix; an enumeration's items follow
/// (`: 1 = name (description), ...`), the only place an FMI Integer can list them.
fn describe(v: &Var, prefix: &str, text: &str) -> String {
    let mut out = format!("{prefix}{text}");
    if let Type::Enumeration(e) = v.ty {
        let items: Vec<String> = e
            .items
            .iter()
            .map(|(name, value, description, _)| format!("{value} = {name} ({description})"))
            .collect();
        out.push_str(": ");
        out.push_str(&items.join(", "));
    }
    out
}

/// Value references below this index the generated lookup tables directly.
const MAX_VALUE_REFERENCE: u32 = 65_536;

fn check(fmu: &Fmu, scalars: &[Scalar]) {
    let id = fmu.model_identifier;
    let mut seen = std::collections::BTreeMap::new();
    for s in scalars {
        // Unique across all types, not only within one (which FMI 2.0 would allow): a tool that
        // keys variables by number alone cannot then mix up a Real and a Boolean.
        if let Some(other) = seen.insert(s.value_reference, &s.name) {
            panic!(
                "{id}: {other} and {} share valueReference {}; value references are unique \
                 across types here (Real 1-299, Integer 301-399, Boolean 401-499)",
                s.name, s.value_reference
            );
        }
        assert!(
            s.value_reference < MAX_VALUE_REFERENCE,
            "{id}: {} has valueReference {}; keep them below {MAX_VALUE_REFERENCE}",
            s.name,
            s.value_reference
        );
        let io = matches!(s.access, Access::Io);
        let real = matches!(s.ty, Type::Real);
        let allowed = match s.causality {
            Causality::Input => io == real,
            Causality::Output if real => io || matches!(s.access, Access::Get(_)),
            _ => !io,
        };
        assert!(
            allowed,
            "{id}: {}: Real inputs live in the Io block, Real outputs there or computed on read, \
             everything else in a field",
            s.name
        );
        let settable = matches!(s.causality, Causality::Parameter | Causality::Input);
        assert!(
            !(settable && matches!(s.access, Access::Get(_))),
            "{id}: {} can be set, so it needs a field, not an expression",
            s.name
        );
        assert!(
            !s.positive || matches!(s.ty, Type::Real),
            "{id}: {}: only a Real can be declared positive",
            s.name
        );
        assert!(
            s.direct.is_empty() || s.causality == Causality::Output || s.derivative_of.is_some(),
            "{id}: {}: only an output or a state derivative depends directly on inputs",
            s.name
        );
        if let Some(state) = &s.derivative_of {
            assert!(
                scalars.iter().any(|t| &t.name == state
                    && matches!(t.ty, Type::Real)
                    && t.variability == Variability::Continuous),
                "{id}: {} is the derivative of {state}, which is not a continuous Real of this FMU",
                s.name
            );
            assert!(
                fmu.model_exchange.is_some(),
                "{id}: {} is a state derivative but the FMU declares no Model Exchange",
                s.name
            );
        }
        for d in &s.states {
            assert!(
                scalars.iter().any(|t| t.derivative_of.as_ref() == Some(d)),
                "{id}: {} depends on the state {d}, which is no variable's derivative_of",
                s.name
            );
        }
        for d in &s.direct {
            assert!(
                scalars
                    .iter()
                    .any(|t| &t.name == d && t.causality == Causality::Input),
                "{id}: {} depends directly on {d}, which is not an input of this FMU",
                s.name
            );
        }
        for d in s.dependencies.iter().flatten() {
            assert!(
                scalars.iter().any(|t| &t.name == d),
                "{id}: {} depends on {d}, which is not a variable of this FMU",
                s.name
            );
        }
    }
}
