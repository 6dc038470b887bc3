//! The "Trees and URDF import" section of the API contract (`shared/API.md`), line by line.

use super::support::data_path;
use excavator_dynamics::prelude::*;
use excavator_dynamics::spatial::Vec3;
use excavator_dynamics::{dynamics, urdf, Workspace};

#[test]
fn the_contract_compiles_and_holds() -> excavator_dynamics::Result<()> {
    let xml = std::fs::read_to_string(data_path("ur5/ur5_robot.urdf")).unwrap();
    let tree: KinematicTree = urdf::from_str(&xml)?;
    let from_file = urdf::from_file(data_path("ur5/ur5_robot.urdf"))?;
    assert_eq!(from_file, tree);
    assert_eq!(tree.gravity(), Vec3::new(0.0, 0.0, -9.80665));
    let tree = tree.with_gravity(Vec3::new(0.0, 0.0, -9.80665));
    let n = tree.dof();
    assert_eq!(n, 6);
    assert_eq!(tree.coordinate_name(0), "shoulder_pan_joint");
    assert_eq!(tree.parent(1), Some(0));
    assert_eq!(tree.parent(0), None);
    let q = vec![0.3; n];
    let qd = vec![-0.2; n];
    let a = tree.mass_matrix(&q)?;
    assert_eq!((a.nrows(), a.ncols()), (n, n));
    let h: Vec<f64> = tree.nonlinear_effects(&q, &qd)?;

    let mut ws = Workspace::new(&tree);
    dynamics::mass_matrix(&tree, &mut ws, &q)?;
    assert_eq!(ws.mass_matrix_ref().to_owned(), a);
    dynamics::nonlinear_effects(&tree, &mut ws, &q, &qd)?;
    assert_eq!(ws.bias(), &h[..]);
    let tau = vec![1.0; n];
    let mut qdd = vec![0.0; n];
    dynamics::forward_dynamics(&tree, &mut ws, &q, &qd, &tau, &mut qdd)?;
    assert!(qdd.iter().all(|x| x.is_finite()));
    Ok(())
}
