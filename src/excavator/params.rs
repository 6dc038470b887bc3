//! [`ExcavatorParams`]: every physical number of the excavator model, named, with its unit.
//!
//! The numbers are plain public fields grouped by part; in addition every scalar has a dotted
//! name (`"boom.mass"`, `"boom.com.x"`, `"supports[2].stiffness"`, `"arm_cylinder.bore"`, ...)
//! through which [`ExcavatorParams::get`], [`ExcavatorParams::set`] and
//! [`ExcavatorParams::names`] reach it, so a parameter fit can vary any subset of the set by
//! name. [`ExcavatorParams::bth600`] is the default set; `docs/model.md` gives the source of each
//! number.
//!
//! The sets are generic over the scalar (`f64` by default): an `ExcavatorParams<Dual<f64>>`
//! ([`ExcavatorParams::map_named`]) carries the derivative of every number with respect to a
//! parameter, and the excavator's one builder turns it into a machine in dual numbers, from
//! which [`sensitivity`](crate::sensitivity) takes the exact derivatives.

use super::layout::{diagonal_stance, BaseStiffness};
use crate::chain::RigidBody;
use crate::elements::LinkageBranch;
use crate::error::{check_finite, check_non_negative, check_positive, Error, Result};
use crate::reference::{A_PRINTED, A_SCALE, B_PRINTED, B_SCALE};
use crate::spatial::{Mat3, Scalar, Vec3};

/// Mass, mass centre and central inertia tensor of one part, in the part's own frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyParams<T = f64> {
    /// Mass, kg.
    pub mass: T,
    /// Mass centre `(x, y, z)` in the part's frame, m.
    pub com: [T; 3],
    /// Central inertia tensor in the part's frame axes, kg·m²:
    /// `[ixx, iyy, izz, ixy, ixz, iyz]` with the products `ixy` = $I_{xy}$ (the tensor's
    /// off-diagonal entries, i.e. $-\int xy\,dm$).
    pub inertia: [T; 6],
}

impl BodyParams {
    /// Checks the part as [`ExcavatorParams::validate`] checks the part `name`: finite
    /// numbers, a positive mass (non-negative if `may_be_empty`, as for the payload) and a
    /// physical inertia tensor. Allocates nothing unless it fails.
    pub(crate) fn validate_as(&self, name: &str, may_be_empty: bool) -> Result<()> {
        let mut first_bad: Option<Error> = None;
        let mut copy = *self;
        copy.visit(Name::root(name), &mut |n, v| {
            if first_bad.is_none() && !v.is_finite() {
                first_bad = Some(Error::invalid(n.to_string(), *v, "must be finite"));
            }
        });
        match first_bad {
            Some(e) => Err(e),
            None => self.check_physical(name, may_be_empty),
        }
    }

    /// The checks of a finite part: the mass and the principal moments' signs, the inertia
    /// tensor ([`RigidBody::validate`](crate::chain::RigidBody::validate)).
    fn check_physical(&self, name: &str, may_be_empty: bool) -> Result<()> {
        let field = format_args!("{name}.mass");
        if may_be_empty {
            check_non_negative(field, self.mass)?;
        } else {
            check_positive(field, self.mass)?;
        }
        for (i, c) in ["ixx", "iyy", "izz"].iter().enumerate() {
            check_non_negative(format_args!("{name}.{c}"), self.inertia[i])?;
        }
        self.rigid_body().validate(name)
    }

    /// A part with principal axes along its frame: inertia `diag(ixx, iyy, izz)`.
    pub const fn principal(mass: f64, com: [f64; 3], ixx: f64, iyy: f64, izz: f64) -> Self {
        BodyParams {
            mass,
            com,
            inertia: [ixx, iyy, izz, 0.0, 0.0, 0.0],
        }
    }
}

impl<T: Scalar> BodyParams<T> {
    /// The part as a [`RigidBody`] in its frame.
    pub fn rigid_body(&self) -> RigidBody<T> {
        let [ixx, iyy, izz, ixy, ixz, iyz] = self.inertia;
        RigidBody::new(
            self.mass,
            Vec3::from_array(self.com),
            Mat3::from_rows([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]]),
        )
    }

    /// The part with `f` applied to each number.
    pub fn map<U: Scalar>(&self, f: impl Fn(T) -> U) -> BodyParams<U> {
        BodyParams {
            mass: f(self.mass),
            com: self.com.map(&f),
            inertia: self.inertia.map(&f),
        }
    }

    fn visit(&mut self, prefix: Name<'_>, f: &mut dyn FnMut(Name<'_>, &mut T)) {
        f(prefix.then("mass"), &mut self.mass);
        visit_point(&mut self.com, prefix.then("com"), f);
        for (name, v) in ["ixx", "iyy", "izz", "ixy", "ixz", "iyz"]
            .iter()
            .zip(self.inertia.iter_mut())
        {
            f(prefix.then(name), v);
        }
    }
}

/// One support of the undercarriage (outrigger pad or tyre): a vertical spring and damper
/// between the point `position` of the undercarriage frame and the ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupportParams<T = f64> {
    /// Contact point `(x_i, y_i, h)` in the undercarriage frame (origin at its mass centre
    /// O1, z down, so `h > 0` is below O1), m.
    pub position: [T; 3],
    /// Vertical stiffness $k_i$, N/m.
    pub stiffness: T,
    /// Vertical viscous damping $c_i$, N·s/m.
    pub damping: T,
}

impl<T: Scalar> SupportParams<T> {
    /// The support with `f` applied to each number.
    pub fn map<U: Scalar>(&self, f: impl Fn(T) -> U) -> SupportParams<U> {
        SupportParams {
            position: self.position.map(&f),
            stiffness: f(self.stiffness),
            damping: f(self.damping),
        }
    }

    fn visit(&mut self, prefix: Name<'_>, f: &mut dyn FnMut(Name<'_>, &mut T)) {
        visit_point(&mut self.position, prefix.then("position"), f);
        f(prefix.then("stiffness"), &mut self.stiffness);
        f(prefix.then("damping"), &mut self.damping);
    }
}

/// A double-acting hydraulic cylinder locked at the pose: an oil spring between a pin of the
/// parent part (`base_pin`) and a pin of the child part (`rod_pin`).
///
/// With the pin distance $l$, piston extension $x = l - l_\text{min}$, piston area
/// $A_p = \pi D^2/4$, annulus area $A_r = \pi (D^2 - d^2)/4$ and chamber volumes
/// $V_p = A_p x + V_{p0}$, $V_r = A_r(s - x) + V_{r0}$, the oil stiffness is
/// $k = n E (A_p^2/V_p + A_r^2/V_r)$ for $n$ equal cylinders in parallel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CylinderParams<T = f64> {
    /// Pin on the parent part, in the parent's frame, m.
    pub base_pin: [T; 3],
    /// Pin on the child part, in the child's frame, m.
    pub rod_pin: [T; 3],
    /// Bore (piston diameter) $D$, m.
    pub bore: T,
    /// Rod diameter $d$, m (`0 < d < D`).
    pub rod: T,
    /// Stroke $s$, m.
    pub stroke: T,
    /// Pin distance fully retracted $l_\text{min}$, m (fully extended: $l_\text{min} + s$).
    pub retracted_length: T,
    /// Dead oil volume on the piston side (end clearance, hoses to the valve) $V_{p0}$, m³.
    pub dead_volume_piston: T,
    /// Dead oil volume on the rod side $V_{r0}$, m³.
    pub dead_volume_rod: T,
    /// Number $n$ of identical cylinders acting in parallel (e.g. 2 boom cylinders).
    pub count: T,
    /// Viscous damping along the cylinder axis (seals, oil flow), N·s/m, for all `count`
    /// cylinders together.
    pub damping: T,
}

impl<T: Scalar> CylinderParams<T> {
    /// The cylinder with `f` applied to each number.
    pub fn map<U: Scalar>(&self, f: impl Fn(T) -> U) -> CylinderParams<U> {
        CylinderParams {
            base_pin: self.base_pin.map(&f),
            rod_pin: self.rod_pin.map(&f),
            bore: f(self.bore),
            rod: f(self.rod),
            stroke: f(self.stroke),
            retracted_length: f(self.retracted_length),
            dead_volume_piston: f(self.dead_volume_piston),
            dead_volume_rod: f(self.dead_volume_rod),
            count: f(self.count),
            damping: f(self.damping),
        }
    }

    fn visit(&mut self, prefix: Name<'_>, f: &mut dyn FnMut(Name<'_>, &mut T)) {
        visit_point(&mut self.base_pin, prefix.then("base_pin"), f);
        visit_point(&mut self.rod_pin, prefix.then("rod_pin"), f);
        f(prefix.then("bore"), &mut self.bore);
        f(prefix.then("rod"), &mut self.rod);
        f(prefix.then("stroke"), &mut self.stroke);
        f(prefix.then("retracted_length"), &mut self.retracted_length);
        f(
            prefix.then("dead_volume_piston"),
            &mut self.dead_volume_piston,
        );
        f(prefix.then("dead_volume_rod"), &mut self.dead_volume_rod);
        f(prefix.then("count"), &mut self.count);
        f(prefix.then("damping"), &mut self.damping);
    }

    /// Piston area $A_p = \pi D^2/4$, m².
    pub fn piston_area(&self) -> T {
        T::from_f64(core::f64::consts::FRAC_PI_4) * self.bore * self.bore
    }

    /// Annulus (rod-side) area $A_r = \pi(D^2 - d^2)/4$, m².
    pub fn annulus_area(&self) -> T {
        T::from_f64(core::f64::consts::FRAC_PI_4) * (self.bore * self.bore - self.rod * self.rod)
    }

    /// Fully extended pin distance $l_\text{min} + s$, m.
    pub fn extended_length(&self) -> T {
        self.retracted_length + self.stroke
    }
}

impl CylinderParams {
    fn validate(&self, name: &str) -> Result<()> {
        check_positive(format_args!("{name}.bore"), self.bore)?;
        check_positive(format_args!("{name}.rod"), self.rod)?;
        if self.rod >= self.bore {
            return Err(Error::invalid(
                format!("{name}.rod"),
                self.rod,
                "rod diameter must be smaller than the bore",
            ));
        }
        check_positive(format_args!("{name}.stroke"), self.stroke)?;
        check_positive(
            format_args!("{name}.retracted_length"),
            self.retracted_length,
        )?;
        check_positive(
            format_args!("{name}.dead_volume_piston"),
            self.dead_volume_piston,
        )?;
        check_positive(format_args!("{name}.dead_volume_rod"), self.dead_volume_rod)?;
        check_positive(format_args!("{name}.count"), self.count)?;
        check_non_negative(format_args!("{name}.damping"), self.damping)
    }
}

/// How the bucket cylinder turns the bucket.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BucketDrive<T = f64> {
    /// The paper's model: the cylinder acts directly between the arm (`bucket_cylinder.base_pin`)
    /// and the bucket (`bucket_cylinder.rod_pin`), its length the pin distance. This is what
    /// reproduces the paper (Table 2) and what [`ExcavatorParams::bth600`] uses.
    Direct,
    /// The real machine's bucket drive: the cylinder acts between the arm
    /// (`bucket_cylinder.base_pin`) and the rocker–link joint of a four-bar linkage
    /// ([`BucketLinkageParams`]; `bucket_cylinder.rod_pin` is then not used), its length the
    /// linkage's closed-form $l(\gamma)$ ([`FourBarLinkage`](crate::elements::FourBarLinkage)).
    Linkage(BucketLinkageParams<T>),
}

/// The bucket's four-bar linkage (massless links): a rocker (guide link) pivoting on the arm
/// and a connecting link to the bucket, meeting at the cylinder's rod-end pin $J$. Sources of
/// the numbers of [`ExcavatorParams::bth600_linkage`] in `docs/model.md`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BucketLinkageParams<T = f64> {
    /// The rocker's pivot $R$ on the arm, in the arm frame, m.
    pub rocker_pivot: [T; 3],
    /// Rocker length $\lvert J - R\rvert$, m.
    pub rocker_length: T,
    /// Connecting-link length $\lvert J - K\rvert$, m.
    pub link_length: T,
    /// The connecting link's pin $K$ on the bucket, in the bucket frame, m.
    pub bucket_pin: [T; 3],
    /// The assembly of the loop (fixed by the construction).
    pub branch: LinkageBranch,
}

impl<T: Scalar> BucketLinkageParams<T> {
    /// The linkage with `f` applied to each number.
    pub fn map<U: Scalar>(&self, f: impl Fn(T) -> U) -> BucketLinkageParams<U> {
        BucketLinkageParams {
            rocker_pivot: self.rocker_pivot.map(&f),
            rocker_length: f(self.rocker_length),
            link_length: f(self.link_length),
            bucket_pin: self.bucket_pin.map(&f),
            branch: self.branch,
        }
    }

    fn visit(&mut self, prefix: Name<'_>, f: &mut dyn FnMut(Name<'_>, &mut T)) {
        visit_point(&mut self.rocker_pivot, prefix.then("rocker_pivot"), f);
        f(prefix.then("rocker_length"), &mut self.rocker_length);
        f(prefix.then("link_length"), &mut self.link_length);
        visit_point(&mut self.bucket_pin, prefix.then("bucket_pin"), f);
    }
}

impl BucketLinkageParams {
    fn validate(&self, name: &str) -> Result<()> {
        check_positive(format_args!("{name}.rocker_length"), self.rocker_length)?;
        check_positive(format_args!("{name}.link_length"), self.link_length)
    }
}

/// Every physical number of the excavator model (sources in `docs/model.md`; every scalar is
/// also reachable by its dotted name through [`get`](Self::get) and [`set`](Self::set)). Frames: undercarriage (origin O1 at its mass centre, x along the
/// undercarriage, y across, z down), platform (origin O2 at the slewing bearing, rotated by the
/// slew angle ψ about z), boom (origin O3, x3 towards O4), arm (origin O4, x4 towards O5),
/// bucket (origin O5, x5 through the cutting edge E).
#[derive(Debug, Clone, PartialEq)]
pub struct ExcavatorParams<T = f64> {
    /// Undercarriage (chassis, axles, outriggers); its mass centre is the frame origin O1, so
    /// `undercarriage.com` should be zero.
    pub undercarriage: BodyParams<T>,
    /// Platform (revolving superstructure with engine, counterweight and cab), in the platform
    /// frame.
    pub platform: BodyParams<T>,
    /// Boom, in the boom frame.
    pub boom: BodyParams<T>,
    /// Arm (stick), in the arm frame.
    pub arm: BodyParams<T>,
    /// Empty bucket, in the bucket frame.
    pub bucket: BodyParams<T>,
    /// Soil payload in the bucket, in the bucket frame (mass `0` for an empty bucket).
    pub payload: BodyParams<T>,
    /// Slewing-bearing centre O2 in the undercarriage frame, m.
    pub slew_bearing: [T; 3],
    /// Boom foot pin O3 in the platform frame, m.
    pub boom_foot: [T; 3],
    /// Boom kinematic length $|O_3O_4|$ along x3, m.
    pub boom_length: T,
    /// Arm kinematic length $|O_4O_5|$ along x4, m.
    pub arm_length: T,
    /// Bucket kinematic length $|O_5E|$ along x5 to the cutting edge E, m.
    pub bucket_length: T,
    /// Operator seat point S in the platform frame, m.
    pub seat: [T; 3],
    /// The supports (at least 3), in the undercarriage frame.
    pub supports: Vec<SupportParams<T>>,
    /// Boom cylinder(s): base pin in the platform frame, rod pin in the boom frame.
    pub boom_cylinder: CylinderParams<T>,
    /// Arm cylinder: base pin in the boom frame, rod pin in the arm frame.
    pub arm_cylinder: CylinderParams<T>,
    /// Bucket cylinder: base pin in the arm frame, rod pin in the bucket frame (with
    /// [`BucketDrive::Direct`]; through the linkage the rod end is the linkage's joint and
    /// `rod_pin` is not used).
    pub bucket_cylinder: CylinderParams<T>,
    /// How the bucket cylinder turns the bucket: directly (the paper's model) or through the
    /// four-bar linkage. Its scalars are named `bucket_linkage.…` (only with the linkage).
    pub bucket_drive: BucketDrive<T>,
    /// Effective bulk modulus of the oil (with hoses and entrained air) $E$, Pa.
    pub oil_bulk_modulus: T,
    /// Gravity acceleration along the world z axis (down), m/s².
    pub gravity: T,
}

/// Visits the three components of a point as `prefix.x`, `prefix.y`, `prefix.z`.
fn visit_point<T>(p: &mut [T; 3], prefix: Name<'_>, f: &mut dyn FnMut(Name<'_>, &mut T)) {
    for (c, v) in ["x", "y", "z"].iter().zip(p.iter_mut()) {
        f(prefix.then(c), v);
    }
}

/// A parameter's dotted name (`boom.com.x`, `supports[2].stiffness`), formatted only when
/// asked: the walk over every scalar of the set ([`ExcavatorParams::visit`]) compares and
/// counts names without allocating, so validating a set or setting one parameter by name
/// costs no string formatting.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Name<'a> {
    head: &'a str,
    index: Option<usize>,
    rest: [&'a str; 2],
}

impl<'a> Name<'a> {
    /// The top-level name `head`.
    const fn root(head: &'a str) -> Self {
        Name {
            head,
            index: None,
            rest: ["", ""],
        }
    }

    /// The element `head[index]` of a list.
    const fn indexed(head: &'a str, index: usize) -> Self {
        Name {
            head,
            index: Some(index),
            rest: ["", ""],
        }
    }

    /// This name followed by `.field` (at most two levels below the head).
    fn then(self, field: &'a str) -> Self {
        let mut out = self;
        if out.rest[0].is_empty() {
            out.rest[0] = field;
        } else {
            debug_assert!(
                out.rest[1].is_empty(),
                "parameter names nest two levels deep"
            );
            out.rest[1] = field;
        }
        out
    }

    /// Whether the formatted name equals `s` (no allocation).
    fn is(&self, s: &str) -> bool {
        let mut cmp = Compare {
            rest: s,
            equal: true,
        };
        core::fmt::write(&mut cmp, format_args!("{self}")).is_ok()
            && cmp.equal
            && cmp.rest.is_empty()
    }
}

impl core::fmt::Display for Name<'_> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.head)?;
        if let Some(i) = self.index {
            write!(f, "[{i}]")?;
        }
        for r in self.rest.iter().filter(|r| !r.is_empty()) {
            write!(f, ".{r}")?;
        }
        Ok(())
    }
}

/// A [`core::fmt::Write`] that compares what is written with a string, piece by piece.
struct Compare<'a> {
    rest: &'a str,
    equal: bool,
}

impl core::fmt::Write for Compare<'_> {
    fn write_str(&mut self, s: &str) -> core::fmt::Result {
        match self.rest.strip_prefix(s) {
            Some(r) if self.equal => self.rest = r,
            _ => self.equal = false,
        }
        Ok(())
    }
}

/// The paper's elastic rigidity matrix, base block (the text before its Table 2, ×1e8), from
/// [`reference::B_PRINTED`](crate::reference::B_PRINTED): `B11 = 0.600e8 N/m`, `B12 = 0`,
/// `B13 = −0.6120e8 N`, `B22 = 1.6869e8`, `B23 = −0.9890e8`, `B33 = 2.4970e8 N·m/rad`.
pub const PAPER_BASE_STIFFNESS: BaseStiffness = BaseStiffness {
    zz: B_PRINTED[0][0] * B_SCALE,
    z_phi: B_PRINTED[0][1] * B_SCALE,
    z_theta: B_PRINTED[0][2] * B_SCALE,
    phi_phi: B_PRINTED[1][1] * B_SCALE,
    phi_theta: B_PRINTED[1][2] * B_SCALE,
    theta_theta: B_PRINTED[2][2] * B_SCALE,
};

/// Total mass of the BTH-600 with its payload, the paper's $A_{11}$ = 10 633 kg (from
/// [`reference::A_PRINTED`](crate::reference::A_PRINTED)).
pub const PAPER_TOTAL_MASS: f64 = A_PRINTED[0][0] * A_SCALE;

impl<T: Scalar> ExcavatorParams<T> {
    /// Calls `f(name, &mut value)` for every scalar of the set, in a fixed order.
    fn visit(&mut self, f: &mut dyn FnMut(Name<'_>, &mut T)) {
        let r = Name::root;
        self.undercarriage.visit(r("undercarriage"), f);
        self.platform.visit(r("platform"), f);
        self.boom.visit(r("boom"), f);
        self.arm.visit(r("arm"), f);
        self.bucket.visit(r("bucket"), f);
        self.payload.visit(r("payload"), f);
        visit_point(&mut self.slew_bearing, r("slew_bearing"), f);
        visit_point(&mut self.boom_foot, r("boom_foot"), f);
        f(r("boom_length"), &mut self.boom_length);
        f(r("arm_length"), &mut self.arm_length);
        f(r("bucket_length"), &mut self.bucket_length);
        visit_point(&mut self.seat, r("seat"), f);
        for (i, s) in self.supports.iter_mut().enumerate() {
            s.visit(Name::indexed("supports", i), f);
        }
        self.boom_cylinder.visit(r("boom_cylinder"), f);
        self.arm_cylinder.visit(r("arm_cylinder"), f);
        self.bucket_cylinder.visit(r("bucket_cylinder"), f);
        if let BucketDrive::Linkage(l) = &mut self.bucket_drive {
            l.visit(r("bucket_linkage"), f);
        }
        f(r("oil_bulk_modulus"), &mut self.oil_bulk_modulus);
        f(r("gravity"), &mut self.gravity);
    }

    /// Total mass of all parts with the payload, kg.
    pub fn total_mass(&self) -> T {
        self.undercarriage.mass
            + self.platform.mass
            + self.boom.mass
            + self.arm.mass
            + self.bucket.mass
            + self.payload.mass
    }

    /// The names of every scalar parameter, in a fixed order (for example `"boom.mass"`,
    /// `"boom.com.x"`, `"boom.iyy"`, `"supports[0].stiffness"`, `"arm_cylinder.bore"`).
    pub fn names(&self) -> Vec<String> {
        let mut names = Vec::new();
        self.clone().visit(&mut |n, _| names.push(n.to_string()));
        names
    }

    /// The value of the parameter `name` (see [`names`](Self::names)), `None` if unknown.
    pub fn get(&self, name: &str) -> Option<T> {
        let mut found = None;
        self.clone().visit(&mut |n, v| {
            if found.is_none() && n.is(name) {
                found = Some(*v);
            }
        });
        found
    }

    /// Sets the parameter `name` to `value` (not validated here: [`Excavator::new`] validates
    /// the whole set).
    ///
    /// # Errors
    /// [`Error::UnknownName`] if `name` is not one of [`names`](Self::names).
    ///
    /// [`Excavator::new`]: super::Excavator::new
    pub fn set(&mut self, name: &str, value: T) -> Result<()> {
        let mut hit = false;
        self.visit(&mut |n, v| {
            if !hit && n.is(name) {
                *v = value;
                hit = true;
            }
        });
        if hit {
            Ok(())
        } else {
            Err(Error::unknown_name("parameter", name, self.names()))
        }
    }

    /// The set with `f` applied to each number (a lift into another scalar, or the values of a
    /// dual set: `p.map(Scalar::value)`).
    pub fn map<U: Scalar>(&self, f: impl Fn(T) -> U) -> ExcavatorParams<U> {
        ExcavatorParams {
            undercarriage: self.undercarriage.map(&f),
            platform: self.platform.map(&f),
            boom: self.boom.map(&f),
            arm: self.arm.map(&f),
            bucket: self.bucket.map(&f),
            payload: self.payload.map(&f),
            slew_bearing: self.slew_bearing.map(&f),
            boom_foot: self.boom_foot.map(&f),
            boom_length: f(self.boom_length),
            arm_length: f(self.arm_length),
            bucket_length: f(self.bucket_length),
            seat: self.seat.map(&f),
            supports: self.supports.iter().map(|s| s.map(&f)).collect(),
            boom_cylinder: self.boom_cylinder.map(&f),
            arm_cylinder: self.arm_cylinder.map(&f),
            bucket_cylinder: self.bucket_cylinder.map(&f),
            bucket_drive: match &self.bucket_drive {
                BucketDrive::Direct => BucketDrive::Direct,
                BucketDrive::Linkage(l) => BucketDrive::Linkage(l.map(&f)),
            },
            oil_bulk_modulus: f(self.oil_bulk_modulus),
            gravity: f(self.gravity),
        }
    }

    /// The parameters of `T` as plain numbers ([`Scalar::value`] of each).
    pub fn values(&self) -> ExcavatorParams {
        self.map(T::value)
    }
}

impl ExcavatorParams {
    /// The default parameter set for the BTH-600 wheeled excavator (sources in
    /// `docs/model.md`): total mass 10 633 kg (the paper's $A_{11}$), supports derived from the
    /// paper's base stiffness block by [`diagonal_stance`], everything else engineering
    /// estimates for a 10 t wheeled excavator.
    pub fn bth600() -> Self {
        // Sources of every number: docs/model.md, "The parameter set".
        let platform = BodyParams::principal(3200.0, [-0.70, 0.0, -0.55], 1920.0, 2784.0, 3936.0);
        let boom = BodyParams::principal(1100.0, [2.15, 0.0, -0.30], 80.0, 2000.0, 2000.0);
        let arm = BodyParams::principal(600.0, [1.0, 0.0, -0.12], 30.0, 280.0, 280.0);
        let bucket = BodyParams::principal(520.0, [0.60, 0.0, 0.25], 110.0, 120.0, 130.0);
        let payload = BodyParams::principal(1300.0, [0.60, 0.0, 0.22], 161.0, 141.0, 196.0);
        let upper = platform.mass + boom.mass + arm.mass + bucket.mass + payload.mass;
        let m1 = PAPER_TOTAL_MASS - upper;
        // Box 4.6 m × 2.45 m × 1.1 m (chassis envelope) of uniform density.
        let (lx, ly, lz) = (4.6_f64, 2.45_f64, 1.1_f64);
        let undercarriage = BodyParams::principal(
            m1,
            [0.0, 0.0, 0.0],
            m1 * (ly * ly + lz * lz) / 12.0,
            m1 * (lx * lx + lz * lz) / 12.0,
            m1 * (lx * lx + ly * ly) / 12.0,
        );
        let support_height = 0.80;
        let gravity = crate::chain::STANDARD_GRAVITY;
        let supports = diagonal_stance(
            &PAPER_BASE_STIFFNESS,
            PAPER_TOTAL_MASS * gravity,
            support_height,
            SUPPORT_DAMPING_TIME,
        )
        .expect("the paper's base block admits a diagonal stance");
        ExcavatorParams {
            undercarriage,
            platform,
            boom,
            arm,
            bucket,
            payload,
            slew_bearing: [0.55, 0.0, -0.75],
            boom_foot: [0.45, 0.0, -0.65],
            boom_length: 4.6,
            arm_length: 2.2,
            bucket_length: 1.25,
            seat: [0.35, -0.75, -1.35],
            supports,
            // The three bores come from the fit of examples/fit_bth600.rs (issue 8) to the
            // paper's b44, b55, b66, rounded to 0.1 mm (estimates before the fit: 108, 114,
            // 101 mm); the rest of the set is not changed by the fit (docs/validation.md).
            boom_cylinder: CylinderParams {
                base_pin: [0.90, 0.0, 0.10],
                rod_pin: [2.40, 0.0, 0.30],
                bore: 0.1076,
                rod: 0.070,
                stroke: 0.90,
                retracted_length: 1.25,
                dead_volume_piston: 1.0e-3,
                dead_volume_rod: 1.0e-3,
                count: 2.0,
                damping: 4.0e5,
            },
            arm_cylinder: CylinderParams {
                base_pin: [2.60, 0.0, -0.50],
                rod_pin: [-0.20, 0.0, 0.20],
                bore: 0.1138,
                rod: 0.075,
                stroke: 1.10,
                retracted_length: 1.45,
                dead_volume_piston: 1.0e-3,
                dead_volume_rod: 1.0e-3,
                count: 1.0,
                damping: 4.0e5,
            },
            bucket_cylinder: CylinderParams {
                base_pin: [0.90, 0.0, -0.20],
                rod_pin: [-0.30, 0.0, 0.20],
                bore: 0.1016,
                rod: 0.065,
                stroke: 1.00,
                retracted_length: 1.35,
                dead_volume_piston: 1.0e-3,
                dead_volume_rod: 1.0e-3,
                count: 1.0,
                damping: 2.0e5,
            },
            bucket_drive: BucketDrive::Direct,
            oil_bulk_modulus: 1.6e9,
            gravity,
        }
    }

    /// [`bth600`](Self::bth600) with the bucket driven through its four-bar linkage
    /// ([`BucketDrive::Linkage`]) instead of the paper's direct connection; the bucket
    /// cylinder's base pin moves to the arm's rear end, where a backhoe's bucket cylinder sits
    /// (the rest of the set is unchanged). The linkage is sized (docs/model.md, "The bucket
    /// linkage") so that at the paper's pose the cylinder is at mid-stroke and its lever arm
    /// $l'(\gamma_0)$ equals the direct connection's, $-0.109$ m, at its extremum
    /// ($l''(\gamma_0) = 0$): the linear models at $q^*$ nearly agree, and the joint's stiffness
    /// varies far less with $\gamma$.
    pub fn bth600_linkage() -> Self {
        let mut p = Self::bth600();
        p.bucket_cylinder.base_pin = [0.23, 0.0, -0.23];
        p.bucket_drive = BucketDrive::Linkage(BucketLinkageParams {
            rocker_pivot: [1.57, 0.0, -0.12],
            rocker_length: 0.60,
            link_length: 0.33,
            bucket_pin: [-0.03, 0.0, 0.25],
            branch: LinkageBranch::CounterClockwise,
        });
        p
    }

    /// The position of the parameter `name` in [`names`](Self::names), `None` if unknown.
    pub(crate) fn index_of(&self, name: &str) -> Option<usize> {
        let (mut k, mut found) = (0, None);
        self.clone().visit(&mut |n, _| {
            if found.is_none() && n.is(name) {
                found = Some(k);
            }
            k += 1;
        });
        found
    }

    /// Multiplies the scalar at each position `i` of [`names`](Self::names) by `f` for every
    /// `(i, f)` of `factors`: one walk over the set, no name formatted or compared.
    pub(crate) fn scale_at(&mut self, factors: &[(usize, f64)]) {
        let mut k = 0;
        self.visit(&mut |_, v| {
            for &(i, f) in factors {
                if i == k {
                    *v *= f;
                }
            }
            k += 1;
        });
    }

    /// The set in the scalar `U` with every number replaced by `f(name, value)` (names as in
    /// [`names`](Self::names)): for example the set whose numbers carry the derivative with
    /// respect to one parameter, `p.map_named(|n, v| Dual::new(v, if n == "boom.mass" { 1.0 } else { 0.0 }))`.
    ///
    /// ```
    /// use excavator_dynamics::excavator::ExcavatorParams;
    /// use excavator_dynamics::spatial::Dual;
    /// let p = ExcavatorParams::bth600();
    /// let d = p.map_named(|n, v| Dual::new(v, if n == "boom_length" { 1.0 } else { 0.0 }));
    /// assert_eq!(d.boom_length, Dual::new(4.6, 1.0));
    /// assert_eq!(d.arm_length.eps, 0.0);
    /// assert_eq!(d.values(), p);
    /// ```
    pub fn map_named<U: Scalar>(&self, mut f: impl FnMut(&str, f64) -> U) -> ExcavatorParams<U> {
        let mut values = Vec::new();
        self.clone()
            .visit(&mut |n, v| values.push(f(&n.to_string(), *v)));
        let mut out = self.map(|_| U::zero());
        let mut k = 0;
        out.visit(&mut |_, v| {
            *v = values[k];
            k += 1;
        });
        out
    }

    /// Checks every field (the geometric checks that need the pose are in
    /// [`Excavator::new`](super::Excavator::new)).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the first bad field: a non-finite number, a
    /// non-positive mass (the payload may be zero), an unphysical inertia tensor, a
    /// non-positive length, stiffness, area or volume, a negative damping, fewer than 3
    /// supports.
    pub fn validate(&self) -> Result<()> {
        let mut first_bad: Option<Error> = None;
        self.clone().visit(&mut |n, v| {
            if first_bad.is_none() && !v.is_finite() {
                first_bad = Some(Error::invalid(n.to_string(), *v, "must be finite"));
            }
        });
        if let Some(e) = first_bad {
            return Err(e);
        }
        for (name, body, may_be_empty) in [
            ("undercarriage", &self.undercarriage, false),
            ("platform", &self.platform, false),
            ("boom", &self.boom, false),
            ("arm", &self.arm, false),
            ("bucket", &self.bucket, false),
            ("payload", &self.payload, true),
        ] {
            body.check_physical(name, may_be_empty)?;
        }
        check_positive("boom_length", self.boom_length)?;
        check_positive("arm_length", self.arm_length)?;
        check_positive("bucket_length", self.bucket_length)?;
        if self.supports.len() < 3 {
            return Err(Error::invalid(
                "supports",
                self.supports.len() as f64,
                "at least 3 supports are needed to carry the machine",
            ));
        }
        for (i, s) in self.supports.iter().enumerate() {
            check_positive(format_args!("supports[{i}].stiffness"), s.stiffness)?;
            check_non_negative(format_args!("supports[{i}].damping"), s.damping)?;
        }
        self.boom_cylinder.validate("boom_cylinder")?;
        self.arm_cylinder.validate("arm_cylinder")?;
        self.bucket_cylinder.validate("bucket_cylinder")?;
        if let BucketDrive::Linkage(l) = &self.bucket_drive {
            l.validate("bucket_linkage")?;
        }
        check_positive("oil_bulk_modulus", self.oil_bulk_modulus)?;
        check_non_negative("gravity", self.gravity)?;
        check_finite("gravity", self.gravity)
    }
}

/// Support damping as a time constant $c_i/k_i$, s: stiffness-proportional damping that gives
/// the heave of the 10.6 t machine on $\Sigma k = 6\cdot 10^7$ N/m ($\omega = 75$ rad/s) a
/// damping ratio $\zeta = \tfrac12 \omega \tau \approx 4.5\,\%$ (outrigger pads on soil).
pub const SUPPORT_DAMPING_TIME: f64 = 1.2e-3;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_round_trip() {
        for p in [ExcavatorParams::bth600(), ExcavatorParams::bth600_linkage()] {
            names_round_trip(p);
        }
        let (direct, linked) = (ExcavatorParams::bth600(), ExcavatorParams::bth600_linkage());
        assert!(direct.get("bucket_linkage.rocker_length").is_none());
        assert_eq!(linked.get("bucket_linkage.rocker_length"), Some(0.60));
        assert_eq!(linked.names().len(), direct.names().len() + 8);
    }

    fn names_round_trip(p: ExcavatorParams) {
        let names = p.names();
        let mut sorted = names.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), names.len(), "duplicate parameter names");
        for (k, n) in names.iter().enumerate() {
            let mut q = p.clone();
            let v = q.get(n).unwrap();
            // A distinct value per parameter: setting it must change that one and only that one.
            let new = v + 1.0 + k as f64;
            q.set(n, new).unwrap();
            assert_eq!(q.get(n), Some(new), "{n}");
            let changed = names.iter().filter(|m| q.get(m) != p.get(m)).count();
            assert_eq!(changed, 1, "{n}");
        }
        assert!(p.get("boom.weight").is_none());
        let mut q = p.clone();
        assert!(matches!(
            q.set("boom.weight", 1.0),
            Err(Error::UnknownName { .. })
        ));
    }

    #[test]
    fn positions_and_scaling_follow_the_names() {
        let p = ExcavatorParams::bth600();
        for (k, n) in p.names().iter().enumerate() {
            assert_eq!(p.index_of(n), Some(k), "{n}");
        }
        assert_eq!(p.index_of("boom.weight"), None);
        let k = p.index_of("supports[2].stiffness").unwrap();
        let mut q = p.clone();
        q.scale_at(&[(k, 1.25)]);
        assert_eq!(q.supports[2].stiffness, 1.25 * p.supports[2].stiffness);
        q.supports[2].stiffness = p.supports[2].stiffness;
        assert_eq!(q, p);
    }

    #[test]
    fn total_mass_is_the_papers_a11() {
        // A₁₁ = 10 633 kg; the undercarriage takes the remainder, so the sum is exact up to
        // one rounding of the subtraction.
        let p = ExcavatorParams::bth600();
        assert!((p.total_mass() - PAPER_TOTAL_MASS).abs() < 1e-9);
        assert!(p.validate().is_ok());
    }
}
