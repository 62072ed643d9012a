//! The Rust an FMU's declaration turns into, written with quote and formatted with prettyplease:
//! the `vars` module (GUID, variable table, value-reference lookups, the `Io` block) and the
//! model's `FmuVariables` impl, whose get/set/check reach each field by a match arm on its value
//! reference. A field path that does not exist, or has the wrong type, fails to compile.

use super::scalars::Scalar;
use crate::fmi::declare::{Access, Causality, Enumeration, Fmu, Start, Type, Var};
use proc_macro2::{Ident, Span, TokenStream};
use quote::{format_ident, quote};

fn expr(text: &str) -> syn::Expr {
    syn::parse_str(text).unwrap_or_else(|e| panic!("{text}: not a Rust expression: {e}"))
}

fn ident(text: &str) -> Ident {
    Ident::new(text, Span::call_site())
}

/// `p_L` -> `p_l`, the field and getter name of a port.
fn snake(name: &str) -> Ident {
    ident(&name.replace('.', "_").to_ascii_lowercase())
}

fn value_type(ty: Type) -> TokenStream {
    match ty {
        Type::Real => quote!(ValueType::Real),
        Type::Boolean => quote!(ValueType::Boolean),
        // Enumerations travel through fmi2Get/SetInteger and share its value-reference space.
        Type::Integer | Type::Enumeration(_) => quote!(ValueType::Integer),
    }
}

fn float(x: f64) -> TokenStream {
    if x == f64::INFINITY {
        quote!(f64::INFINITY)
    } else if x == f64::NEG_INFINITY {
        quote!(f64::NEG_INFINITY)
    } else {
        let lit = proc_macro2::Literal::f64_suffixed(x);
        quote!(#lit)
    }
}

/// One generated [`Variable`]; `slot` is its place in the `Io` block (a Real input or output).
/// `feeds_output`: an output depends directly on this input.
fn table_row(s: &Scalar, slot: Option<usize>, feeds_output: bool) -> TokenStream {
    let name = &s.name;
    let vr = s.value_reference;
    let ty = value_type(s.ty);
    let causality = format_ident!("{}", format!("{:?}", s.causality));
    let variability = format_ident!("{}", format!("{:?}", s.variability));
    let initial = format_ident!("{}", format!("{:?}", s.effective_initial()));
    let start = match s.start {
        Some(x) => {
            let x = float(x);
            quote!(Some(#x))
        }
        None => quote!(None),
    };
    let (min, max) = s.range();
    // The finite bounds: `lo <= v <= hi` is "finite and in [min, max]" in two compares.
    let (lo, hi) = (float(min.max(-f64::MAX)), float(max.min(f64::MAX)));
    let (min, max) = (float(min), float(max));
    let io_slot = slot.map_or(u16::MAX, |n| u16::try_from(n).expect("few ports"));
    let checked = s.positive;
    quote! {
        Variable {
            name: #name,
            value_reference: #vr,
            value_type: #ty,
            causality: Causality::#causality,
            variability: Variability::#variability,
            initial: Initial::#initial,
            start: #start,
            min: #min,
            max: #max,
            lo: #lo,
            hi: #hi,
            settable: Variable::settable_states(
                Causality::#causality, Variability::#variability, Initial::#initial),
            io_slot: #io_slot,
            checked: #checked,
            feeds_output: #feeds_output,
        }
    }
}

/// `[u16; n]` indexed by value reference: the position in `of` of the scalar that has it.
fn index_table(scalars: &[(usize, &Scalar)]) -> (usize, Vec<u16>) {
    let n = scalars
        .iter()
        .map(|(_, s)| s.value_reference as usize + 1)
        .max()
        .unwrap_or(0);
    let mut table = vec![u16::MAX; n];
    for (i, s) in scalars {
        table[s.value_reference as usize] = u16::try_from(*i).expect("fewer than 65535 variables");
    }
    (n, table)
}

/// The generated file of one FMU.
pub fn model_code(fmu: &Fmu, scalars: &[Scalar], guid: &str) -> String {
    let id = fmu.model_identifier;
    let model = ident(id);
    let io_field = ident(fmu.io_field);
    // The inputs some output depends on directly (ModelStructure/Outputs).
    let feeding: Vec<&str> = scalars
        .iter()
        .filter(|s| s.causality == Causality::Output)
        .flat_map(|s| s.direct.iter().map(String::as_str))
        .collect();
    let mut next_slot = 0;
    let rows: Vec<TokenStream> = scalars
        .iter()
        .map(|s| {
            // Slots in XML order, as `io_block` numbers them.
            let slot = matches!(s.access, Access::Io).then(|| {
                next_slot += 1;
                next_slot - 1
            });
            let feeds = s.causality == Causality::Input && feeding.contains(&s.name.as_str());
            table_row(s, slot, feeds)
        })
        .collect();
    let indexed = |pick: fn(Type) -> bool| -> (usize, Vec<u16>) {
        let of: Vec<(usize, &Scalar)> = scalars
            .iter()
            .enumerate()
            .filter(|(_, s)| pick(s.ty))
            .collect();
        index_table(&of)
    };
    let (n_real, real_index) = indexed(|t| matches!(t, Type::Real));
    let (n_int, int_index) = indexed(|t| matches!(t, Type::Integer | Type::Enumeration(_)));
    let (n_bool, bool_index) = indexed(|t| matches!(t, Type::Boolean));
    let io = io_block(scalars);
    let access = access_impl(scalars);
    let description_file = format!("/{id}.xml");
    let references = reference_constants(scalars);
    let feedthrough = scalars
        .iter()
        .any(|s| s.causality == Causality::Output && !s.direct.is_empty());
    let model_exchange = fmu.model_exchange.is_some();
    let event_indicators = fmu
        .model_exchange
        .as_ref()
        .map_or(0, |me| me.event_indicators);
    let directional = fmu.directional_derivatives;
    let (state_vrs, derivative_vrs): (Vec<u32>, Vec<u32>) = super::scalars::states(scalars)
        .iter()
        .map(|&(x, d)| (scalars[x].value_reference, scalars[d].value_reference))
        .unzip();
    let file = quote! {
        /// Generated by build.rs from this FMU's interface declaration. Do not edit.
        #[allow(clippy::all, dead_code)]
        pub mod vars {
            use crate::fmi::variables::{Causality, Initial, ValueType, Variability, Variable};

            pub const MODEL_IDENTIFIER: &str = #id;
            pub const GUID: &str = #guid;
            /// The modelDescription.xml generated with this code (`modelDescription/` holds the
            /// committed copy; a test keeps them equal).
            pub const MODEL_DESCRIPTION: &str = include_str!(concat!(env!("OUT_DIR"), #description_file));

            /// Every variable, in the XML's order.
            pub static VARIABLES: &[Variable] = &[#(#rows),*];

            static REAL_INDEX: [u16; #n_real] = [#(#real_index),*];
            static INTEGER_INDEX: [u16; #n_int] = [#(#int_index),*];
            static BOOLEAN_INDEX: [u16; #n_bool] = [#(#bool_index),*];

            /// The variable with this value reference of this type: two table loads, since the
            /// layer looks one up for every value a caller gets or sets.
            #[inline]
            pub fn lookup(value_type: ValueType, vr: u32) -> Option<&'static Variable> {
                let by_reference: &[u16] = match value_type {
                    ValueType::Real => &REAL_INDEX,
                    ValueType::Integer => &INTEGER_INDEX,
                    ValueType::Boolean => &BOOLEAN_INDEX,
                };
                let index = *by_reference.get(usize::try_from(vr).ok()?)?;
                VARIABLES.get(usize::from(index))
            }

            #io

            /// The value references of each variable (an array's in element order), by name: the
            /// typed way for the model's code to name a variable.
            pub mod refs {
                #references
            }
        }

        // Generated: one arm per variable, whatever the count (a single-arm match included).
        #[allow(clippy::all)]
        impl crate::fmi::FmuVariables for #model {
            const MODEL_IDENTIFIER: &'static str = vars::MODEL_IDENTIFIER;
            const GUID: &'static str = vars::GUID;
            const VARIABLES: &'static [crate::fmi::variables::Variable] = vars::VARIABLES;
            const DIRECT_FEEDTHROUGH: bool = #feedthrough;
            const MODEL_EXCHANGE: bool = #model_exchange;
            const EVENT_INDICATORS: usize = #event_indicators;
            const STATE_REFERENCES: &'static [u32] = &[#(#state_vrs),*];
            const DERIVATIVE_REFERENCES: &'static [u32] = &[#(#derivative_vrs),*];
            const DIRECTIONAL_DERIVATIVES: bool = #directional;

            fn lookup(
                value_type: crate::fmi::variables::ValueType,
                vr: u32,
            ) -> Option<&'static crate::fmi::variables::Variable> {
                vars::lookup(value_type, vr)
            }

            #[inline]
            fn io_slot(vr: u32) -> Option<usize> {
                vars::io_slot(vr)
            }

            #[inline]
            fn io(&self) -> &[f64] {
                self.#io_field.as_slice()
            }

            #[inline]
            fn io_mut(&mut self) -> &mut [f64] {
                self.#io_field.as_mut_slice()
            }

            #access
        }
    };
    format(file)
}

/// `pub const THETA_M: [u32; 3] = [11, 12, 13];` for every variable (`DER_P_L` for `der(p_L)`).
fn reference_constants(scalars: &[Scalar]) -> TokenStream {
    let mut bases: Vec<(&str, Vec<u32>, bool)> = Vec::new();
    for s in scalars {
        match bases.iter_mut().find(|b| b.0 == s.base) {
            Some(b) => b.1.push(s.value_reference),
            None => bases.push((s.base, vec![s.value_reference], s.index.is_some())),
        }
    }
    let items = bases.iter().map(|(base, vrs, array)| {
        let name: String = base
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() {
                    c.to_ascii_uppercase()
                } else {
                    '_'
                }
            })
            .collect();
        let name = ident(name.trim_matches('_').replace("__", "_").as_str());
        let n = vrs.len();
        if *array {
            quote!(pub const #name: [u32; #n] = [#(#vrs),*];)
        } else {
            let vr = vrs[0];
            quote!(pub const #name: u32 = #vr;)
        }
    });
    quote!(#(#items)*)
}

fn format(tokens: TokenStream) -> String {
    let file: syn::File = syn::parse2(tokens).expect("generated code parses");
    prettyplease::unparse(&file)
}

/// `Io`, the flat block of Real inputs and outputs (slots in XML order), a getter per port,
/// `Outputs` with `Io::publish`, and `io_slot`. A model writes its outputs only as a whole
/// `Outputs` literal, so an output declared without code fails to compile.
fn io_block(scalars: &[Scalar]) -> TokenStream {
    let ports: Vec<&Scalar> = scalars
        .iter()
        .filter(|s| matches!(s.access, Access::Io))
        .collect();
    // (base, causality, slots in index order)
    let mut groups: Vec<(&str, Causality, Vec<usize>, bool)> = Vec::new();
    for (slot, s) in ports.iter().enumerate() {
        match groups.iter_mut().find(|g| g.0 == s.base) {
            Some(g) => g.2.push(slot),
            None => groups.push((s.base, s.causality, vec![slot], s.index.is_some())),
        }
    }
    let ty = |slots: &[usize], array: bool| {
        let n = slots.len();
        if array {
            quote!([f64; #n])
        } else {
            quote!(f64)
        }
    };
    let outputs: Vec<_> = groups.iter().filter(|g| g.1 == Causality::Output).collect();
    let output_fields = outputs.iter().map(|(base, _, slots, array)| {
        let f = snake(base);
        let t = ty(slots, *array);
        quote!(pub #f: #t)
    });
    let writes = outputs.iter().flat_map(|(base, _, slots, array)| {
        let f = snake(base);
        slots.iter().enumerate().map(move |(i, slot)| {
            if *array {
                quote!(self.0[#slot] = o.#f[#i];)
            } else {
                quote!(self.0[#slot] = o.#f;)
            }
        })
    });
    let getters = groups.iter().map(|(base, causality, slots, array)| {
        let f = snake(base);
        let t = ty(slots, *array);
        let doc = format!("`{base}` ({}).", format!("{causality:?}").to_lowercase());
        let value = if *array {
            quote!([#(self.0[#slots]),*])
        } else {
            let s = slots[0];
            quote!(self.0[#s])
        };
        quote! {
            #[doc = #doc]
            #[inline]
            pub fn #f(&self) -> #t { #value }
        }
    });
    let n = ports.len();
    let n_slot_table = ports
        .iter()
        .map(|s| s.value_reference as usize + 1)
        .max()
        .unwrap_or(0);
    let mut slot_by_vr = vec![u16::MAX; n_slot_table];
    for (slot, s) in ports.iter().enumerate() {
        slot_by_vr[s.value_reference as usize] = u16::try_from(slot).expect("few ports");
    }
    quote! {
        /// Number of Real inputs and outputs: the slots of [`Io`].
        pub const IO_LEN: usize = #n;

        /// The Real inputs and outputs in one flat block, slots in XML order: the FMI layer moves
        /// them by slot (one table load and one copy per value); the model reads them with the
        /// getters below and writes its outputs with [`Io::publish`].
        #[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
        pub struct Io(nalgebra::SVector<f64, IO_LEN>);

        impl Default for Io {
            fn default() -> Self {
                Io(nalgebra::SVector::zeros())
            }
        }

        /// Every Real output: what [`Io::publish`] writes.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Outputs {
            #(#output_fields),*
        }

        impl Io {
            pub fn as_slice(&self) -> &[f64] {
                self.0.as_slice()
            }

            pub fn as_mut_slice(&mut self) -> &mut [f64] {
                self.0.as_mut_slice()
            }

            /// Writes every output.
            #[inline]
            pub fn publish(&mut self, o: &Outputs) {
                #(#writes)*
            }

            #(#getters)*
        }

        /// Real value reference -> slot in [`Io`] (u16::MAX: not a Real input or output).
        static REAL_IO_SLOT: [u16; #n_slot_table] = [#(#slot_by_vr),*];

        /// The [`Io`] slot of a Real input or output (`None` for every other reference).
        #[inline]
        pub fn io_slot(vr: u32) -> Option<usize> {
            let slot = *REAL_IO_SLOT.get(usize::try_from(vr).ok()?)?;
            (slot != u16::MAX).then_some(usize::from(slot))
        }
    }
}

/// get/set/check of every variable outside the `Io` block, one match arm per value reference.
fn access_impl(scalars: &[Scalar]) -> TokenStream {
    let held: Vec<&Scalar> = scalars
        .iter()
        .filter(|s| !matches!(s.access, Access::Io))
        .collect();
    let of = |pick: fn(Type) -> bool| -> Vec<&Scalar> {
        held.iter().copied().filter(|s| pick(s.ty)).collect()
    };
    let reals = of(|t| matches!(t, Type::Real));
    let ints = of(|t| matches!(t, Type::Integer | Type::Enumeration(_)));
    let bools = of(|t| matches!(t, Type::Boolean));
    let settable = |s: &&Scalar| matches!(s.causality, Causality::Parameter | Causality::Input);

    let get = |list: &[&Scalar], convert: &dyn Fn(&Scalar, syn::Expr) -> TokenStream| {
        if list.is_empty() {
            return quote! { let _ = vr; None };
        }
        let arms = list.iter().map(|s| {
            let vr = s.value_reference;
            let value = convert(s, expr(&s.place()));
            quote!(#vr => #value,)
        });
        quote!(Some(match vr { #(#arms)* _ => return None, }))
    };
    let set = |list: &[&Scalar], convert: &dyn Fn(&Scalar, syn::Expr) -> TokenStream| {
        if !list.iter().any(settable) {
            return quote! { let _ = (vr, value); };
        }
        let arms = list.iter().copied().filter(settable).map(|s| {
            let vr = s.value_reference;
            let write = convert(s, expr(&s.place()));
            let then = s.then.map(|m| {
                let m = ident(m);
                quote!(self.#m();)
            });
            quote!(#vr => { #write #then })
        });
        quote!(match vr { #(#arms)* _ => {} })
    };
    let get_real = get(&reals, &|_, place| quote!(#place));
    let set_real = set(&reals, &|_, place| quote!(#place = value;));
    let get_int = get(&ints, &|s, place| match s.ty {
        Type::Enumeration(_) => quote!(crate::fmi::variables::EnumerationValue::to_i32(#place)),
        _ => quote!(#place),
    });
    let set_int = set(&ints, &|s, place| match s.ty {
        // The layer checked the value is one of the items.
        Type::Enumeration(_) => quote! {
            if let Some(v) = crate::fmi::variables::EnumerationValue::from_i32(value) {
                #place = v;
            }
        },
        _ => quote!(#place = value;),
    });
    let get_bool = get(&bools, &|_, place| quote!(#place));
    let set_bool = set(&bools, &|_, place| quote!(#place = value;));
    let positive: Vec<TokenStream> = reals
        .iter()
        .filter(|s| s.positive)
        .map(|s| {
            let vr = s.value_reference;
            let name = &s.name;
            quote!(#vr => crate::fmi::variables::positive(#name, value),)
        })
        .collect();
    let check = if positive.is_empty() {
        quote! { let _ = (vr, value); Ok(()) }
    } else {
        quote! { match vr { #(#positive)* _ => Ok(()) } }
    };
    quote! {
        fn get_real(&self, vr: u32) -> Option<f64> { #get_real }
        fn set_real(&mut self, vr: u32, value: f64) { #set_real }
        fn get_integer(&self, vr: u32) -> Option<i32> { #get_int }
        fn set_integer(&mut self, vr: u32, value: i32) { #set_int }
        fn get_boolean(&self, vr: u32) -> Option<bool> { #get_bool }
        fn set_boolean(&mut self, vr: u32, value: bool) { #set_bool }
        #[inline]
        fn check_real(&self, vr: u32, value: f64) -> Result<(), String> {
            #check
        }
    }
}

/// Each enumeration type as a Rust enum with the declared items, and its `EnumerationValue`.
pub fn enumerations(all: &[&Enumeration]) -> String {
    let types = all.iter().map(|e| {
        let name = ident(e.name);
        let doc = format!(
            "{} (generated from its declaration, FMI type `{}`).",
            e.description, e.name
        );
        let variants = e.items.iter().map(|(fmi, value, description, rust)| {
            let v = ident(rust);
            let doc = format!("`{fmi}` = {value}: {description}.");
            let value = proc_macro2::Literal::i32_unsuffixed(*value);
            quote!(#[doc = #doc] #v = #value)
        });
        let from = e.items.iter().map(|(_, value, _, rust)| {
            let v = ident(rust);
            quote!(#value => Some(#name::#v),)
        });
        let names = e.items.iter().map(|(fmi, _, _, rust)| {
            let v = ident(rust);
            quote!(#name::#v => #fmi,)
        });
        quote! {
            #[doc = #doc]
            #[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
            pub enum #name { #(#variants),* }

            impl #name {
                /// The item's name in the model description.
                pub fn name(self) -> &'static str {
                    match self { #(#names)* }
                }
            }

            impl crate::fmi::variables::EnumerationValue for #name {
                fn to_i32(self) -> i32 {
                    self as i32
                }
                fn from_i32(value: i32) -> Option<Self> {
                    match value { #(#from)* _ => None }
                }
            }
        }
    });
    format(quote! { #(#types)* })
}

/// `impl Default` of each parameter struct a shared declaration covers, from its starts:
/// `owners` maps a path's first segment (`arm`) to the struct's type (`crate::plant::ArmParams`).
/// Every field must be declared, or the struct literal fails to compile.
pub fn defaults(vars: &[Var], owners: &[(&str, &str)]) -> String {
    let impls = owners.iter().map(|(segment, ty)| {
        let ty: syn::Type = syn::parse_str(ty).expect("a type path");
        let fields = vars.iter().filter_map(|v| {
            let Access::Field(path) = v.access else {
                panic!("{}: a shared parameter needs a field", v.name)
            };
            let (first, field) = path.split_once('.')?;
            (first == *segment).then(|| {
                let field = ident(field);
                let start = match v.start {
                    Start::All(x) => float(x),
                    _ => panic!("{}: a shared parameter needs one start", v.name),
                };
                quote!(#field: #start)
            })
        });
        quote! {
            impl Default for #ty {
                fn default() -> Self {
                    Self { #(#fields),* }
                }
            }
        }
    });
    format(quote! { #(#impls)* })
}

/// `MODEL_DESCRIPTIONS`: every FMU's identifier, generated XML and GUID, for the test that keeps
/// `modelDescription/` equal to them.
pub fn description_list(all: &[(&str, String)]) -> String {
    let rows = all.iter().map(|(id, guid)| {
        let file = format!("/{id}.xml");
        quote!((#id, include_str!(concat!(env!("OUT_DIR"), #file)), #guid))
    });
    format(quote! {
        /// `(modelIdentifier, modelDescription.xml, GUID)` of every FMU, generated by build.rs.
        pub const MODEL_DESCRIPTIONS: &[(&str, &str, &str)] = &[#(#rows),*];
    })
}
