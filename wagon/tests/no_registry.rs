//! The studies without an installed registry: a registered name is an
//! error saying how to install one, not a panic, and a model file still
//! runs (it needs no registry). Its own test binary, so that no other test
//! has installed the registry in this process.

use studies::vehicle::{vehicle, vehicles};

#[test]
fn without_a_registry_a_registered_name_says_how_to_install_one() {
    for e in [vehicles().err(), vehicle("empty").err()] {
        let e = e.expect("no registry, no vehicles");
        assert!(
            e.contains("no wagon models are registered")
                && e.contains("studies::vehicle::install(vehicles::REGISTRY)"),
            "{e}"
        );
    }
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/wagon.model");
    let entry = vehicle(file).expect("a model file needs no registry");
    assert_eq!(entry.backend(), "jit");
}
