//! [`HydraulicCylinder`]: a locked hydraulic cylinder, an oil spring between two pins.

use super::measure::{Measured, Need, SpringLaw};
use super::mount::CylinderMount;
use super::{Attachment, ElementScratch, FourBarLinkage};
use crate::chain::MultibodyChain;
use crate::error::{check_finite, check_non_negative, check_positive, Error, Result};
use crate::kinematics::{forward_kinematics, point_position};
use crate::spatial::{Scalar, Transform};
use crate::workspace::Workspace;
use num_traits::Float;

/// The default bulk modulus of [`CylinderSpec::builder`], Pa: air-free mineral hydraulic oil at
/// 50 °C, "around 1.5 · 10⁵ N/cm²" (HAWE Hydraulik, *Fluid lexicon*, entry "Bulk modulus",
/// <https://www.hawe.com.cn/zh-cn/fluid-lexicon/bulk-modulus>). The same entry warns that entrained air
/// lowers it to "often 1.0 to 1.2 · 10⁵ N/cm²" in practice, and hoses add their own
/// compliance: give the effective value of the circuit with
/// [`CylinderSpecBuilder::bulk_modulus`] when it is known. (The BTH-600 parameter set uses its
/// own estimate, 1.6 GPa, `ExcavatorParams::oil_bulk_modulus`.)
pub const MINERAL_OIL_BULK_MODULUS: f64 = 1.5e9;

/// The default dead volume of each chamber in [`CylinderSpec::builder`], as a fraction of that
/// chamber's swept volume (area × stroke): $V_{0p} = 0.1\,A_p s$, $V_{0r} = 0.1\,A_r s$. An
/// engineering estimate of the end clearance and the hose to the valve block, not a standard
/// value (the BTH-600's 1 L per chamber is 0.06–0.12 of its swept volumes); it keeps both
/// chambers' volumes, and so the oil spring's stiffness, finite at the ends of the stroke. Give
/// the circuit's volumes with [`CylinderSpecBuilder::dead_volumes`] when they are known.
pub const DEFAULT_DEAD_VOLUME_FRACTION: f64 = 0.1;

/// Geometry and oil of a double-acting hydraulic cylinder (see [`HydraulicCylinder`] for the
/// stroke convention and the stiffness). Build one with [`CylinderSpec::builder`] (defaults for
/// the dead volumes and the bulk modulus) or write the seven fields.
///
/// ```
/// use excavator_dynamics::elements::{CylinderSpec, MINERAL_OIL_BULK_MODULUS};
///
/// // Bore 120 mm, rod 70 mm, stroke 1 m, 1.4 m between the pins fully retracted.
/// let spec = CylinderSpec::builder(0.12, 0.07, 1.0, 1.4).build()?;
/// assert_eq!(spec.bulk_modulus, MINERAL_OIL_BULK_MODULUS);
/// assert!((spec.dead_volume_piston - 0.1 * spec.piston_area() * 1.0).abs() < 1e-15);
/// let oil = CylinderSpec::builder(0.12, 0.07, 1.0, 1.4)
///     .dead_volumes(2e-3, 1e-3)              // m³, from the hydraulic circuit
///     .bulk_modulus(1.2e9)                   // Pa, effective (entrained air, hoses)
///     .build()?;
/// assert!(oil.stiffness_at("boom", 1.9)? < spec.stiffness_at("boom", 1.9)?);
/// assert!(CylinderSpec::builder(0.07, 0.12, 1.0, 1.4).build().is_err()); // rod thicker than bore
/// # Ok::<(), excavator_dynamics::Error>(())
/// ```
///
/// Generic over the scalar of its numbers (`f64` by default): a spec with a
/// [`Dual`](crate::spatial::Dual) bore, rod, stroke, dead volume or bulk modulus (start from
/// [`lift`](Self::lift) and seed a field) gives, through [`HydraulicCylinder::new`], a locked
/// cylinder whose stiffness $k(l_\ell)$ and potential carry the exact derivative.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CylinderSpec<T = f64> {
    /// Bore (piston) diameter $D$, m.
    pub bore: T,
    /// Rod diameter $d < D$, m.
    pub rod_diameter: T,
    /// Stroke $s$, m.
    pub stroke: T,
    /// Pin distance fully retracted, $l_{\min}$, m.
    pub retracted_length: T,
    /// Dead volume on the piston side $V_{0p}$, m³.
    pub dead_volume_piston: T,
    /// Dead volume on the rod side $V_{0r}$, m³.
    pub dead_volume_rod: T,
    /// Bulk modulus of the oil $E$, Pa.
    pub bulk_modulus: T,
}

/// Builds a [`CylinderSpec`] from its geometry, with documented defaults for the rest: dead
/// volumes [`DEFAULT_DEAD_VOLUME_FRACTION`] of each chamber's swept volume, bulk modulus
/// [`MINERAL_OIL_BULK_MODULUS`]. Made by [`CylinderSpec::builder`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CylinderSpecBuilder {
    bore: f64,
    rod_diameter: f64,
    stroke: f64,
    retracted_length: f64,
    dead_volumes: Option<[f64; 2]>,
    bulk_modulus: f64,
}

impl CylinderSpecBuilder {
    /// Sets the dead volumes of the piston-side and the rod-side chamber, m³ (default:
    /// [`DEFAULT_DEAD_VOLUME_FRACTION`] of each chamber's swept volume).
    pub fn dead_volumes(mut self, piston: f64, rod: f64) -> Self {
        self.dead_volumes = Some([piston, rod]);
        self
    }

    /// Sets the (effective) bulk modulus of the oil, Pa (default [`MINERAL_OIL_BULK_MODULUS`]).
    pub fn bulk_modulus(mut self, bulk_modulus: f64) -> Self {
        self.bulk_modulus = bulk_modulus;
        self
    }

    /// Validates and builds.
    ///
    /// # Errors
    /// As [`CylinderSpec::validate`], the fields named `cylinder.…`.
    pub fn build(self) -> Result<CylinderSpec> {
        let [piston, annulus] = cylinder_areas(self.bore, self.rod_diameter);
        let [dead_volume_piston, dead_volume_rod] = self.dead_volumes.unwrap_or([
            DEFAULT_DEAD_VOLUME_FRACTION * piston * self.stroke,
            DEFAULT_DEAD_VOLUME_FRACTION * annulus * self.stroke,
        ]);
        let spec = CylinderSpec {
            bore: self.bore,
            rod_diameter: self.rod_diameter,
            stroke: self.stroke,
            retracted_length: self.retracted_length,
            dead_volume_piston,
            dead_volume_rod,
            bulk_modulus: self.bulk_modulus,
        };
        spec.validate("cylinder")?;
        Ok(spec)
    }
}

impl CylinderSpec {
    /// The same spec with every number a constant of the scalar `U` (to seed a
    /// [`Dual`](crate::spatial::Dual) tangent on one of them).
    pub fn lift<U: Scalar>(&self) -> CylinderSpec<U> {
        CylinderSpec {
            bore: U::from_f64(self.bore),
            rod_diameter: U::from_f64(self.rod_diameter),
            stroke: U::from_f64(self.stroke),
            retracted_length: U::from_f64(self.retracted_length),
            dead_volume_piston: U::from_f64(self.dead_volume_piston),
            dead_volume_rod: U::from_f64(self.dead_volume_rod),
            bulk_modulus: U::from_f64(self.bulk_modulus),
        }
    }

    /// A builder for the cylinder of bore (piston diameter) `bore`, rod diameter
    /// `rod_diameter`, stroke `stroke` and pin distance fully retracted `retracted_length`
    /// (all m), with the defaults of [`CylinderSpecBuilder`].
    pub fn builder(
        bore: f64,
        rod_diameter: f64,
        stroke: f64,
        retracted_length: f64,
    ) -> CylinderSpecBuilder {
        CylinderSpecBuilder {
            bore,
            rod_diameter,
            stroke,
            retracted_length,
            dead_volumes: None,
            bulk_modulus: MINERAL_OIL_BULK_MODULUS,
        }
    }
}

impl<T: Scalar> CylinderSpec<T> {
    /// Checks every field (on its [`value`](Scalar::value)); `name` prefixes the messages.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the field: a non-positive bore, stroke, retracted
    /// length or bulk modulus, a negative rod diameter or dead volume, a rod not thinner than
    /// the bore, a non-finite value, a bore or stroke so large that the area or the longest
    /// length overflows.
    pub fn validate(&self, name: &str) -> Result<()> {
        let (bore, rod) = (self.bore.value(), self.rod_diameter.value());
        check_positive(format_args!("{name}.bore"), bore)?;
        check_non_negative(format_args!("{name}.rod_diameter"), rod)?;
        if rod >= bore {
            return Err(Error::invalid(
                format!("{name}.rod_diameter"),
                rod,
                "the rod must be thinner than the bore",
            ));
        }
        check_positive(format_args!("{name}.stroke"), self.stroke.value())?;
        check_positive(
            format_args!("{name}.retracted_length"),
            self.retracted_length.value(),
        )?;
        check_non_negative(
            format_args!("{name}.dead_volume_piston"),
            self.dead_volume_piston.value(),
        )?;
        check_non_negative(
            format_args!("{name}.dead_volume_rod"),
            self.dead_volume_rod.value(),
        )?;
        check_positive(
            format_args!("{name}.bulk_modulus"),
            self.bulk_modulus.value(),
        )?;
        // Both areas: π/4·D·D can stay finite where the annulus's D·D − d·d overflows.
        if !(self.piston_area().value().is_finite() && self.annulus_area().value().is_finite()) {
            return Err(Error::invalid(
                format!("{name}.bore"),
                bore,
                "the piston area overflows",
            ));
        }
        if !self.max_length().value().is_finite() {
            return Err(Error::invalid(
                format!("{name}.stroke"),
                self.stroke.value(),
                "the longest length overflows",
            ));
        }
        Ok(())
    }

    /// Piston area $A_p = \pi D^2 / 4$, m².
    pub fn piston_area(&self) -> T {
        cylinder_areas(self.bore, self.rod_diameter)[0]
    }

    /// Annulus area $A_r = \pi (D^2 - d^2) / 4$, m².
    pub fn annulus_area(&self) -> T {
        cylinder_areas(self.bore, self.rod_diameter)[1]
    }

    /// Shortest pin distance $l_{\min}$, m.
    pub fn min_length(&self) -> T {
        self.retracted_length
    }

    /// Longest pin distance $l_{\max} = l_{\min} + s$, m.
    pub fn max_length(&self) -> T {
        self.retracted_length + self.stroke
    }

    /// Chamber volumes $(V_p, V_r)$ at pin distance `length`, m³.
    ///
    /// # Errors
    /// [`Error::Unreachable`] if `length` is outside $\lbrack l_{\min}, l_{\max} \rbrack$ (or not
    /// finite); [`Error::InvalidParameter`] if a chamber volume is not positive (an end of
    /// stroke with zero dead volume) or overflows.
    pub fn chamber_volumes(&self, name: &str, length: T) -> Result<(T, T)> {
        let (lo, hi) = (self.min_length(), self.max_length());
        if !(length.value() >= lo.value() && length.value() <= hi.value()) {
            return Err(Error::Unreachable {
                element: name.to_string(),
                length: length.value(),
                min: lo.value(),
                max: hi.value(),
            });
        }
        let [vp, vr] = chamber_volumes_at(
            cylinder_areas(self.bore, self.rod_diameter),
            [lo, hi],
            [self.dead_volume_piston, self.dead_volume_rod],
            length,
        );
        if !vp.value().is_finite() || vp.value() <= 0.0 {
            return Err(Error::invalid(
                format!("{name}.piston_chamber_volume"),
                vp.value(),
                "chamber volume must be positive (end of stroke with no dead volume)",
            ));
        }
        if !vr.value().is_finite() || vr.value() <= 0.0 {
            return Err(Error::invalid(
                format!("{name}.rod_chamber_volume"),
                vr.value(),
                "chamber volume must be positive (end of stroke with no dead volume)",
            ));
        }
        Ok((vp, vr))
    }

    /// Oil-spring stiffness $k(l) = E (A_p^2/V_p(l) + A_r^2/V_r(l))$ at pin distance `length`, N/m.
    ///
    /// # Errors
    /// As [`chamber_volumes`](Self::chamber_volumes); [`Error::InvalidParameter`] naming
    /// `{name}.stiffness` if the stiffness overflows.
    pub fn stiffness_at(&self, name: &str, length: T) -> Result<T> {
        let (vp, vr) = self.chamber_volumes(name, length)?;
        let areas = cylinder_areas(self.bore, self.rod_diameter);
        let k = oil_spring_stiffness(self.bulk_modulus, areas, [vp, vr]);
        if !k.value().is_finite() {
            return Err(Error::invalid(
                format!("{name}.stiffness"),
                k.value(),
                "the oil-spring stiffness overflows",
            ));
        }
        Ok(k)
    }
}

/// The piston and annulus areas $\lbrack A_p, A_r\rbrack = \lbrack \pi D^2/4, \pi(D^2 - d^2)/4\rbrack$
/// (generic: shared with the exact sensitivities of `crate::sensitivity`).
pub(crate) fn cylinder_areas<T: Float>(bore: T, rod: T) -> [T; 2] {
    let c = T::from(core::f64::consts::FRAC_PI_4).expect("f64 fits");
    [c * bore * bore, c * (bore * bore - rod * rod)]
}

/// The chamber volumes $\lbrack V_p, V_r\rbrack$ at pin distance `length` for the areas,
/// the stroke limits $\lbrack l_{\min}, l_{\max}\rbrack$ and the dead volumes (unchecked).
pub(crate) fn chamber_volumes_at<T: Float>(
    areas: [T; 2],
    limits: [T; 2],
    dead: [T; 2],
    length: T,
) -> [T; 2] {
    [
        areas[0] * (length - limits[0]) + dead[0],
        areas[1] * (limits[1] - length) + dead[1],
    ]
}

/// The oil-spring stiffness $k = E(A_p^2/V_p + A_r^2/V_r)$.
pub(crate) fn oil_spring_stiffness<T: Float>(bulk_modulus: T, areas: [T; 2], volumes: [T; 2]) -> T {
    let [ap, ar] = areas;
    let [vp, vr] = volumes;
    bulk_modulus * (ap * ap / vp + ar * ar / vr)
}

/// A hydraulic cylinder between two pins, locked at a length: a linear oil spring of stiffness
/// $k(l_\ell)$ and free length $l_\ell$, with a parallel viscous damper.
///
/// A double-acting cylinder of bore $D$ and rod diameter $d$ has the piston area
/// $A_p = \pi D^2/4$ and the annulus (rod-side) area $A_r = \pi (D^2 - d^2)/4$.
///
/// **Stroke convention.** The cylinder's length $l$ is the distance of its two pins.
/// $l_{\min}$ is the pin distance fully retracted, $l_{\max} = l_{\min} + s$ fully extended
/// (stroke $s$). The piston-side chamber grows with $l$, the rod-side chamber shrinks:
///
/// $$ V_p(l) = A_p\,(l - l_{\min}) + V_{0p},\qquad V_r(l) = A_r\,(l_{\max} - l) + V_{0r}, $$
///
/// with the dead volumes $V_{0p}$, $V_{0r}$ (hoses, end caps). With the valves closed, the oil of
/// bulk modulus $E$ in the two chambers acts as a spring of stiffness
///
/// $$ k(l) = E \left( \frac{A_p^2}{V_p(l)} + \frac{A_r^2}{V_r(l)} \right). $$
///
/// **Locked model.** The cylinder is locked at the length $l_\ell$ (the pin distance at the
/// locking pose), which is also the spring's free length. Its stiffness is the constant
/// $k = k(l_\ell)$: the element is a linear spring in $l$, $V = \tfrac12 k (l - l_\ell)^2$,
/// exactly as the paper linearizes the cylinders about the working pose. Potential, force and
/// $B_e = k \nabla l \nabla l^{\mathsf T} + k (l - l_\ell) \nabla^2 l$ are then mutually exact.
/// (Letting $k$ vary with $l$ changes the potential only at third order in $l - l_\ell$.)
/// A pose that moves the pins outside $\lbrack l_{\min}, l_{\max} \rbrack$ is
/// [`Error::Unreachable`], both at locking and when the element is evaluated.
///
/// **Through a linkage.** Built by [`with_linkage`](Self::with_linkage), the cylinder drives a
/// body through a [`FourBarLinkage`] instead: its length is the closed-form $l(q_k)$ of the
/// driven joint's angle ([`FourBarLinkage`](crate::elements::FourBarLinkage)), the same spring law acts on it, and its
/// stiffness $k\,l'^2 + k (l - l_\ell)\,l''$ lands on $B_{kk}$ alone.
///
/// **Generic.** The cylinder is generic over the scalar of its numbers (`f64` by default):
/// built by [`new`](Self::new) or [`with_linkage`](Self::with_linkage) from a
/// [`CylinderSpec<T>`](CylinderSpec), pins and a locked length in `T`, its stiffness
/// $k(l_\ell)$ is computed in `T`, and [`potential_at`](Self::potential_at) carries the
/// exact derivative with respect to any seeded number (the bore, a dead volume, a pin).
#[derive(Debug, Clone, PartialEq)]
pub struct HydraulicCylinder<T = f64> {
    name: String,
    spec: CylinderSpec<T>,
    mount: CylinderMount<T>,
    law: SpringLaw<T>,
}

impl<T: Scalar> HydraulicCylinder<T> {
    /// A cylinder from pin `a` (barrel) to pin `b` (rod end), locked at pin distance
    /// `locked_length`, undamped.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a bad `spec` or non-finite pin; [`Error::Unreachable`] if
    /// `locked_length` is outside the stroke; [`Error::InvalidParameter`] for a non-positive
    /// chamber volume there. Every number is checked on its [`value`](Scalar::value).
    pub fn new(
        name: impl Into<String>,
        spec: CylinderSpec<T>,
        a: Attachment<T>,
        b: Attachment<T>,
        locked_length: T,
    ) -> Result<Self> {
        let name = name.into();
        spec.validate(&name)?;
        for v in a.point.to_array().into_iter().chain(b.point.to_array()) {
            check_finite(format_args!("{name}.pin"), v.value())?;
        }
        let k = spec.stiffness_at(&name, locked_length)?;
        Ok(HydraulicCylinder {
            name,
            spec,
            mount: CylinderMount::Pins(a, b),
            law: SpringLaw::undamped(k, locked_length),
        })
    }

    /// A cylinder from the barrel pin of `linkage` to its rocker–link joint, driving the
    /// linkage's body, locked at length `locked_length` (for the length at a pose, ask the
    /// linkage: [`FourBarLinkage::at`]), undamped. [`a`](Self::a) is then the barrel pin and
    /// [`b`](Self::b) the connecting link's pin on the driven body.
    ///
    /// ```
    /// use excavator_dynamics::prelude::*;
    /// use excavator_dynamics::elements::{CylinderSpec, FourBarLinkage, FourBarSpec, LinkageBranch};
    ///
    /// let chain = SerialChain::builder()
    ///     .frame("arm", Transform::identity(), Joint::fixed(), RigidBody::point_mass(600.0, Vec3::zeros()))
    ///     .frame("bucket", Transform::from_translation(Vec3::new(2.2, 0.0, 0.0)),
    ///            Joint::revolute(Vec3::unit_y()), RigidBody::point_mass(500.0, Vec3::new(0.6, 0.0, 0.0)))
    ///     .build()?;
    /// let linkage = FourBarLinkage::new("bucket_linkage", &chain, FourBarSpec {
    ///     driven_frame: 1,
    ///     base_pin: [0.23, 0.0, -0.23],
    ///     rocker_pivot: [1.57, 0.0, -0.12],
    ///     rocker_length: 0.60,
    ///     link_length: 0.33,
    ///     driven_pin: [-0.03, 0.0, 0.25],
    ///     branch: LinkageBranch::CounterClockwise,
    /// })?;
    /// let gamma0 = 160f64.to_radians();
    /// let l0 = linkage.at(gamma0)?.length;
    /// let spec = CylinderSpec::builder(0.10, 0.06, 0.8, l0 - 0.4).build()?;
    /// let cylinder = HydraulicCylinder::with_linkage("bucket_cylinder", spec, linkage, l0)?;
    /// let system = MechanicalSystem::new(chain).with_element(cylinder)?;
    /// let b = system.elastic_rigidity_matrix(&[gamma0])?;
    /// assert!(b[(0, 0)] > 0.0);
    /// # Ok::<(), excavator_dynamics::Error>(())
    /// ```
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn with_linkage(
        name: impl Into<String>,
        spec: CylinderSpec<T>,
        linkage: FourBarLinkage<T>,
        locked_length: T,
    ) -> Result<Self> {
        let (a, b) = (linkage.base_attachment(), linkage.driven_attachment());
        let mut c = Self::new(name, spec, a, b, locked_length)?;
        c.mount = CylinderMount::Linkage(Box::new(linkage));
        Ok(c)
    }

    /// The same cylinder with a viscous damper of coefficient `damping` (N·s/m, ≥ 0) along it.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a negative or non-finite value.
    pub fn with_damping(mut self, damping: T) -> Result<Self> {
        self.law = self.law.with_damping(&self.name, damping)?;
        Ok(self)
    }

    /// The element's name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The cylinder's geometry and oil.
    pub fn spec(&self) -> &CylinderSpec<T> {
        &self.spec
    }
    /// Barrel pin.
    pub fn a(&self) -> Attachment<T> {
        self.mount.a()
    }
    /// Rod-end pin (for a cylinder [through a linkage](Self::with_linkage): the connecting
    /// link's pin on the driven body).
    pub fn b(&self) -> Attachment<T> {
        self.mount.b()
    }
    /// The linkage it drives, if it acts [through one](Self::with_linkage).
    pub fn linkage(&self) -> Option<&FourBarLinkage<T>> {
        self.mount.linkage()
    }
    /// Locked length $l_\ell$ (the spring's free length), m.
    pub fn locked_length(&self) -> T {
        self.law.free
    }
    /// Oil-spring stiffness at the locked length $k(l_\ell)$, N/m.
    pub fn stiffness(&self) -> T {
        self.law.stiffness
    }
    /// Damping coefficient, N·s/m.
    pub fn damping(&self) -> T {
        self.law.damping
    }

    pub(crate) fn law(&self) -> &SpringLaw<T> {
        &self.law
    }

    /// Locks the cylinder at the pin distance `locked_length` instead, keeping its damping:
    /// the stiffness $k(l_\ell)$ and the checks are those of [`new`](Self::new). Unchanged on
    /// error.
    /// Its length at the frame placements `world_t_frame` (pose `q`): the pin distance or the
    /// linkage's $l(q_k)$, unchecked against the stroke.
    ///
    /// # Errors
    /// A linkage that cannot be assembled at `q`.
    pub(crate) fn length_at(&self, world_t_frame: &[Transform<T>], q: &[T]) -> Result<T> {
        self.mount.length_at(&self.name, world_t_frame, q)
    }

    pub(crate) fn relock(&mut self, locked_length: T) -> Result<()> {
        let stiffness = self.spec.stiffness_at(&self.name, locked_length)?;
        self.law.stiffness = stiffness;
        self.law.free = locked_length;
        Ok(())
    }

    pub(crate) fn check<S: Scalar, C: MultibodyChain<S> + ?Sized>(&self, chain: &C) -> Result<()> {
        self.mount.check(&self.name, chain)
    }

    /// Potential $\tfrac12 k(l_\ell) (l - l_\ell)^2$ at the frame placements `world_t_frame`
    /// and coordinates `q` (the length: the pin distance, or the linkage's $l(q_k)$); see
    /// [`Element::potential_at`](super::Element::potential_at).
    ///
    /// # Errors
    /// [`Error::Unreachable`] for a length outside the stroke; coinciding pins; a linkage that
    /// cannot be assembled at `q`.
    pub fn potential_at(&self, world_t_frame: &[Transform<T>], q: &[T]) -> Result<T> {
        let l = self.mount.length_at(&self.name, world_t_frame, q)?;
        self.check_stroke(l.value())?;
        Ok(self.law.potential(l))
    }

    /// `Ok` if the length `l` is within the stroke $\lbrack l_{\min}, l_{\max}\rbrack$.
    #[inline(always)]
    fn check_stroke(&self, l: f64) -> Result<()> {
        let (lo, hi) = (
            self.spec.min_length().value(),
            self.spec.max_length().value(),
        );
        if !(l >= lo && l <= hi) {
            return Err(self.out_of_stroke(l));
        }
        Ok(())
    }

    /// The error of a pin distance `l` outside the stroke (cold path).
    #[cold]
    #[inline(never)]
    fn out_of_stroke(&self, l: f64) -> Error {
        Error::Unreachable {
            element: self.name.clone(),
            length: l,
            min: self.spec.min_length().value(),
            max: self.spec.max_length().value(),
        }
    }
}

impl HydraulicCylinder {
    /// A cylinder locked at the pin distance of the pose `q` of `chain`.
    ///
    /// # Errors
    /// As [`new`](Self::new); bad `q` or pin frames out of range.
    pub fn locked_at_pose<C: MultibodyChain + ?Sized>(
        name: impl Into<String>,
        spec: CylinderSpec,
        a: Attachment,
        b: Attachment,
        chain: &C,
        q: &[f64],
    ) -> Result<Self> {
        let name = name.into();
        a.check(&format!("{name}.a"), chain)?;
        b.check(&format!("{name}.b"), chain)?;
        let mut ws = Workspace::new(chain);
        forward_kinematics(chain, &mut ws, q)?;
        let world = |at: &Attachment| match at.frame {
            Some(f) => point_position(&ws, f, at.point),
            None => at.point,
        };
        let l = (world(&b) - world(&a)).norm();
        Self::new(name, spec, a, b, l)
    }

    /// A cylinder to be locked at the pin distance of the pose `q` *when it is added* to a
    /// [`MechanicalSystem`](crate::system::MechanicalSystem) (or by
    /// [`CylinderAtPose::lock`]): no chain is needed to describe it, so it can be written
    /// before or after the chain moves into the system.
    ///
    /// ```
    /// use excavator_dynamics::prelude::*;
    ///
    /// // A boom on a fixed column, held by a cylinder from the column to the boom.
    /// let chain = SerialChain::builder()
    ///     .frame("column", Transform::identity(), Joint::fixed(), RigidBody::point_mass(500.0, Vec3::zeros()))
    ///     .frame("boom", Transform::from_translation(Vec3::new(0.0, 0.0, -2.0)),
    ///            Joint::revolute(Vec3::unit_y()), RigidBody::point_mass(800.0, Vec3::new(3.0, 0.0, 0.0)))
    ///     .build()?;
    /// let spec = CylinderSpec::builder(0.12, 0.07, 1.0, 1.5).build()?;
    /// let (column, boom) = (chain.frame_index("column")?, chain.frame_index("boom")?);
    /// let cylinder = HydraulicCylinder::at_pose(
    ///     "boom_cylinder", spec,
    ///     Attachment::on_frame(column, Vec3::new(1.0, 0.0, 0.0)),
    ///     Attachment::on_frame(boom, Vec3::new(1.5, 0.0, 0.5)),
    ///     &[0.3],                                // the pose at which it is locked
    /// )?
    /// .with_damping(2e5)?;
    /// let system = MechanicalSystem::new(chain).with_element(cylinder)?; // locked here
    /// let Element::Cylinder(c) = &system.elements()[0] else { unreachable!() };
    /// assert!(c.locked_length() > spec.min_length() && c.locked_length() < spec.max_length());
    /// let eq = system.static_equilibrium(&[0.3])?;
    /// assert!((eq.q[0] - 0.3).abs() < 0.01);     // the oil spring holds the boom near the pose
    /// # Ok::<(), excavator_dynamics::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a bad `spec`, a non-finite pin or pose; the rest (pin
    /// frames, the length of `q`, the stroke at the pose) is checked when it is locked.
    pub fn at_pose(
        name: impl Into<String>,
        spec: CylinderSpec,
        a: Attachment,
        b: Attachment,
        q: &[f64],
    ) -> Result<CylinderAtPose> {
        let name = name.into();
        spec.validate(&name)?;
        for v in a.point.to_array().into_iter().chain(b.point.to_array()) {
            check_finite(format_args!("{name}.pin"), v)?;
        }
        for v in q {
            check_finite(format_args!("{name}.pose"), *v)?;
        }
        Ok(CylinderAtPose {
            name,
            spec,
            a,
            b,
            q: q.to_vec(),
            damping: 0.0,
        })
    }

    /// Its length (gradient/Hessian into `sc`), checked against the stroke.
    #[inline(always)]
    pub(crate) fn measure<C: MultibodyChain + ?Sized>(
        &self,
        chain: &C,
        ws: &Workspace,
        q: &[f64],
        sc: &mut ElementScratch,
        need: Need<'_>,
    ) -> Result<Measured> {
        let m = self.mount.measure(&self.name, chain, ws, q, sc, need)?;
        self.check_stroke(m.value)?;
        Ok(m)
    }
}

/// A [`HydraulicCylinder`] described by its pose rather than its locked length: made by
/// [`HydraulicCylinder::at_pose`], locked when it is added to a
/// [`MechanicalSystem`](crate::system::MechanicalSystem) (through
/// [`IntoElement`](super::IntoElement)) or by [`lock`](Self::lock).
#[derive(Debug, Clone, PartialEq)]
pub struct CylinderAtPose {
    name: String,
    spec: CylinderSpec,
    a: Attachment,
    b: Attachment,
    q: Vec<f64>,
    damping: f64,
}

impl CylinderAtPose {
    /// The same cylinder with a viscous damper of coefficient `damping` (N·s/m, ≥ 0) along it.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a negative or non-finite value.
    pub fn with_damping(mut self, damping: f64) -> Result<Self> {
        check_non_negative(format_args!("{}.damping", self.name), damping)?;
        self.damping = damping;
        Ok(self)
    }

    /// The element's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The pose at which it is locked.
    pub fn pose(&self) -> &[f64] {
        &self.q
    }

    /// The cylinder locked at the pin distance of its pose on `chain`
    /// ([`HydraulicCylinder::locked_at_pose`], then the damping).
    ///
    /// # Errors
    /// As [`HydraulicCylinder::locked_at_pose`].
    pub fn lock<C: MultibodyChain + ?Sized>(&self, chain: &C) -> Result<HydraulicCylinder> {
        HydraulicCylinder::locked_at_pose(
            self.name.clone(),
            self.spec,
            self.a,
            self.b,
            chain,
            &self.q,
        )?
        .with_damping(self.damping)
    }
}
