//! [`HydraulicCylinder`]: a locked hydraulic cylinder, an oil spring between two pins.

use super::measure::{distance, Measured, Need, SpringLaw};
use super::{Attachment, ElementScratch};
use crate::chain::MultibodyChain;
use crate::error::{check_non_negative, check_positive, Error, Result};
use crate::kinematics::{forward_kinematics, point_position};
use crate::workspace::Workspace;
use num_traits::Float;

/// Geometry and oil of a double-acting hydraulic cylinder (see [`HydraulicCylinder`] for the
/// stroke convention and the stiffness).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CylinderSpec {
    /// Bore (piston) diameter $D$, m.
    pub bore: f64,
    /// Rod diameter $d < D$, m.
    pub rod_diameter: f64,
    /// Stroke $s$, m.
    pub stroke: f64,
    /// Pin distance fully retracted, $l_{\min}$, m.
    pub retracted_length: f64,
    /// Dead volume on the piston side $V_{0p}$, m³.
    pub dead_volume_piston: f64,
    /// Dead volume on the rod side $V_{0r}$, m³.
    pub dead_volume_rod: f64,
    /// Bulk modulus of the oil $E$, Pa.
    pub bulk_modulus: f64,
}

impl CylinderSpec {
    /// Checks every field; `name` prefixes the messages.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the field: a non-positive bore, stroke, retracted
    /// length or bulk modulus, a negative rod diameter or dead volume, a rod not thinner than
    /// the bore, a non-finite value, a bore or stroke so large that the area or the longest
    /// length overflows.
    pub fn validate(&self, name: &str) -> Result<()> {
        check_positive(&format!("{name}.bore"), self.bore)?;
        check_non_negative(&format!("{name}.rod_diameter"), self.rod_diameter)?;
        if self.rod_diameter >= self.bore {
            return Err(Error::invalid(
                format!("{name}.rod_diameter"),
                self.rod_diameter,
                "the rod must be thinner than the bore",
            ));
        }
        check_positive(&format!("{name}.stroke"), self.stroke)?;
        check_positive(&format!("{name}.retracted_length"), self.retracted_length)?;
        check_non_negative(
            &format!("{name}.dead_volume_piston"),
            self.dead_volume_piston,
        )?;
        check_non_negative(&format!("{name}.dead_volume_rod"), self.dead_volume_rod)?;
        check_positive(&format!("{name}.bulk_modulus"), self.bulk_modulus)?;
        if !self.piston_area().is_finite() {
            return Err(Error::invalid(
                format!("{name}.bore"),
                self.bore,
                "the piston area overflows",
            ));
        }
        if !self.max_length().is_finite() {
            return Err(Error::invalid(
                format!("{name}.stroke"),
                self.stroke,
                "the longest length overflows",
            ));
        }
        Ok(())
    }

    /// Piston area $A_p = \pi D^2 / 4$, m².
    pub fn piston_area(&self) -> f64 {
        cylinder_areas(self.bore, self.rod_diameter)[0]
    }

    /// Annulus area $A_r = \pi (D^2 - d^2) / 4$, m².
    pub fn annulus_area(&self) -> f64 {
        cylinder_areas(self.bore, self.rod_diameter)[1]
    }

    /// Shortest pin distance $l_{\min}$, m.
    pub fn min_length(&self) -> f64 {
        self.retracted_length
    }

    /// Longest pin distance $l_{\max} = l_{\min} + s$, m.
    pub fn max_length(&self) -> f64 {
        self.retracted_length + self.stroke
    }

    /// Chamber volumes $(V_p, V_r)$ at pin distance `length`, m³.
    ///
    /// # Errors
    /// [`Error::Unreachable`] if `length` is outside $\lbrack l_{\min}, l_{\max} \rbrack$ (or not
    /// finite); [`Error::InvalidParameter`] if a chamber volume is not positive (an end of
    /// stroke with zero dead volume) or overflows.
    pub fn chamber_volumes(&self, name: &str, length: f64) -> Result<(f64, f64)> {
        let (lo, hi) = (self.min_length(), self.max_length());
        if !(length >= lo && length <= hi) {
            return Err(Error::Unreachable {
                element: name.to_string(),
                length,
                min: lo,
                max: hi,
            });
        }
        let [vp, vr] = chamber_volumes_at(
            cylinder_areas(self.bore, self.rod_diameter),
            [lo, hi],
            [self.dead_volume_piston, self.dead_volume_rod],
            length,
        );
        if !vp.is_finite() || vp <= 0.0 {
            return Err(Error::invalid(
                format!("{name}.piston_chamber_volume"),
                vp,
                "chamber volume must be positive (end of stroke with no dead volume)",
            ));
        }
        if !vr.is_finite() || vr <= 0.0 {
            return Err(Error::invalid(
                format!("{name}.rod_chamber_volume"),
                vr,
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
    pub fn stiffness_at(&self, name: &str, length: f64) -> Result<f64> {
        let (vp, vr) = self.chamber_volumes(name, length)?;
        let areas = cylinder_areas(self.bore, self.rod_diameter);
        let k = oil_spring_stiffness(self.bulk_modulus, areas, [vp, vr]);
        if !k.is_finite() {
            return Err(Error::invalid(
                format!("{name}.stiffness"),
                k,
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
#[derive(Debug, Clone, PartialEq)]
pub struct HydraulicCylinder {
    name: String,
    spec: CylinderSpec,
    a: Attachment,
    b: Attachment,
    law: SpringLaw,
}

impl HydraulicCylinder {
    /// A cylinder from pin `a` (barrel) to pin `b` (rod end), locked at pin distance
    /// `locked_length`, undamped.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a bad `spec` or non-finite pin; [`Error::Unreachable`] if
    /// `locked_length` is outside the stroke; [`Error::InvalidParameter`] for a non-positive
    /// chamber volume there.
    pub fn new(
        name: impl Into<String>,
        spec: CylinderSpec,
        a: Attachment,
        b: Attachment,
        locked_length: f64,
    ) -> Result<Self> {
        let name = name.into();
        spec.validate(&name)?;
        for v in a.point.to_array().into_iter().chain(b.point.to_array()) {
            crate::error::check_finite(&format!("{name}.pin"), v)?;
        }
        let k = spec.stiffness_at(&name, locked_length)?;
        Ok(HydraulicCylinder {
            name,
            spec,
            a,
            b,
            law: SpringLaw::undamped(k, locked_length),
        })
    }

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

    /// The same cylinder with a viscous damper of coefficient `damping` (N·s/m, ≥ 0) along it.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a negative or non-finite value.
    pub fn with_damping(mut self, damping: f64) -> Result<Self> {
        self.law = self.law.with_damping(&self.name, damping)?;
        Ok(self)
    }

    /// The element's name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The cylinder's geometry and oil.
    pub fn spec(&self) -> &CylinderSpec {
        &self.spec
    }
    /// Barrel pin.
    pub fn a(&self) -> Attachment {
        self.a
    }
    /// Rod-end pin.
    pub fn b(&self) -> Attachment {
        self.b
    }
    /// Locked length $l_\ell$ (the spring's free length), m.
    pub fn locked_length(&self) -> f64 {
        self.law.free
    }
    /// Oil-spring stiffness at the locked length $k(l_\ell)$, N/m.
    pub fn stiffness(&self) -> f64 {
        self.law.stiffness
    }
    /// Damping coefficient, N·s/m.
    pub fn damping(&self) -> f64 {
        self.law.damping
    }

    pub(crate) fn law(&self) -> &SpringLaw {
        &self.law
    }

    pub(crate) fn check<C: MultibodyChain + ?Sized>(&self, chain: &C) -> Result<()> {
        Attachment::check_pair(&self.name, &self.a, &self.b, chain)
    }

    /// Pin distance (gradient/Hessian into `sc`), checked against the stroke.
    #[inline(always)]
    pub(crate) fn measure<C: MultibodyChain + ?Sized>(
        &self,
        chain: &C,
        ws: &Workspace,
        sc: &mut ElementScratch,
        need: Need<'_>,
    ) -> Result<Measured> {
        let m = distance(&self.name, chain, ws, &self.a, &self.b, sc, need)?;
        let (l, lo, hi) = (m.value, self.spec.min_length(), self.spec.max_length());
        if !(l >= lo && l <= hi) {
            return Err(self.out_of_stroke(l));
        }
        Ok(m)
    }

    /// The error of a pin distance `l` outside the stroke (cold path).
    #[cold]
    #[inline(never)]
    fn out_of_stroke(&self, l: f64) -> Error {
        Error::Unreachable {
            element: self.name.clone(),
            length: l,
            min: self.spec.min_length(),
            max: self.spec.max_length(),
        }
    }
}
