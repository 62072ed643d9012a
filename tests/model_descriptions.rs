//! The committed `modelDescription/*.xml` are exactly what build.rs generates from the interface
//! declarations (`src/fmus/*/interface.rs`), so an interface change shows up as a reviewable diff
//! of the XML. After changing a declaration, write the new XML with
//! `UPDATE_MODEL_DESCRIPTIONS=1 cargo test --test model_descriptions` and commit it.

use hydro_pismc::fmus::{hydraulic_manipulator, pass_through, pismc_controller};
use std::path::Path;

const GENERATED: [(&str, &str); 4] = [
    (
        hydraulic_manipulator::vars::MODEL_IDENTIFIER,
        hydraulic_manipulator::vars::MODEL_DESCRIPTION,
    ),
    (
        pismc_controller::vars::MODEL_IDENTIFIER,
        pismc_controller::vars::MODEL_DESCRIPTION,
    ),
    (
        pass_through::plant::vars::MODEL_IDENTIFIER,
        pass_through::plant::vars::MODEL_DESCRIPTION,
    ),
    (
        pass_through::controller::vars::MODEL_IDENTIFIER,
        pass_through::controller::vars::MODEL_DESCRIPTION,
    ),
];

#[test]
fn committed_model_descriptions_are_the_generated_ones() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("modelDescription");
    let update = std::env::var_os("UPDATE_MODEL_DESCRIPTIONS").is_some();
    let mut stale = Vec::new();
    for (id, generated) in GENERATED {
        let path = dir.join(format!("{id}.xml"));
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        if committed != generated {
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
    let mut files: Vec<String> = std::fs::read_dir(&dir)
        .expect("modelDescription/")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    let mut expected: Vec<String> = GENERATED
        .iter()
        .map(|(id, _)| format!("{id}.xml"))
        .collect();
    expected.sort();
    assert_eq!(files, expected);
}

/// The GUID is the hash of the description's text: the one in the XML is the one compiled in.
#[test]
fn the_guid_in_each_description_is_the_binary_s() {
    let guids = [
        hydraulic_manipulator::vars::GUID,
        pismc_controller::vars::GUID,
        pass_through::plant::vars::GUID,
        pass_through::controller::vars::GUID,
    ];
    for ((id, xml), guid) in GENERATED.iter().zip(guids) {
        assert!(xml.contains(&format!("guid=\"{guid}\"")), "{id}");
    }
}
