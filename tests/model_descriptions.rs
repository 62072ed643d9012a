//! The committed `modelDescription/*.xml` are exactly what build.rs generates from the interface
//! declarations (`src/fmus/*/interface.rs`), so an interface change shows up as a reviewable diff
//! of the XML. After changing a declaration, write the new XML with
//! `UPDATE_MODEL_DESCRIPTIONS=1 cargo test --test model_descriptions` and commit it.

use hydro_pismc::fmus::MODEL_DESCRIPTIONS;
use std::path::Path;

#[test]
fn committed_model_descriptions_are_the_generated_ones() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("modelDescription");
    let update = std::env::var_os("UPDATE_MODEL_DESCRIPTIONS").is_some();
    let mut stale = Vec::new();
    for (id, generated, _) in MODEL_DESCRIPTIONS {
        let path = dir.join(format!("{id}.xml"));
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        if committed != *generated {
            if update {
                std::fs::write(&path, generated).expect("writable modelDescription/");
            } else {
                stale.push(id);
            }
        }
    }
    assert!(
        stale.is_empty(),
        "modelDescription/ differs from the declarations for {stale:?}: run \
         `UPDATE_MODEL_DESCRIPTIONS=1 cargo test --test model_descriptions` and review the diff"
    );
    // Every XML there is one of ours: a removed FMU leaves no stale description behind.
    // (The FMI 3.0 twins live in modelDescription/fmi3/, checked below.)
    let mut files: Vec<String> = std::fs::read_dir(&dir)
        .expect("modelDescription/")
        .map(|e| e.expect("entry"))
        .filter(|e| e.path().is_file())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    let mut expected: Vec<String> = MODEL_DESCRIPTIONS
        .iter()
        .map(|(id, _, _)| format!("{id}.xml"))
        .collect();
    expected.sort();
    assert_eq!(files, expected);
}

/// The GUID is the hash of the description's text: the one in the XML is the one compiled into
/// the model (and so into its binary).
#[test]
fn each_description_carries_its_model_s_guid() {
    use hydro_pismc::fmi::FmuVariables;
    use hydro_pismc::fmus::pass_through::{PassThroughController, PassThroughPlant};
    use hydro_pismc::fmus::{HydraulicManipulator, PismcController};
    let models = [
        (
            HydraulicManipulator::MODEL_IDENTIFIER,
            HydraulicManipulator::GUID,
        ),
        (PismcController::MODEL_IDENTIFIER, PismcController::GUID),
        (PassThroughPlant::MODEL_IDENTIFIER, PassThroughPlant::GUID),
        (
            PassThroughController::MODEL_IDENTIFIER,
            PassThroughController::GUID,
        ),
    ];
    assert_eq!(models.len(), MODEL_DESCRIPTIONS.len());
    for (id, xml, guid) in MODEL_DESCRIPTIONS {
        let (_, model_guid) = models.iter().find(|(m, _)| m == id).expect("a model");
        assert_eq!(guid, model_guid, "{id}");
        assert!(xml.contains(&format!("guid=\"{guid}\"")), "{id}");
    }
}

/// The FMI 3.0 twins (codegen/xml3.rs, from the same declarations): `modelDescription/fmi3/`
/// holds exactly what build.rs generates (`UPDATE_MODEL_DESCRIPTIONS=1` writes them too), and
/// each carries its model's instantiation token.
#[test]
fn committed_fmi3_model_descriptions_are_the_generated_ones() {
    use hydro_pismc::fmi::fmi3::Fmi3Variables;
    use hydro_pismc::fmus::pass_through::{PassThroughController, PassThroughPlant};
    use hydro_pismc::fmus::{HydraulicManipulator, PismcController, MODEL_DESCRIPTIONS_FMI3};
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("modelDescription")
        .join("fmi3");
    let update = std::env::var_os("UPDATE_MODEL_DESCRIPTIONS").is_some();
    if update {
        std::fs::create_dir_all(&dir).expect("writable modelDescription/fmi3");
    }
    let mut stale = Vec::new();
    for (id, generated, token) in MODEL_DESCRIPTIONS_FMI3 {
        let path = dir.join(format!("{id}.xml"));
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        if committed != *generated {
            if update {
                std::fs::write(&path, generated).expect("writable modelDescription/fmi3/");
            } else {
                stale.push(id);
            }
        }
        assert!(generated.contains("fmiVersion=\"3.0\""), "{id}");
        assert!(
            generated.contains(&format!("instantiationToken=\"{token}\"")),
            "{id}"
        );
    }
    assert!(
        stale.is_empty(),
        "modelDescription/fmi3/ differs from the declarations for {stale:?}: run \
         `UPDATE_MODEL_DESCRIPTIONS=1 cargo test --test model_descriptions` and review the diff"
    );
    let mut files: Vec<String> = std::fs::read_dir(&dir)
        .expect("modelDescription/fmi3/")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    let mut expected: Vec<String> = MODEL_DESCRIPTIONS_FMI3
        .iter()
        .map(|(id, _, _)| format!("{id}.xml"))
        .collect();
    expected.sort();
    assert_eq!(files, expected);
    let tokens = [
        (
            HydraulicManipulator::MODEL_DESCRIPTION,
            HydraulicManipulator::INSTANTIATION_TOKEN,
        ),
        (
            PismcController::MODEL_DESCRIPTION,
            PismcController::INSTANTIATION_TOKEN,
        ),
        (
            PassThroughPlant::MODEL_DESCRIPTION,
            PassThroughPlant::INSTANTIATION_TOKEN,
        ),
        (
            PassThroughController::MODEL_DESCRIPTION,
            PassThroughController::INSTANTIATION_TOKEN,
        ),
    ];
    for (xml, token) in tokens {
        assert!(MODEL_DESCRIPTIONS_FMI3
            .iter()
            .any(|(_, x, t)| *x == xml && *t == token));
    }
}
