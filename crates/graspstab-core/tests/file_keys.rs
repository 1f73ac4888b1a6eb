//! `GraspFile::get`, `set`, `keys` and `suggest_key`: every number of a grasp file by its
//! key path, as the sweeps of the command line and the setters of Python use them.

mod file_support;

use file_support::*;
use graspstab_core::file::GraspFile;

fn example_1() -> GraspFile {
    must_load(&example("yamada-example-1.toml"))
}

#[test]
fn every_listed_key_can_be_read_and_written_back() {
    for path in example_files() {
        let mut file = must_load(&path);
        let keys = file.keys();
        assert!(!keys.is_empty());
        for key in &keys {
            let values = file
                .get(key)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            assert_eq!(values.len(), 1, "{key} is one number");
            // Writing a value back is a no-op for the grasp (symmetric stiffness entries
            // set their mirror, which holds the same value).
            let before = file.grasp.clone();
            file.set(key, values[0])
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            assert_eq!(file.get(key).unwrap(), values, "{key}");
            if !key.contains("angle") {
                assert_eq!(
                    file.grasp,
                    before,
                    "{}: setting {key} to its value changed the grasp",
                    path.display()
                );
            }
        }
    }
}

#[test]
fn wildcards_address_all_matching_numbers_in_file_order() {
    let mut file = example_1();
    assert_eq!(file.get("finger[*].joint[*].mass").unwrap().len(), 6);
    assert_eq!(
        file.get("finger[*].contact.object_curvature").unwrap(),
        vec![100.0, 100.0]
    );
    let q = file.get("finger[2].joint[*].position_deg").unwrap();
    assert!(
        (q[0] - 135.0).abs() < 1e-12 && (q[1] + 45.0).abs() < 1e-12,
        "{q:?}"
    );
    assert_eq!(file.set("finger[*].joint[*].mass", 0.08).unwrap(), 6);
    assert_eq!(file.get("finger[1].joint[3].mass").unwrap(), vec![0.08]);
    assert_eq!(file.set("gravity[*]", 0.0).unwrap(), 2);
    assert_eq!(
        file.set("finger[1].joint[1].position_deg", 30.0).unwrap(),
        1
    );
    assert!((file.grasp.fingers[0].joints[0].position - 30f64.to_radians()).abs() < 1e-15);
}

#[test]
fn balance_is_solved_again_and_the_object_frame_stays() {
    let mut file = example_1();
    let pose = file.grasp.object.pose;
    file.set("forces.grip", 4.0).unwrap();
    assert!((file.grasp.fingers[0].contact.force.x + 4.0).abs() < 1e-13);
    file.set("finger[*].joint[1].position_deg", 50.0).unwrap();
    assert_eq!(
        file.grasp.object.pose, pose,
        "the defaulted object pose is kept"
    );
    let err = file.set("finger[1].contact.force[0]", -3.0).unwrap_err();
    assert!(
        err.reason.contains("solved with forces.mode = \"balance\""),
        "{err}"
    );
}

#[test]
fn a_failed_set_changes_nothing_and_names_the_key() {
    let mut file = example_1();
    let before = file.clone();
    let err = file.set("finger[*].joint[*].mass", -1.0).unwrap_err();
    assert_eq!(err.key, "finger[*].joint[*].mass");
    assert!(
        err.reason
            .contains("finger[1].joint[1].mass: a link mass must be >= 0"),
        "{err}"
    );
    assert_eq!(file, before);
    let err = file
        .set("finger[1].contact.object_curvature", -200.0)
        .unwrap_err();
    assert!(err.reason.contains("κ_o + κ_f > 0"), "{err}");
    assert!(file
        .set("object.mass", f64::NAN)
        .unwrap_err()
        .reason
        .contains("not a finite number"));
    assert_eq!(file, before);
}

#[test]
fn wrong_keys_are_explained() {
    let file = example_1();
    let reason = |key: &str| file.get(key).unwrap_err().reason;
    assert!(reason("finger[3].base.x").contains("valid are 1..=2"));
    assert!(reason("finger[0].base.x").contains("valid are 1..=2"));
    assert!(reason("finger.base.x").contains("`finger` needs one index, e.g. `finger[1]`"));
    assert!(reason("finger[1].stiffness[0]").contains("needs two indices"));
    assert!(reason("finger[1].joint[1].mas").contains("did you mean `mass`?"));
    assert!(reason("objet.mass").contains("did you mean `object`?"));
    assert!(reason("finger[1].tip.curvature").contains("round tip"));
    assert!(reason("forces.grip[0]").contains("takes no index"));
    assert!(reason("finger[1.mass").contains("malformed key"));
    assert!(reason("finger[1].contact.friction").contains("gives no contact.friction"));
    assert_eq!(
        file.suggest_key("finger[1].joint[2].positon").as_deref(),
        Some("finger[1].joint[2].position")
    );
}

#[test]
fn full_stiffness_entries_stay_symmetric() {
    let mut file = must_load(&example("three-finger-prismatic.toml"));
    file.set("finger[3].stiffness[0][1]", 0.3).unwrap();
    let s = &file.grasp.fingers[2].stiffness;
    assert_eq!((s[(0, 1)], s[(1, 0)]), (0.3, 0.3));
    let err = file.set("finger[3].stiffness[0][1]", 10.0).unwrap_err();
    assert!(err.reason.contains("symmetric positive definite"), "{err}");
    assert_eq!(
        file.get("finger[2].joint[2].stiffness").unwrap(),
        vec![800.0]
    );
    assert!(file
        .get("finger[2].joint[2].position_deg")
        .unwrap_err()
        .reason
        .contains("prismatic"));
}
