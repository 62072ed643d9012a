//! The build script of every FMU crate: keeps the shared library's exports to the FMI 2.0 API.
//!
//! - ELF (linux64): the version script exports.map beside this file. rustc passes its own version
//!   script too; GNU ld refuses two ("anonymous version tag cannot be combined with other version
//!   tags"), lld merges them, so the link goes through lld (`-fuse-ld=lld`: rustc's bundled lld on
//!   x86_64, Debian's `lld` for a gcc driver such as aarch64-linux-gnu-gcc; zig's linker, under
//!   cargo-zigbuild, is lld-based and keeps the last script, which is why exports.map is complete).
//! - PE (win64, MinGW's GNU ld): no timestamp in the image, so the same inputs give the same
//!   bytes. The exports: rustc's .def file, from which the linker wrapper fmus/mingw-link.sh
//!   (.cargo/config.toml) removes fmi-sys's importer-side `callback_log`.
//! - Mach-O (darwin64) and anything else: rustc's own export list; the packager checks the result.
//!
//! With the crate's `fmi3` feature the binary is the FMU's FMI 3.0 twin (`export_fmu3!`) and its
//! ELF export list is exports3.map (the 75 fmi3 functions).
fn main() {
    let list = if std::env::var_os("CARGO_FEATURE_FMI3").is_some() {
        "../exports3.map"
    } else {
        "../exports.map"
    };
    let map = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(list);
    println!("cargo:rerun-if-changed={}", map.display());
    let os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    let env = std::env::var("CARGO_CFG_TARGET_ENV").unwrap_or_default();
    match (os.as_str(), env.as_str()) {
        ("linux", _) => {
            println!("cargo:rustc-cdylib-link-arg=-fuse-ld=lld");
            println!(
                "cargo:rustc-cdylib-link-arg=-Wl,--version-script={}",
                map.display()
            );
        }
        ("windows", "gnu") => {
            println!("cargo:rustc-cdylib-link-arg=-Wl,--no-insert-timestamp");
        }
        _ => {}
    }
}
