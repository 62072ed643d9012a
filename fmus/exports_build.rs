//! The build script of every FMU crate: keeps the shared library's exports to the FMI 2.0 API
//! (see exports.map beside this file).
fn main() {
    let map = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../exports.map");
    println!("cargo:rerun-if-changed={}", map.display());
    println!(
        "cargo:rustc-cdylib-link-arg=-Wl,--version-script={}",
        map.display()
    );
}
