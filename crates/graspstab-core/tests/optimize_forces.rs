//! The force optimiser (`graspstab_core::optimize`).
#![cfg(all(feature = "optimize", feature = "toml"))]

mod file_support;

use file_support::example;
use graspstab_core::analysis::{analyse, Options};
use graspstab_core::file::load;
use graspstab_core::model::Grasp;
use graspstab_core::optimize::{optimize, scaled_margin, Objective, OptimizeOptions};

fn grasp(name: &str) -> Grasp {
    load(&example(name)).unwrap().grasp
}

#[test]
fn smoke() {
    for name in [
        "yamada-example-1.toml",
        "three-finger-prismatic.toml",
        "yamada-example-2.toml",
        "four-joint-redundant.toml",
        "two-joint-fingers.toml",
        "yamada-example-1-sliding.toml",
    ] {
        let g = grasp(name);
        let r = optimize(&g, &OptimizeOptions::default());
        match r {
            Ok(r) => {
                let own = scaled_margin(
                    &analyse(&g, &Options::default()).unwrap().stiffness,
                    r.length,
                );
                eprintln!("{name}: margin {:.6e} solver {:.6e} own {own:.6e} forces {:?} active {:?} status {:?} eq {} reasons {:?}", r.margin, r.solver_margin, r.forces.iter().map(|f| [f.x, f.y]).collect::<Vec<_>>(), r.active, r.solver, r.analysis.equilibrium, r.analysis.reasons.iter().map(|x| x.code()).collect::<Vec<_>>());
            }
            Err(e) => eprintln!("{name}: {e}"),
        }
    }
}
