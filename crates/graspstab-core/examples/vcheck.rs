use graspstab_core::analysis::sensitivity::sensitivity;
use graspstab_core::*;
use nalgebra::{DMatrix, Vector2};
use serde_json::Value;
fn pose(v: &Value) -> Pose { Pose::new(v["x"].as_f64().unwrap_or(0.0), v["y"].as_f64().unwrap_or(0.0), v["angle"].as_f64().unwrap_or(0.0)) }
fn v2(v: &Value) -> Vector2<f64> { Vector2::new(v[0].as_f64().unwrap(), v[1].as_f64().unwrap()) }
fn mat(v: &Value) -> Vec<Vec<f64>> { v.as_array().unwrap().iter().map(|r| r.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()).collect() }
fn relerr(a: &[f64], b: &[f64]) -> f64 { let m = b.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-300); a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max) / m }
fn main() {
    let dir = "/work/shared/vectors/yamada";
    let mut names: Vec<_> = std::fs::read_dir(dir).unwrap().filter_map(|e| { let p = e.unwrap().path(); (p.extension().unwrap() == "json").then_some(p) }).collect();
    names.sort();
    let mut worst = 0.0f64;
    for p in names {
        let d: Value = serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
        let i = &d["input"];
        let fingers: Vec<Finger> = i["finger"].as_array().unwrap().iter().enumerate().map(|(k, f)| {
            let joints: Vec<Joint> = f["joint"].as_array().unwrap().iter().map(|j| Joint::new(if j["type"] == "revolute" { JointKind::Revolute } else { JointKind::Prismatic }, pose(&j["offset"]), j["position"].as_f64().unwrap()).with_mass(j["mass"].as_f64().unwrap_or(0.0), [j["com"][0].as_f64().unwrap_or(0.0), j["com"][1].as_f64().unwrap_or(0.0)])).collect();
            let t = &f["tip"];
            let tip = if t.get("radius").is_some() { Fingertip::Round { offset: pose(&t["offset"]), contact_angle: t["contact_angle"].as_f64().unwrap(), radius: t["radius"].as_f64().unwrap() } } else { Fingertip::Frame { frame: pose(&t["frame"]), curvature: t["curvature"].as_f64().unwrap() } };
            let c = &f["contact"];
            let model = if c["model"] == "rolling" { ContactModel::Rolling } else { ContactModel::Sliding };
            let force = v2(&c["force"]);
            let mut fi = Finger::new(f["name"].as_str().map(String::from).unwrap_or(format!("finger-{}", k + 1)), pose(&f["base"]), joints, tip, Contact::new(model, c["object_curvature"].as_f64().unwrap(), [force.x, force.y]));
            let s = mat(&f["stiffness"]); let n = s.len();
            fi.stiffness = DMatrix::from_fn(n, n, |r, c| s[r][c]);
            fi
        }).collect();
        let o = &i["object"];
        let mut obj = Object::new(o["mass"].as_f64().unwrap(), pose(&o["pose"]));
        obj.com = v2(&o["com"]);
        let g = Grasp::new([i["gravity"][0].as_f64().unwrap(), i["gravity"][1].as_f64().unwrap()], obj, fingers);
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        let a = match analyse(&g, &Options::default()) { Ok(a) => a, Err(e) => { println!("{name}: ERR {e}"); continue; } };
        let out = &d["output"];
        let h: Vec<f64> = mat(&out["stiffness"]).concat();
        let mine: Vec<f64> = (0..3).flat_map(|r| (0..3).map(move |c| (r, c))).map(|(r, c)| a.stiffness[(r, c)]).collect();
        let eh = relerr(&mine, &h);
        let ev: Vec<f64> = out["eigenvalues"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
        let ee = relerr(a.eigenvalues.as_slice(), &ev);
        let mut ef = 0.0f64;
        for (k, fo) in out["fingers"].as_array().unwrap().iter().enumerate() {
            let fa = &a.fingers[k];
            let hk: Vec<f64> = mat(&fo["stiffness"]).concat();
            let mk: Vec<f64> = (0..3).flat_map(|r| (0..3).map(move |c| (r, c))).map(|(r, c)| fa.stiffness[(r, c)]).collect();
            ef = ef.max(relerr(&mk, &hk));
            let t: Vec<f64> = fo["joint_torques"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
            ef = ef.max(relerr(fa.joint_torques.as_slice(), &t));
            let sc: Vec<f64> = mat(&fo["stability_condition"]).concat();
            let msc: Vec<f64> = fa.condition.as_rows().concat();
            ef = ef.max(relerr(&msc, &sc));
            let w: Vec<f64> = fo["wrench"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
            ef = ef.max(relerr(fa.wrench.as_slice(), &w));
        }
        // derivatives
        let mut ed = 0.0f64;
        if let Ok(s) = sensitivity(&g, &a) {
            let dv = &d["derivatives"];
            if let Some(fl) = dv["fingers"].as_array() {
                for (k, fd) in fl.iter().enumerate() {
                    let fs = &s.fingers[k];
                    let m = |x: &nalgebra::Matrix3<f64>| -> Vec<f64> { (0..3).flat_map(|r| (0..3).map(move |c| (r, c))).map(|(r, c)| x[(r, c)]).collect() };
                    ed = ed.max(relerr(&m(&fs.d_stiffness_d_object_curvature), &mat(&fd["d_stiffness_d_kappa_o"]).concat()));
                    ed = ed.max(relerr(&m(&fs.d_stiffness_d_finger_curvature), &mat(&fd["d_stiffness_d_kappa_f"]).concat()));
                    ed = ed.max(relerr(&fs.d_condition_d_object_curvature.as_rows().concat(), &mat(&fd["d_stability_condition_d_kappa_o"]).concat()));
                    ed = ed.max(relerr(&fs.d_condition_d_finger_curvature.as_rows().concat(), &mat(&fd["d_stability_condition_d_kappa_f"]).concat()));
                }
            }
            let m = |x: &nalgebra::Matrix3<f64>| -> Vec<f64> { (0..3).flat_map(|r| (0..3).map(move |c| (r, c))).map(|(r, c)| x[(r, c)]).collect() };
            if dv.get("d_stiffness_d_object_mass").is_some() {
                ed = ed.max(relerr(&m(&s.d_stiffness_d_object_mass.unwrap()), &mat(&dv["d_stiffness_d_object_mass"]).concat()));
                ed = ed.max(relerr(&m(&s.d_stiffness_d_link_mass), &mat(&dv["d_stiffness_d_link_mass"]).concat()));
                let t = mat(&dv["d_joint_torques_d_link_mass"]);
                for k in 0..2 { ed = ed.max(relerr(s.fingers[k].d_joint_torques_d_link_mass.as_slice(), &t[k])); }
                let t = mat(&dv["d_joint_torques_d_object_mass"]);
                for k in 0..2 { ed = ed.max(relerr(s.fingers[k].d_joint_torques_d_object_mass.unwrap().as_slice(), &t[k])); }
                let c = dv["d_stability_condition_d_object_mass"].as_array().unwrap();
                for k in 0..2 { ed = ed.max(relerr(&s.fingers[k].d_condition_d_object_mass.clone().unwrap().as_rows().concat(), &mat(&c[k]).concat())); }
                let c = dv["d_stability_condition_d_link_mass"].as_array().unwrap();
                for k in 0..2 { ed = ed.max(relerr(&s.fingers[k].d_condition_d_link_mass.as_rows().concat(), &mat(&c[k]).concat())); }
            }
            if let Some(cc) = d["derivatives"].get("contact_condition_difference").and_then(|x| x.as_array()) {
                for c in cc { let k = c["finger"].as_u64().unwrap() as usize; ed = ed.max(relerr(&m(&s.fingers[k].contact_condition_difference.unwrap()), &mat(&c["difference"]).concat())); }
            }
        }
        let st = out["stable"].as_bool().unwrap();
        worst = worst.max(eh).max(ee).max(ef).max(ed);
        println!("{name:40} H {eh:.1e} eig {ee:.1e} fingers {ef:.1e} deriv {ed:.1e} stable {} (ref {st})", a.stable());
    }
    println!("worst {worst:.2e}");
}
