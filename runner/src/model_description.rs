//! The few facts of a `modelDescription.xml` the runner needs: identifier, GUID, and each
//! variable's name, value reference, type and causality.

use std::collections::HashMap;

use quick_xml::events::Event;
use quick_xml::{Reader, XmlVersion};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ValueType {
    Real,
    /// Integer or Enumeration: both travel through fmi2Get/SetInteger.
    Integer,
    Boolean,
    String,
}

#[derive(Clone, Debug)]
pub struct Variable {
    pub value_reference: u32,
    pub value_type: ValueType,
    pub causality: String,
}

#[derive(Clone, Debug)]
pub struct ModelDescription {
    pub model_identifier: String,
    pub guid: String,
    pub variables: HashMap<String, Variable>,
}

impl ModelDescription {
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut reader = Reader::from_str(text);
        let mut model_identifier = None;
        let mut guid = None;
        let mut variables = HashMap::new();
        // The ScalarVariable being read: (name, value reference, causality).
        let mut current: Option<(String, u32, String)> = None;
        loop {
            let event = reader
                .read_event()
                .map_err(|e| format!("modelDescription.xml: {e}"))?;
            match event {
                Event::Start(ref e) | Event::Empty(ref e) => {
                    let attr = |key: &str| -> Result<Option<String>, String> {
                        for a in e.attributes() {
                            let a = a.map_err(|e| format!("modelDescription.xml: {e}"))?;
                            if a.key.as_ref() == key {
                                let v = a
                                    .normalized_value(XmlVersion::Explicit1_0)
                                    .map_err(|e| format!("modelDescription.xml: {e}"))?;
                                return Ok(Some(v.into_owned()));
                            }
                        }
                        Ok(None)
                    };
                    match e.name().as_ref() {
                        "fmiModelDescription" => guid = attr("guid")?,
                        "CoSimulation" => model_identifier = attr("modelIdentifier")?,
                        "ScalarVariable" => {
                            let name = attr("name")?.ok_or("ScalarVariable without a name")?;
                            let vr = attr("valueReference")?
                                .ok_or_else(|| format!("{name}: no valueReference"))?
                                .parse()
                                .map_err(|e| format!("{name}: valueReference: {e}"))?;
                            let causality = attr("causality")?.unwrap_or_else(|| "local".into());
                            current = Some((name, vr, causality));
                        }
                        tag @ ("Real" | "Integer" | "Enumeration" | "Boolean" | "String") => {
                            if let Some((name, vr, causality)) = current.take() {
                                let value_type = match tag {
                                    "Real" => ValueType::Real,
                                    "Boolean" => ValueType::Boolean,
                                    "String" => ValueType::String,
                                    _ => ValueType::Integer,
                                };
                                variables.insert(
                                    name,
                                    Variable {
                                        value_reference: vr,
                                        value_type,
                                        causality,
                                    },
                                );
                            }
                        }
                        _ => {}
                    }
                }
                Event::Eof => break,
                _ => {}
            }
        }
        Ok(ModelDescription {
            model_identifier: model_identifier.ok_or("no CoSimulation modelIdentifier")?,
            guid: guid.ok_or("no guid")?,
            variables,
        })
    }

    pub fn variable(&self, name: &str) -> Result<&Variable, String> {
        self.variables
            .get(name)
            .ok_or_else(|| format!("{}: no variable named {name:?}", self.model_identifier))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_plant_xml() {
        let text = include_str!("../../modelDescription/HydraulicManipulator.xml");
        let md = ModelDescription::parse(text).unwrap();
        assert_eq!(md.model_identifier, "HydraulicManipulator");
        assert!(md.guid.starts_with('{'));
        let u = md.variable("u[2]").unwrap();
        assert_eq!((u.value_reference, u.value_type), (2, ValueType::Real));
        assert_eq!(u.causality, "input");
        let b = md.variable("limit_excursion[1]").unwrap();
        assert_eq!(b.value_type, ValueType::Boolean);
        assert!(md.variable("nope").is_err());
    }

    #[test]
    fn reads_the_controller_law_as_integer() {
        let text = include_str!("../../modelDescription/PismcController.xml");
        let md = ModelDescription::parse(text).unwrap();
        let law = md.variable("law").unwrap();
        assert_eq!(
            (law.value_reference, law.value_type),
            (301, ValueType::Integer)
        );
        assert_eq!(md.variable("u[1]").unwrap().causality, "output");
    }
}
