use graspstab_core::{analyse, examples::yamada_example, Options};
fn main() {
    for (ex, m) in [(1u8, 0.5), (1, 0.0), (2, 0.5)] {
        let g = yamada_example(ex, m).unwrap();
        let a = analyse(&g, &Options::default()).unwrap();
        println!(
            "ex{ex} m={m}: eig {:?}\nH {}\nG {:?} stable {} {:?}",
            a.eigenvalues.as_slice(),
            a.stiffness,
            a.wrench.as_slice(),
            a.stable(),
            a.reasons
        );
        let f = &a.fingers[0];
        println!(
            "J {} tau_g {:?} Sg {} tau_s {:?} cond {:?} Hk {}",
            f.jacobian,
            f.gravity_torque.as_slice(),
            f.gravity_stiffness,
            f.joint_torques.as_slice(),
            f.condition,
            f.stiffness
        );
    }
}
