//! Reads every `modelDescription/*.xml` (the single source of truth for variables) and generates,
//! per FMU, `OUT_DIR/<modelIdentifier>_variables.rs`: the GUID, the variable metadata table the
//! FMI layer checks every call against, one enum per value type whose variants the model code
//! must match exhaustively, and `Io`, the flat block of Real inputs and outputs that fmi2GetReal
//! and fmi2SetReal move by slot (outputs written only as a whole `Outputs` struct). A variable
//! added to the XML without code, or code naming a variable the XML lacks, therefore fails the
//! build. The GUID is a hash of the XML's content; a stale one fails the build too, with the
//! value to write.

use serde::Deserialize;
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::{env, fs, path::Path};

#[derive(Deserialize)]
struct ModelDescription {
    #[serde(rename = "@guid")]
    guid: String,
    #[serde(rename = "CoSimulation")]
    co_simulation: CoSimulation,
    #[serde(rename = "TypeDefinitions", default)]
    type_definitions: Option<TypeDefinitions>,
    #[serde(rename = "ModelVariables")]
    model_variables: ModelVariables,
}

#[derive(Deserialize)]
struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: String,
}

#[derive(Deserialize)]
struct TypeDefinitions {
    #[serde(rename = "SimpleType", default)]
    simple_types: Vec<SimpleType>,
}

#[derive(Deserialize)]
struct SimpleType {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "Enumeration")]
    enumeration: Option<EnumerationType>,
}

#[derive(Deserialize)]
struct EnumerationType {
    #[serde(rename = "Item", default)]
    items: Vec<EnumItem>,
}

#[derive(Deserialize)]
struct EnumItem {
    #[serde(rename = "@value")]
    value: i32,
}

#[derive(Deserialize)]
struct ModelVariables {
    #[serde(rename = "ScalarVariable", default)]
    variables: Vec<ScalarVariable>,
}

#[derive(Deserialize)]
struct ScalarVariable {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@causality")]
    causality: Option<String>,
    #[serde(rename = "@variability")]
    variability: Option<String>,
    #[serde(rename = "@initial")]
    initial: Option<String>,
    #[serde(rename = "Real")]
    real: Option<TypeAttrs>,
    #[serde(rename = "Integer")]
    integer: Option<TypeAttrs>,
    #[serde(rename = "Boolean")]
    boolean: Option<TypeAttrs>,
    #[serde(rename = "Enumeration")]
    enumeration: Option<TypeAttrs>,
}

#[derive(Deserialize)]
struct TypeAttrs {
    #[serde(rename = "@start")]
    start: Option<String>,
    #[serde(rename = "@min")]
    min: Option<String>,
    #[serde(rename = "@max")]
    max: Option<String>,
    #[serde(rename = "@declaredType")]
    declared_type: Option<String>,
}

fn main() {
    let dir = Path::new("modelDescription");
    println!("cargo:rerun-if-changed=modelDescription");
    let mut paths: Vec<_> = fs::read_dir(dir)
        .expect("modelDescription/ must exist")
        .map(|e| e.expect("readable directory entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "xml"))
        .collect();
    paths.sort();
    let out_dir = env::var("OUT_DIR").expect("cargo sets OUT_DIR");
    for path in paths {
        println!("cargo:rerun-if-changed={}", path.display());
        let text = fs::read_to_string(&path).expect("readable XML");
        let md: ModelDescription = quick_xml::de::from_str(&text)
            .unwrap_or_else(|e| panic!("{}: not a valid modelDescription: {e}", path.display()));
        check_guid(&path, &text, &md.guid);
        let code = generate(&path, &md);
        let out = Path::new(&out_dir).join(format!(
            "{}_variables.rs",
            md.co_simulation.model_identifier
        ));
        fs::write(out, code).expect("writable OUT_DIR");
    }
}

/// The GUID is the SHA-256 of the XML with the guid attribute's value blanked, so any edit to the
/// description changes it and an FMU binary can never be paired with another XML.
fn content_guid(text: &str, guid: &str) -> String {
    let blanked = text.replacen(&format!("guid=\"{guid}\""), "guid=\"\"", 1);
    let hash = Sha256::digest(blanked.as_bytes());
    let h: String = hash.iter().take(16).map(|b| format!("{b:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &h[0..8],
        &h[8..12],
        &h[12..16],
        &h[16..20],
        &h[20..32]
    )
}

fn check_guid(path: &Path, text: &str, guid: &str) {
    let expected = content_guid(text, guid);
    if guid != expected {
        panic!(
            "{}: guid is stale; the content hash says guid=\"{expected}\" (write that into the XML)",
            path.display()
        );
    }
}

/// A variable as a member of its generated enum variant: value reference and 0-based index.
type Member = (u32, Option<usize>);

/// `theta_m[2]` -> (`theta_m`, Some(1)); `payload` -> (`payload`, None).
fn split_name(name: &str) -> (String, Option<usize>) {
    if let Some(open) = name.find('[') {
        let index: usize = name[open + 1..name.len() - 1]
            .parse()
            .unwrap_or_else(|_| panic!("variable {name}: array index must be a number"));
        assert!(index >= 1, "variable {name}: FMI array indices start at 1");
        (name[..open].to_string(), Some(index - 1))
    } else {
        (name.to_string(), None)
    }
}

/// `theta_m` -> `ThetaM`, `integrator.max_step` -> `IntegratorMaxStep`, `p_L` -> `PL`.
fn variant_name(base: &str) -> String {
    base.split(['_', '.'])
        .filter(|s| !s.is_empty())
        .map(|s| {
            let mut c = s.chars();
            let first = c.next().expect("non-empty").to_ascii_uppercase();
            std::iter::once(first).chain(c).collect::<String>()
        })
        .collect()
}

fn rust_f64(s: &str) -> String {
    let v: f64 = s
        .trim()
        .parse()
        .unwrap_or_else(|_| panic!("not a real number: {s}"));
    format!("{v:?}")
}

/// Value references index the generated lookup tables directly, so they must stay small.
const MAX_VALUE_REFERENCE: u32 = 65_536;

fn generate(path: &Path, md: &ModelDescription) -> String {
    let enums: BTreeMap<&str, (i32, i32)> = md
        .type_definitions
        .iter()
        .flat_map(|t| &t.simple_types)
        .filter_map(|t| {
            let e = t.enumeration.as_ref()?;
            let lo = e.items.iter().map(|i| i.value).min()?;
            let hi = e.items.iter().map(|i| i.value).max()?;
            Some((t.name.as_str(), (lo, hi)))
        })
        .collect();

    let mut table = String::new();
    // API type -> (value reference, index in VARIABLES)
    let mut dense_index: BTreeMap<&str, Vec<(u32, usize)>> = BTreeMap::new();
    // (type enum, variant) -> its members' (value reference, array index)
    let mut variants: BTreeMap<(&str, String), Vec<Member>> = BTreeMap::new();
    let mut seen = BTreeMap::new();
    // The Real inputs and outputs, in document order: the slots of the generated `Io` block.
    let mut io: Vec<IoMember> = Vec::new();
    for v in &md.model_variables.variables {
        let (kind, attrs) = match (&v.real, &v.integer, &v.boolean, &v.enumeration) {
            (Some(a), None, None, None) => ("Real", a),
            (None, Some(a), None, None) => ("Integer", a),
            (None, None, Some(a), None) => ("Boolean", a),
            (None, None, None, Some(a)) => ("Enumeration", a),
            _ => panic!(
                "{}: variable {} needs exactly one of Real, Integer, Boolean, Enumeration",
                path.display(),
                v.name
            ),
        };
        // Enumerations travel through fmi2Get/SetInteger and share its value-reference space.
        let api = if kind == "Enumeration" {
            "Integer"
        } else {
            kind
        };
        // Unique across all types, not only within one (which FMI 2.0 would allow): a tool that
        // keys variables by number alone cannot then mix up a Real and a Boolean.
        if let Some(other) = seen.insert(v.value_reference, v.name.clone()) {
            panic!(
                "{}: {} and {} share valueReference {}; value references are unique across \
                 types here (Real 1-299, Integer 301-399, Boolean 401-499)",
                path.display(),
                other,
                v.name,
                v.value_reference
            );
        }
        let causality = v.causality.as_deref().unwrap_or("local");
        let variability = v.variability.as_deref().unwrap_or("continuous");
        let initial = v.initial.as_deref().unwrap_or(match causality {
            "parameter" => "exact",
            "calculatedParameter" | "output" | "local" => "calculated",
            _ => "none",
        });
        let (mut min, mut max) = match kind {
            "Real" => ("f64::NEG_INFINITY".to_string(), "f64::INFINITY".to_string()),
            "Boolean" => ("0.0".to_string(), "1.0".to_string()),
            _ => ("-2147483648.0".to_string(), "2147483647.0".to_string()),
        };
        if kind == "Enumeration" {
            let declared = attrs
                .declared_type
                .as_deref()
                .unwrap_or_else(|| panic!("enumeration {} needs declaredType", v.name));
            let (lo, hi) = enums
                .get(declared)
                .unwrap_or_else(|| panic!("enumeration type {declared} is not defined"));
            min = format!("{lo:?}.0");
            max = format!("{hi:?}.0");
        }
        if let Some(m) = &attrs.min {
            min = rust_f64(m);
        }
        if let Some(m) = &attrs.max {
            max = rust_f64(m);
        }
        let start = match (&attrs.start, kind) {
            (None, _) => "None".to_string(),
            (Some(s), "Boolean") => format!(
                "Some({})",
                if s.trim() == "true" || s.trim() == "1" {
                    "1.0"
                } else {
                    "0.0"
                }
            ),
            (Some(s), _) => format!("Some({})", rust_f64(s)),
        };
        writeln!(
            table,
            "    Variable {{ name: {:?}, value_reference: {}, value_type: ValueType::{api}, \
             causality: Causality::{causality}, variability: Variability::{variability}, \
             initial: Initial::{initial}, \
             start: {start}, min: {min}, max: {max}, settable: Variable::settable_states(\
             Causality::{causality}, Variability::{variability}, Initial::{initial}) }},",
            v.name,
            v.value_reference,
            causality = variant_name(causality),
            variability = variant_name(variability),
            initial = variant_name(initial),
        )
        .expect("write to String");
        assert!(
            v.value_reference < MAX_VALUE_REFERENCE,
            "{}: {} has valueReference {}; keep them below {MAX_VALUE_REFERENCE} so the \
             generated lookup tables stay small",
            path.display(),
            v.name,
            v.value_reference
        );
        dense_index
            .entry(api)
            .or_default()
            .push((v.value_reference, seen.len() - 1));
        let (base, index) = split_name(&v.name);
        if api == "Real" && matches!(causality, "input" | "output") {
            io.push(IoMember {
                vr: v.value_reference,
                base: base.clone(),
                index,
                causality: causality.to_string(),
            });
        }
        variants
            .entry((api, variant_name(&base)))
            .or_default()
            .push((v.value_reference, index));
    }

    let mut code = format!(
        "// Generated by build.rs from {}. Do not edit.\n\
         use crate::fmi::variables::{{Causality, Initial, ValueType, Variability, Variable}};\n\n\
         pub const MODEL_IDENTIFIER: &str = {:?};\n\
         pub const GUID: &str = {:?};\n\n\
         /// Every variable of the XML, in document order.\n\
         pub static VARIABLES: &[Variable] = &[\n{table}];\n\n\
         /// The variable with this value reference of this type: two table loads, since the\n\
         /// layer looks one up for every value a caller gets or sets.\n\
         #[inline]\n\
         pub fn lookup(value_type: ValueType, vr: u32) -> Option<&'static Variable> {{\n\
         \x20   let by_reference: &[u16] = match value_type {{\n\
         \x20       ValueType::Real => &REAL_INDEX,\n\
         \x20       ValueType::Integer => &INTEGER_INDEX,\n\
         \x20       ValueType::Boolean => &BOOLEAN_INDEX,\n\
         \x20   }};\n\
         \x20   let index = *by_reference.get(usize::try_from(vr).ok()?)?;\n\
         \x20   VARIABLES.get(usize::from(index))\n}}\n\n\
         /// The name of the Real variable with this value reference (\"\" if there is none).\n\
         #[allow(dead_code)]\n\
         pub fn real_name(vr: u32) -> &'static str {{\n\
         \x20   lookup(ValueType::Real, vr).map_or(\"\", |v| v.name)\n}}\n",
        path.display(),
        md.co_simulation.model_identifier,
        md.guid
    );
    for api in ["Real", "Integer", "Boolean"] {
        let indexed = dense_index.get(api).map_or(&[][..], Vec::as_slice);
        let mut by_vr = vec![u16::MAX; indexed.iter().map(|m| m.0 as usize + 1).max().unwrap_or(0)];
        for &(vr, index) in indexed {
            by_vr[vr as usize] = u16::try_from(index).expect("fewer than 65535 variables");
        }
        writeln!(
            code,
            "\n/// {api} value reference -> index in VARIABLES ({} = none).\n\
             static {}_INDEX: [u16; {}] = {by_vr:?};",
            u16::MAX,
            api.to_ascii_uppercase(),
            by_vr.len()
        )
        .expect("write");

        // Real inputs and outputs live in the `Io` block, not in the model's getter and setter.
        let is_io =
            |variant: &str| api == "Real" && io.iter().any(|m| variant_name(&m.base) == variant);
        let all_of_type: Vec<_> = variants.iter().filter(|((a, _), _)| *a == api).collect();
        let of_type: Vec<_> = all_of_type
            .iter()
            .copied()
            .filter(|((_, variant), _)| !is_io(variant))
            .collect();
        writeln!(
            code,
            "\n/// The {api} variables; arrays carry their 0-based index.\n\
             #[derive(Clone, Copy, Debug, PartialEq, Eq)]\npub enum {api} {{"
        )
        .expect("write");
        for ((_, variant), members) in &of_type {
            let is_array = members[0].1.is_some();
            if members.iter().any(|m| m.1.is_some() != is_array) {
                panic!("{}: {variant} mixes array and scalar names", path.display());
            }
            if is_array {
                let mut idx: Vec<_> = members.iter().map(|m| m.1.expect("array")).collect();
                idx.sort();
                assert!(
                    idx.iter().enumerate().all(|(i, j)| i == *j),
                    "{}: array {variant} must have indices 1..=n without gaps",
                    path.display()
                );
                writeln!(code, "    {variant}(usize),").expect("write");
            } else {
                writeln!(code, "    {variant},").expect("write");
            }
        }
        let mut by_vr: Vec<String> = Vec::new();
        for ((_, variant), members) in &of_type {
            for (vr, index) in members.iter() {
                let vr = *vr as usize;
                if by_vr.len() <= vr {
                    by_vr.resize(vr + 1, "None".into());
                }
                by_vr[vr] = match index {
                    Some(i) => format!("Some({api}::{variant}({i}))"),
                    None => format!("Some({api}::{variant})"),
                };
            }
        }
        writeln!(
            code,
            "}}\n\n/// {api} value reference -> variable (`None`: no {api} variable has it).\n\
             static {upper}_BY_REFERENCE: [Option<{api}>; {n}] = [{list}];\n\n\
             impl {api} {{\n    #[inline]\n    pub fn from_value_reference(vr: u32) -> Option<Self> {{\n\
             \x20       *{upper}_BY_REFERENCE.get(usize::try_from(vr).ok()?)?\n    }}\n}}",
            upper = api.to_ascii_uppercase(),
            n = by_vr.len(),
            list = by_vr.join(", "),
        )
        .expect("write");
        for ((_, variant), members) in &all_of_type {
            if members[0].1.is_some() {
                writeln!(
                    code,
                    "/// Length of the `{variant}` array in the XML.\n#[allow(dead_code)]\npub const {}_LEN: usize = {};",
                    variant.to_ascii_uppercase(),
                    members.len()
                )
                .expect("write");
            }
        }
    }
    code.push_str(&generate_io(&io));
    code
}

/// A Real input or output: a slot of the generated `Io` block.
struct IoMember {
    vr: u32,
    base: String,
    index: Option<usize>,
    causality: String,
}

/// `Io`, the flat block of Real inputs and outputs (slots in document order), a getter per
/// input or output, `Outputs` with `Io::publish`, and `io_slot`, the value reference -> slot table
/// fmi2GetReal/SetReal index by. A model writes its outputs only as a whole `Outputs` literal, so
/// an output added to the XML without code fails the build, as a variable missing from a match does.
fn generate_io(io: &[IoMember]) -> String {
    // (base, causality, slots in index order, is an array)
    let mut groups: Vec<(&str, &str, Vec<usize>, bool)> = Vec::new();
    for (slot, m) in io.iter().enumerate() {
        match groups.iter_mut().find(|g| g.0 == m.base) {
            Some(g) => g.2.push(slot),
            None => groups.push((&m.base, &m.causality, vec![slot], m.index.is_some())),
        }
    }
    for g in &mut groups {
        g.2.sort_by_key(|&slot| io[slot].index);
    }
    let field = |base: &str| base.replace('.', "_").to_ascii_lowercase();
    let ty = |slots: &[usize], array: bool| {
        if array {
            format!("[f64; {}]", slots.len())
        } else {
            "f64".to_string()
        }
    };
    let mut code = format!(
        "\n/// Number of Real inputs and outputs: the slots of [`Io`].\n\
         pub const IO_LEN: usize = {n};\n\n\
         /// The Real inputs and outputs in one flat block, slots in document order: the FMI layer\n\
         /// moves them by slot (one table load and one copy per value); the model reads them with\n\
         /// the getters below and writes its outputs with [`Io::publish`].\n\
         #[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]\n\
         pub struct Io(nalgebra::SVector<f64, IO_LEN>);\n\n\
         impl Default for Io {{\n    fn default() -> Self {{\n        Io(nalgebra::SVector::zeros())\n    }}\n}}\n\n\
         /// Every Real output: what [`Io::publish`] writes.\n\
         #[derive(Clone, Copy, Debug, PartialEq)]\npub struct Outputs {{\n",
        n = io.len()
    );
    for (base, _, slots, array) in groups.iter().filter(|g| g.1 == "output") {
        writeln!(code, "    pub {}: {},", field(base), ty(slots, *array)).expect("write");
    }
    code.push_str(
        "}\n\n#[allow(dead_code)]\nimpl Io {\n\
         \x20   pub fn as_slice(&self) -> &[f64] {\n        self.0.as_slice()\n    }\n\n\
         \x20   pub fn as_mut_slice(&mut self) -> &mut [f64] {\n        self.0.as_mut_slice()\n    }\n\n\
         \x20   /// Writes every output.\n    #[inline]\n    pub fn publish(&mut self, o: &Outputs) {\n",
    );
    for (base, _, slots, array) in groups.iter().filter(|g| g.1 == "output") {
        for (i, slot) in slots.iter().enumerate() {
            let value = if *array {
                format!("o.{}[{i}]", field(base))
            } else {
                format!("o.{}", field(base))
            };
            writeln!(code, "        self.0[{slot}] = {value};").expect("write");
        }
    }
    code.push_str("    }\n");
    for (base, causality, slots, array) in &groups {
        let value = if *array {
            let reads: Vec<String> = slots.iter().map(|s| format!("self.0[{s}]")).collect();
            format!("[{}]", reads.join(", "))
        } else {
            format!("self.0[{}]", slots[0])
        };
        writeln!(
            code,
            "\n    /// `{base}` ({causality}).\n    #[inline]\n    pub fn {}(&self) -> {} {{\n        {value}\n    }}",
            field(base),
            ty(slots, *array)
        )
        .expect("write");
    }
    code.push_str("}\n");
    let mut slot_by_vr = vec![u16::MAX; io.iter().map(|m| m.vr as usize + 1).max().unwrap_or(0)];
    for (slot, m) in io.iter().enumerate() {
        slot_by_vr[m.vr as usize] =
            u16::try_from(slot).expect("fewer than 65535 inputs and outputs");
    }
    writeln!(
        code,
        "\n/// Real value reference -> slot in [`Io`] ({} = not a Real input or output).\n\
         static REAL_IO_SLOT: [u16; {}] = {slot_by_vr:?};\n\n\
         /// The [`Io`] slot of a Real input or output (`None` for every other reference).\n\
         #[inline]\npub fn io_slot(vr: u32) -> Option<usize> {{\n\
         \x20   let slot = *REAL_IO_SLOT.get(usize::try_from(vr).ok()?)?;\n\
         \x20   (slot != u16::MAX).then_some(usize::from(slot))\n}}",
        u16::MAX,
        slot_by_vr.len()
    )
    .expect("write");
    code
}
