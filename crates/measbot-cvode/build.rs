//! Compiles the CVODE driver and links Debian's libsundials (package libsundials-dev).
fn main() {
    println!("cargo:rerun-if-changed=csrc/cvode_driver.c");
    cc::Build::new()
        .file("csrc/cvode_driver.c")
        .include("/usr/include")
        .warnings(false)
        .compile("measbot_cvode_driver");
    for lib in [
        "sundials_cvode",
        "sundials_nvecserial",
        "sundials_sunlinsoldense",
        "sundials_sunmatrixdense",
    ] {
        println!("cargo:rustc-link-lib={lib}");
    }
}
