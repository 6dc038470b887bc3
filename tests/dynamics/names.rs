//! Lookups by name (issue 21): frames and coordinates of any chain, and the errors that list the
//! valid names. The expected names and indices come from the builder's input (the order in which
//! the frames were given), not from the code under test.

use excavator_dynamics::prelude::*;

/// Frame names in the order they are given to the builder, and whether each joint moves.
const FRAMES: [(&str, bool); 5] = [
    ("heave", true),
    ("roll", true),
    ("column", false),
    ("boom", true),
    ("jib", true),
];

fn chain() -> SerialChain {
    let mut b = SerialChain::builder();
    for (name, moving) in FRAMES {
        let joint = if moving {
            Joint::revolute(Vec3::unit_y())
        } else {
            Joint::fixed()
        };
        b = b.frame(
            name,
            Transform::from_translation(Vec3::new(1.0, 0.0, 0.0)),
            joint,
            RigidBody::point_mass(10.0, Vec3::new(0.5, 0.0, 0.0)),
        );
    }
    b.build().unwrap()
}

#[test]
fn frame_and_coordinate_indices_follow_the_order_of_the_builder() {
    let c = chain();
    let mut k = 0;
    for (i, (name, moving)) in FRAMES.iter().enumerate() {
        assert_eq!(c.frame_index(name).unwrap(), i, "{name}");
        if *moving {
            assert_eq!(c.coordinate_index(name).unwrap(), k, "{name}");
            k += 1;
        } else {
            assert!(c.coordinate_index(name).is_err(), "{name} is fixed");
        }
    }
}

#[test]
fn an_unknown_frame_lists_every_frame_name() {
    let e = chain().frame_index("bom").unwrap_err();
    let all: Vec<String> = FRAMES.iter().map(|(n, _)| n.to_string()).collect();
    assert_eq!(
        e,
        Error::UnknownName {
            what: "frame",
            name: "bom".into(),
            valid: all.clone(),
        }
    );
    let msg = e.to_string();
    assert!(msg.starts_with("unknown frame `bom`"), "{msg}");
    for n in &all {
        assert!(msg.contains(&format!("`{n}`")), "{msg} lacks {n}");
    }
}

#[test]
fn an_unknown_coordinate_lists_the_moving_frames_only() {
    // "column" is a frame but carries no coordinate: it is unknown as a coordinate, and the
    // list offers the moving frames in q order.
    let e = chain().coordinate_index("column").unwrap_err();
    let moving: Vec<String> = FRAMES
        .iter()
        .filter(|(_, m)| *m)
        .map(|(n, _)| n.to_string())
        .collect();
    match e {
        Error::UnknownName { what, name, valid } => {
            assert_eq!((what, name.as_str()), ("coordinate", "column"));
            assert_eq!(valid, moving);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_excavator_names_its_coordinates_as_coord_does() {
    let ex = Excavator::bth600();
    for c in Coord::ALL {
        assert_eq!(ex.coordinate_index(c.name()).unwrap(), c.index(), "{c}");
    }
    for i in 0..ex.n_frames() {
        assert_eq!(ex.frame_index(ex.frame_name(i)).unwrap(), i);
    }
    match ex.coordinate_index("psi").unwrap_err() {
        Error::UnknownName { valid, .. } => {
            let want: Vec<String> = Coord::ALL.iter().map(|c| c.name().to_string()).collect();
            assert_eq!(valid, want);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn duplicate_frame_names_are_refused_by_name() {
    let e = SerialChain::builder()
        .frame(
            "a",
            Transform::identity(),
            Joint::revolute(Vec3::unit_y()),
            RigidBody::point_mass(1.0, Vec3::unit_x()),
        )
        .frame(
            "a",
            Transform::identity(),
            Joint::revolute(Vec3::unit_y()),
            RigidBody::point_mass(1.0, Vec3::unit_x()),
        )
        .build()
        .unwrap_err();
    assert_eq!(
        e,
        Error::DuplicateName {
            what: "frame name",
            name: "a".into()
        }
    );
}

#[test]
fn other_unknown_names_list_the_valid_ones_too() {
    // A coordinate of the excavator's Pose/Coord parser and a parameter of the BTH-600.
    let e = "psi".parse::<Coord>().unwrap_err();
    assert!(e.to_string().contains("`gamma`"), "{e}");
    let mut p = ExcavatorParams::bth600();
    let e = p.set("boom.weight", 1.0).unwrap_err();
    match e {
        Error::UnknownName { valid, .. } => assert_eq!(valid, p.names()),
        other => panic!("{other:?}"),
    }
}
