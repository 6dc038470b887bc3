//! A machine that is not the excavator, built from the generic pieces as a downstream user
//! would (issue 21): a truck-mounted crane on four outriggers (chassis heave, roll and pitch, a
//! slewed column, a boom and a jib, each held by a hydraulic cylinder), its static equilibrium
//! and its natural frequencies. Frames and coordinates are found by name; one import.
//!
//! `cargo run --release --example truck_crane`

use excavator_dynamics::prelude::*;

fn main() -> Result<()> {
    let y = Vec3::unit_y();
    let chain = SerialChain::builder()
        .supported_base(
            ["heave", "roll", "pitch"],
            RigidBody::cuboid(8000.0, Vec3::zeros(), 6.0, 2.4, 1.2),
        )
        // The column on the slewing ring, slewed by 30° (z is down: "up" is −z).
        .frame(
            "column",
            Transform::new(rot_z(30f64.to_radians()), Vec3::new(-1.0, 0.0, -0.6)),
            Joint::fixed(),
            RigidBody::cuboid(900.0, Vec3::new(0.0, 0.0, -0.7), 1.0, 1.0, 1.5),
        )
        .frame(
            "boom",
            Transform::from_translation(Vec3::new(0.0, 0.0, -1.5)),
            Joint::revolute(y),
            RigidBody::cuboid(1200.0, Vec3::new(3.0, 0.0, 0.0), 6.0, 0.5, 0.5),
        )
        .frame(
            "jib",
            Transform::from_translation(Vec3::new(6.0, 0.0, 0.0)),
            Joint::revolute(y),
            RigidBody::cuboid(400.0, Vec3::new(2.0, 0.0, 0.0), 4.0, 0.3, 0.3),
        )
        .build()?;
    let q0 = [0.0, 0.0, 0.0, 0.5, -0.8]; // boom raised 0.5 rad, jib folded down 0.8 rad
    let f = |name: &str| chain.frame_index(name); // no frame counting

    // Cylinders from their geometry; dead volumes and bulk modulus take the documented defaults.
    let boom_cylinder = HydraulicCylinder::at_pose(
        "boom_cylinder",
        CylinderSpec::builder(0.14, 0.09, 1.2, 1.6).build()?,
        Attachment::on_frame(f("column")?, Vec3::new(0.8, 0.0, -0.2)),
        Attachment::on_frame(f("boom")?, Vec3::new(2.0, 0.0, 0.3)),
        &q0, // locked at the pin distance of this pose when added to the system
    )?
    .with_damping(3e5)?;
    let jib_cylinder = HydraulicCylinder::at_pose(
        "jib_cylinder",
        CylinderSpec::builder(0.11, 0.07, 1.5, 3.0).build()?,
        Attachment::on_frame(f("boom")?, Vec3::new(3.0, 0.0, -0.4)),
        Attachment::on_frame(f("jib")?, Vec3::new(0.8, 0.0, -0.3)),
        &q0,
    )?
    .with_damping(1e5)?;

    let chassis = f("pitch")?;
    let mut crane = MechanicalSystem::new(chain);
    for (i, (x, y)) in [(2.5, 1.8), (2.5, -1.8), (-2.5, 1.8), (-2.5, -1.8)]
        .into_iter()
        .enumerate()
    {
        let pad = Vec3::new(x, y, 0.8); // unloaded at q = 0, 2 MN/m each
        crane.add_element(
            SupportSpring::new(format!("outrigger_{i}"), chassis, pad, 2e6, 0.8)?
                .with_damping(2e4)?,
        )?;
    }
    crane.add_element(boom_cylinder)?;
    crane.add_element(jib_cylinder)?;

    let eq = crane.static_equilibrium(&q0)?;
    print!("{eq}");
    if let Some((name, moved)) = eq.largest_displacement() {
        println!("largest move from the start: {name} by {moved:+.3e}");
    }
    let (m, k) = (
        crane.chain().mass_matrix(&eq.q)?,
        crane.rigidity_matrix(&eq.q)?,
    );
    let modal = ModalAnalysis::undamped(m.as_ref(), k.as_ref())?
        .with_coordinate_names(&eq.coordinate_names)?;
    println!("{modal}");
    Ok(())
}
